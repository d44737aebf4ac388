"""Checks of a validated scenario that need more than one field, made before the run
directory exists and before anything is allocated (issue 15): each refusal is one
:class:`ConfigError` line naming the file, the key and what was expected.

* :func:`check_grid_memory`: the grid's estimated memory against what the machine has
  available now (and Taichi's 2^31 elements per field);
* :func:`check_wheel`: the tire sub-step (its stability limit, at most
  :data:`MAX_SUBSTEPS` sub-steps per terrain interval), every phase at least one terrain
  interval long, the prescribed path on the grid, the grid's memory and the
  ``terrain_state`` file;
* :func:`check_plate`: a time step no longer than a ramp of the load history, the grid's
  memory;
* :func:`read_npz` and :func:`read_terrain_state`: an ``.npz`` read with one-line errors
  for missing, truncated, corrupt, non-npz and pickled files, and a terrain state
  checked array by array (shape, finite values) against the scenario's grid.
"""
from __future__ import annotations

import os
import zipfile
import zlib
from pathlib import Path
from typing import Dict, Optional, Tuple

import numpy as np

from .yaml_io import ConfigError

MAX_SUBSTEPS = 100_000            # tire sub-steps per terrain interval (1e-12 s would hang the run)
MAX_FIELD_ELEMENTS = 2 ** 31 - 1  # Taichi indexes a field with 32-bit integers
# per-cell memory: the terrain's 3-D device fields (rho, rho_p, mass, sigma_yield, sigma,
# sigma_prev, sigma_peak, energy, energy_plastic, power, depth) in the run's precision, and
# the host copies made when fields.npz is written (16 float64 arrays of the cell fields)
DEVICE_FIELDS_PER_CELL = 11
HOST_ARRAYS_PER_CELL = 16


# --------------------------------------------------------------------------- memory
def grid_memory_bytes(grid, precision: str = "f64") -> int:
    """Estimated bytes a run of this grid needs: the device fields and the host copies of fields.npz."""
    nx, ny, nz = grid.shape
    real = 4 if precision == "f32" else 8
    cells = nx * ny * nz
    columns = nx * ny
    return cells * (DEVICE_FIELDS_PER_CELL * real + HOST_ARRAYS_PER_CELL * 8) + columns * 8 * (6 * real + 8 * 8)


