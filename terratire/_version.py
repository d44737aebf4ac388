"""The one place the version is written (pyproject reads it from here)."""
__version__ = "0.3.0"
