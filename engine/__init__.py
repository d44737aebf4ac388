"""terratire engine: Python orchestration (configs, runs, files) over the Taichi kernels.

Public API:
    backend.init(arch, threads, precision)   start Taichi (the only ti.init caller)
    subsoil_stress(load_xy, load_force, cell_xyz, nu) -> sigma_z   (NumPy in, NumPy out)
    subsoil_stress_map(force_map, spacing, depths, nu) -> sigma_z  (a load map, by FFT)
    Terrain(grid, soil, stress)               the soil-column grid and its update
    config.load_scenario(path, overrides)     validated scenario from YAML

Taichi is imported lazily (it prints a banner on import), on first use of these names.
"""
__version__ = "0.1.0"

_LAZY = {"Terrain": "engine.terrain", "subsoil_stress": "engine.terrain", "subsoil_stress_map": "engine.terrain",
         "backend": "engine.backend"}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name) if name != "backend" else \
            importlib.import_module(_LAZY[name])
    raise AttributeError(name)
