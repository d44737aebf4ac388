"""Taichi kernels and funcs only: free functions over fields passed in.

Never imports ``engine``; every kernel receives what it needs as arguments.
"""