def available_memory_bytes() -> Optional[int]:
    """Memory available for a new process now (Linux MemAvailable), or None if unknown."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def _gib(n: float) -> str:
    return f"{n / 2 ** 30:.3g} GiB"


def check_grid_memory(grid, precision: str, source: str) -> int:
    """Refuse a grid whose fields cannot be allocated; returns the estimate in bytes."""
    nx, ny, nz = grid.shape
    cells = nx * ny * nz
    need = grid_memory_bytes(grid, precision)
    what = (f"terrain: {nx} x {ny} x {nz} = {cells:.4g} cells at spacing_m {grid.spacing_m:g} need about "
            f"{_gib(need)}")
    if cells > MAX_FIELD_ELEMENTS:
        raise ConfigError(f"{source}: {what}, and {cells:.4g} cells exceed the {MAX_FIELD_ELEMENTS:.4g} of one "
                          f"Taichi field (expected a coarser terrain.spacing_m or fewer cells_per_column)")
    have = available_memory_bytes()
    if have is not None and need > have:
        raise ConfigError(f"{source}: {what}, more than the {_gib(have)} available (expected a coarser "
                          f"terrain.spacing_m, a smaller grid or fewer cells_per_column)")
    return need


# --------------------------------------------------------------------------- npz files
def read_npz(path: Path, what: str, source: str) -> Dict[str, np.ndarray]:
    """Every array of an ``.npz`` file, or a one-line ConfigError: missing, not a zip, truncated,
    corrupt, a lone ``.npy``, or holding pickled objects (never unpickled)."""
    p = Path(path)
    where = f"{source}: {what}: {p}"
    expected = "expected a run's .npz of numeric arrays"
    if not p.is_file():
        raise ConfigError(f"{source}: {what}: file not found: {p} (expected a run's fields.npz)")
    try:
        with open(p, "rb") as fh:
            head = fh.read(8)
    except OSError as exc:
        raise ConfigError(f"{where}: cannot read it ({exc.strerror}; {expected})") from None
    if head.startswith(b"\x93NUMPY"):
        raise ConfigError(f"{where} is a single .npy array, not an .npz archive ({expected})")
    if head[:1] == b"\x80":
        raise ConfigError(f"{where} is a Python pickle, refused (never unpickled; {expected})")
    if not head.startswith((b"PK\x03\x04", b"PK\x05\x06")):
        kind = "empty" if not head else "not an .npz (zip) archive"
        raise ConfigError(f"{where} is {kind} ({expected})")
    try:
        with np.load(p, allow_pickle=False) as f:
            return {k: np.asarray(f[k]) for k in f.files}
    except ValueError as exc:
        if "pickle" in str(exc):
            raise ConfigError(f"{where} holds pickled Python objects, refused (never unpickled; "
                              f"{expected})") from None
        raise ConfigError(f"{where} is not a readable .npz archive ({' '.join(str(exc).split())}; "
                          f"{expected})") from None
    except (zipfile.BadZipFile, zlib.error, EOFError, OSError, KeyError) as exc:
        detail = " ".join(str(exc).split()) or type(exc).__name__
        raise ConfigError(f"{where} is truncated or corrupt ({detail}; {expected})") from None


# keys of a run's fields.npz that load_state reads, and the shape each must have
def terrain_state_shapes(shape: Tuple[int, int, int]) -> Dict[str, Tuple[int, ...]]:
    nx, ny, nz = shape
    cell, column = (nx, ny, nz), (nx, ny)
    out = {k: cell for k in ("density", "density_change", "density_initial", "sigma_z_max", "energy",
                             "energy_plastic", "energy_recoverable", "power", "cell_depth", "mass_per_area",
                             "rho_plastic", "sigma_prev")}
    out.update({k: column for k in ("surface_height", "bekker_lowest", "bekker_rut", "rut_depth")})
    out.update({"precompression_stress": (nz,), "grid_origin": (3,), "grid_spacing": (3,)})
    return out


def read_terrain_state(path: Path, grid, source: str) -> Dict[str, np.ndarray]:
    """The arrays of a ``terrain_state`` file, checked against the scenario's grid: every known
    array's shape, finite values, a positive density, the same column spacing and cell height."""
    arrays = read_npz(path, "terrain_state", source)
    shape = tuple(grid.shape)
    if "density" not in arrays:
        raise ConfigError(f"{source}: terrain_state: {path} has no density array (expected a fields.npz of a run "
                          f"with coupling.terrain: true)")
    for key, want in terrain_state_shapes(shape).items():
        if key not in arrays:
            continue
        a = arrays[key]
        if a.shape != want:
            raise ConfigError(f"{source}: terrain_state: {path}: {key} has shape {a.shape} (expected {want}, a "
                              f"fields.npz of the same grid {shape})")
        if not np.issubdtype(a.dtype, np.number) or np.issubdtype(a.dtype, np.complexfloating):
            raise ConfigError(f"{source}: terrain_state: {path}: {key} is of type {a.dtype} (expected real numbers)")
        if not np.all(np.isfinite(a)):
            bad = int(np.size(a) - np.count_nonzero(np.isfinite(a)))
            raise ConfigError(f"{source}: terrain_state: {path}: {key} holds {bad} NaN or infinite values "
                              f"(expected finite numbers)")
    if np.any(arrays["density"] <= 0.0):
        raise ConfigError(f"{source}: terrain_state: {path}: density has values <= 0 (expected a positive density)")
    if "grid_spacing" in arrays:
        depth = grid.depth_m / grid.cells_per_column
        have = arrays["grid_spacing"]
        if not np.allclose(have, [grid.spacing_m, grid.spacing_m, depth], rtol=1e-9, atol=0.0):
            raise ConfigError(f"{source}: terrain_state: {path}: grid_spacing {have.tolist()} (expected "
                              f"{[grid.spacing_m, grid.spacing_m, depth]}, a fields.npz of the same grid)")
    return arrays


# --------------------------------------------------------------------------- kinds
def check_plate(sc, source: str) -> None:
    """A plate scenario: each ramp at least one step long, the grid's memory."""
    load = sc.load
    total = len(load.peak_pressures_pa) * (2 * load.ramp_s + load.hold_s + load.rest_s)
    if sc.dt_s > load.ramp_s * (1.0 + 1e-9):
        raise ConfigError(f"{source}: dt_s: {sc.dt_s:g} s is longer than load.ramp_s {load.ramp_s:g} s "
                          f"(expected dt_s <= ramp_s, so that each ramp reaches its peak; the whole test is "
                          f"{total:g} s)")
    check_grid_memory(sc.terrain, sc.run.precision, source)


def pass_path(sc) -> Tuple[float, float]:
    """(lowest, highest) axle x of a pass: start_x_m + forward_speed_m_s x duration_s, phase by phase
    (the carriage speed is held in every phase, whatever drives the spin)."""
    x = lo = hi = sc.start_x_m
    for ph in sc.phases:
        x += ph.drivers.forward_speed_m_s * ph.duration_s
        lo, hi = min(lo, x), max(hi, x)
    return lo, hi


def check_path_on_grid(sc, source: str) -> None:
    """Refuse a prescribed path that takes the axle off the grid, naming the length needed."""
    g = sc.terrain
    nx = g.shape[0]
    x0 = g.origin[0]
    x1 = x0 + nx * g.spacing_m
    lo, hi = pass_path(sc)
    tol = 1e-9 * max(1.0, abs(x0), abs(x1))
    if lo >= x0 - tol and hi <= x1 + tol:
        return
    if g.origin_m is None:        # centred on x = 0: both ends move with the length
        need = 2.0 * max(abs(lo), abs(hi))
        how = f"terrain.length_m >= {need:.4g} m (the grid is centred on x = 0)"
    elif lo >= x0:
        need = hi - x0
        how = f"terrain.length_m >= {need:.4g} m from origin_m x = {x0:.4g} m"
    else:
        need = hi - lo
        how = f"terrain.origin_m x <= {lo:.4g} m and terrain.length_m >= {need:.4g} m"
    raise ConfigError(f"{source}: phases: the prescribed path (start_x_m + forward_speed_m_s x duration_s) takes "
                      f"the axle over x = {lo:.4g}..{hi:.4g} m, off the grid's x = {x0:.4g}..{x1:.4g} m "
                      f"(expected {how}, or shorter or slower phases)")


def check_wheel(sc, source: str) -> Dict:
    """Everything a wheel run can be refused for before it starts; returns the tire steps."""
    from .simulation import tire_time_step

    steps = tire_time_step(sc, source)          # a sub-step above the stability limit
    dt, terrain_dt = steps["dt"], sc.coupling.terrain_dt_s
    n_sub = terrain_dt / dt
    if n_sub > MAX_SUBSTEPS:
        raise ConfigError(f"{source}: tire_dt_s: {dt:.4g} s gives {n_sub:.4g} sub-steps per terrain interval of "
                          f"{terrain_dt:g} s (expected at most {MAX_SUBSTEPS}: tire_dt_s >= "
                          f"{terrain_dt / MAX_SUBSTEPS:.3g} s)")
    interval = steps["terrain_dt"]
    for k, ph in enumerate(sc.phases):
        if ph.duration_s < interval * (1.0 - 1e-9):
            raise ConfigError(f"{source}: phases.{k}.duration_s: {ph.duration_s:g} s is shorter than one terrain "
                              f"interval, coupling.terrain_dt_s = {terrain_dt:g} s ({interval:.6g} s in whole tire "
                              f"sub-steps; expected a phase of at least one interval, or a shorter "
                              f"coupling.terrain_dt_s)")
    check_path_on_grid(sc, source)
    check_grid_memory(sc.terrain, sc.run.precision, source)
    if sc.terrain_state:
        read_terrain_state(Path(sc.terrain_state), sc.terrain, source)
    return steps


def check_static(sc, source: str) -> None:
    from .tire import check_static_dt

    check_static_dt(sc, source)
