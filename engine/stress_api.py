"""The NumPy-in/NumPy-out stress functions, with device buffers that outlive a call.

:func:`subsoil_stress` (stress at points from point forces) and
:func:`subsoil_stress_map` (stress under a force map, by FFT) are the public stress API
(re-exported by engine.terrain and the ``terratire`` package).  Until 0.x each call
allocated new Taichi fields: about 240 ms a call (the kernels compiled again for the new
fields) and one more field tree left behind per call.  Here the device side is cached:

* :func:`subsoil_stress` passes the caller's cell array and the result straight to the
  kernel as NumPy arrays (``ti.types.ndarray``: no copy when the array already has the
  backend's dtype, and no recompilation when the number of cells changes); the loads are
  copied, inside the same launch, into structure-of-arrays fields of power-of-two
  capacity that the summation loop vectorises over (kernels.subsoil_stress.func_sum_loads).
  Measured on the development machine (one thread, f32, 300 loads x 128k cells, one run):
  loads in SOA fields 2.97e9 pairs/s against 1.8e9 with the loads read from the NumPy
  arrays directly; 0.07 ms a call for 5 loads and 2 cells, against 0.18-0.6 ms when every
  input goes through ``from_numpy`` into cached fields.
* :func:`subsoil_stress_map` keeps an FFT plan (spectra, work maps, twiddles: an
  engine.stress_fft.FFTStress) per padded transform size and layer count, least recently
  used first out beyond :data:`MAP_PLANS`; a call with another grid, spacing, depths, nu
  or kernel on a cached plan recomputes the spectra (NumPy) into the same fields.

Both caches hold fields of one backend generation (engine.backend): after a new
``ti.init`` they are dropped, never touched (a field of an earlier runtime crashes the
interpreter), and rebuilt on the next call.  The buffers live in field trees of their own
(``ti.FieldsBuilder``).  An evicted FFT plan's tree is destroyed, which costs every
compiled kernel of the process one recompilation (or offline-cache load: Taichi drops
them all when a tree is destroyed); outgrown load fields are kept instead (at most twice
the largest), so calls beside a running simulation never trigger that.  Memory stays
bounded however many calls are made.

No ``from __future__ import annotations`` here: Taichi reads the kernel's annotations as objects.
"""

import math
from collections import OrderedDict
from typing import Dict, Optional, Tuple

import numpy as np
import taichi as ti

from . import backend
from .stress_fft import ROW_PAD, FFTStress, fft_sizes, influence_tables
from ..kernels import subsoil_stress as ks

MIN_LOAD_CAPACITY = 16
MAP_PLANS = 4          # FFT plans (grid shapes) kept at once


def _capacity(n: int) -> int:
    """The power of two >= n (at least MIN_LOAD_CAPACITY)."""
    return max(MIN_LOAD_CAPACITY, 1 << max(0, int(n) - 1).bit_length())


class _Cache:
    """What one backend generation holds: the load fields, their kernel, the FFT plans."""

    def __init__(self, info: backend.BackendInfo):
        self.generation = info.generation
        self.real_np = info.real_np
        self.load_capacity = 0
        self.load_xy = self.load_force = None
        self.load_trees = []
        self.kernel = _points_kernel(ti.f64 if info.precision == "f64" else ti.f32)
        self.plans: "OrderedDict[Tuple, _MapPlan]" = OrderedDict()

    def loads(self, n: int):
        """SOA load fields that hold at least n loads (grown by powers of two).

        An outgrown tree is left in place, not destroyed: destroying a field tree makes
        Taichi drop every compiled kernel of the process (SNodeTree.destroy), which would
        stall a simulation running beside these calls.  Powers of two bound what is left
        behind to the size of the largest tree.
        """
        if n > self.load_capacity:
            cap = _capacity(n)
            fb = ti.FieldsBuilder()
            xy = ti.Vector.field(2, float)
            force = ti.Vector.field(3, float)
            for fld in (xy, force):       # one dense per component: the SOA layout
                for c in range(fld.n):
                    fb.dense(ti.i, cap).place(fld.get_scalar_field(c))
            self.load_trees.append(fb.finalize())
            self.load_xy, self.load_force, self.load_capacity = xy, force, cap
        return self.load_xy, self.load_force

    def plan(self, nx: int, ny: int, n_layers: int) -> "_MapPlan":
        """The plan for a grid of nx x ny columns and n_layers layers: its fields depend on
        the padded transform sizes and the layer pairs only, so grids that pad alike share one."""
        key = fft_sizes(nx, ny) + ((n_layers + 1) // 2,)
        plan = self.plans.pop(key, None)
        if plan is None:
            while len(self.plans) >= MAP_PLANS:     # evicted: freed (every kernel then recompiles once)
                _, old = self.plans.popitem(last=False)
                old.destroy()
            plan = _MapPlan(key[0], key[1], key[2], self.real_np)
        self.plans[key] = plan
        return plan


_cache: Optional[_Cache] = None
_KERNELS: Dict[object, object] = {}


def _current_cache() -> _Cache:
    """The cache of the backend in force (starting a CPU f64 one if none is running)."""
    global _cache
    info = backend.ensure()
    if _cache is None or _cache.generation != info.generation:
        _cache = _Cache(info)       # the old one's fields died with their runtime: drop them
    return _cache


def cache_info() -> Dict[str, object]:
    """What the cache holds now (for tests and benchmarks)."""
    c = _cache
    if c is None:
        return {"generation": None, "load_capacity": 0, "plans": []}
    return {"generation": c.generation, "load_capacity": c.load_capacity, "load_trees": len(c.load_trees),
            "plans": list(c.plans)}


def _points_kernel(real):
    """The point-stress kernel for one precision (its ndarray dtypes are fixed per kernel)."""
    if real in _KERNELS:
        return _KERNELS[real]
    vec2, vec3 = ti.types.vector(2, real), ti.types.vector(3, real)

    @ti.kernel
    def kernel_api_stress_points(
        # Model:
        nu: float, q: ti.template(),
        # Loads in: (K,) from the host, copied into the SOA fields
        load_xy_in: ti.types.ndarray(dtype=vec2, ndim=1), load_force_in: ti.types.ndarray(dtype=vec3, ndim=1),
        n_loads: ti.i32,
        # Work: SOA load fields of capacity >= n_loads
        load_xy_work: ti.template(), load_force_work: ti.template(),
        # Cells in: (x, y, z < 0) per point
        cell_in: ti.types.ndarray(dtype=vec3, ndim=1),
        # Out:
        sigma_out: ti.types.ndarray(dtype=real, ndim=1),
    ):
        """sigma_z at a list of cells (x, y, z < 0) from K loads (kernels.subsoil_stress)."""
        for k in range(n_loads):
            load_xy_work[k] = load_xy_in[k]
            load_force_work[k] = load_force_in[k]
        for m in cell_in:
            c = cell_in[m]
            sigma_out[m] = ks.func_sum_loads(c[0], c[1], -c[2], nu, q, load_xy_work, load_force_work, n_loads)

    _KERNELS[real] = kernel_api_stress_points
    return kernel_api_stress_points


def subsoil_stress(load_xy, load_force, cell_xyz, nu: float) -> np.ndarray:
    """Vertical stress sigma_z (Pa, compression positive) at cells from surface forces.

    Args:
        load_xy: (K, 2) m, load points on the surface z = 0.
        load_force: (K, 3) N, world-frame force the tire exerts on the soil (a wheel
            pressing down has negative z).
        cell_xyz: (M, 3) m, cell centres below the surface (z < 0).
        nu: Froehlich concentration factor (3 = elastic Boussinesq).

    Returns (M,) float64.  Starts a CPU f64 backend if none is running; computes in the
    backend's precision.  After the first call in a backend a call costs a launch (about
    0.1 ms) plus the pairs at the kernel's rate: nothing is allocated or compiled again,
    except when the number of loads outgrows the cached load fields (powers of two) or
    the value of 2 nu is new (the power is compiled in, kernels.subsoil_stress.nu_quarters).
    """
    cache = _current_cache()
    real = cache.real_np
    load_xy = np.ascontiguousarray(np.asarray(load_xy, dtype=real).reshape(-1, 2))
    load_force = np.ascontiguousarray(np.asarray(load_force, dtype=real).reshape(-1, 3))
    cells = np.ascontiguousarray(np.asarray(cell_xyz, dtype=real).reshape(-1, 3))
    if load_xy.shape[0] != load_force.shape[0]:
        raise ValueError(f"load_xy has {load_xy.shape[0]} rows but load_force has {load_force.shape[0]}")
    if np.any(cells[:, 2] >= 0.0):
        raise ValueError("every cell must lie below the surface (cell z < 0)")
    if nu < 1.0:
        raise ValueError(f"nu must be >= 1, got {nu}")
    k_loads, m_cells = load_xy.shape[0], cells.shape[0]
    if m_cells == 0:
        return np.zeros(0)
    if k_loads == 0:
        return np.zeros(m_cells)
    xy_work, force_work = cache.loads(k_loads)
    out = np.empty(m_cells, dtype=real)
    cache.kernel(float(nu), ks.nu_quarters(nu), load_xy, load_force, k_loads, xy_work, force_work, cells, out)
    return out.astype(np.float64, copy=False)


class _MapPlan(FFTStress):
    """An FFTStress whose fields live in a tree of their own (freed on eviction), built for
    transforms of p0 x p1 and n_pairs layer pairs; :meth:`load` loads the spectra of one
    grid (columns, spacing, depths, nu, kernel), again only when that changes."""

    def __init__(self, p0: int, p1: int, n_pairs: int, real_np):  # noqa: D107 - not FFTStress's own
        self.real_np = real_np
        self.p0, self.p1, self.n_pairs = p0, p1, n_pairs
        self.log2 = (int(math.log2(p0)), int(math.log2(p1)))
        width = p1 + ROW_PAD
        fb = ti.FieldsBuilder()
        self.kernels = ti.Vector.field(2, float)
        self.maps = ti.Vector.field(2, float)
        self.work = ti.Vector.field(2, float)
        fb.dense(ti.ijk, (3 * n_pairs, p0, width)).place(self.kernels)
        fb.dense(ti.ijk, (3, p0, width)).place(self.maps)
        fb.dense(ti.ijk, (n_pairs, p0, width)).place(self.work)
        self.twiddle = [ti.Vector.field(2, float) for _ in range(2)]
        for tw, p in zip(self.twiddle, (p0, p1)):
            fb.dense(ti.i, p // 2).place(tw)
        self.tree = fb.finalize()
        for tw, p in zip(self.twiddle, (p0, p1)):
            ang = -2.0 * math.pi * np.arange(p // 2) / p
            tw.from_numpy(np.column_stack([np.cos(ang), np.sin(ang)]).astype(real_np))
        self.loaded = None

    def load(self, nx: int, ny: int, spacing: float, depths, nus, kernel: str) -> None:
        key = (nx, ny, float(spacing), tuple(float(d) for d in depths), tuple(float(n) for n in nus), kernel)
        if key == self.loaded:
            return
        self.nx, self.ny, self.n_layers = nx, ny, len(depths)
        spectra = self._spectra(influence_tables(nx, ny, spacing, depths, nus, kernel))
        padded = np.zeros((3 * self.n_pairs, self.p0, self.p1 + ROW_PAD, 2), dtype=self.real_np)
        padded[:, :, :self.p1] = spectra
        self.kernels.from_numpy(padded)
        self.loaded = key

    def destroy(self) -> None:
        self.tree.destroy()


def subsoil_stress_map(force_map, spacing: float, depths, nu, kernel: str = "cell") -> np.ndarray:
    """Vertical stress (Pa, compression positive) under a surface force map, by FFT.

    Args:
        force_map: (nx, ny, 3) N per square column of side ``spacing`` (m): the force on the
            soil (x, y, z; a wheel pressing down has negative z), at the column centre.
        depths: cell-centre depths (m, > 0) of the layers wanted.
        nu: Froehlich concentration factor, one value or one per depth.
        kernel: ``cell`` spreads each column's force uniformly over its square (the right
            model for a pressure map); ``point`` puts it at the centre (direct summation).

    Returns sigma_z of shape (nx, ny, len(depths)) under the column centres.  Cost is
    O(P log P) per layer whatever the number of loaded columns (engine.stress_fft).
    Starts a CPU f64 backend if none is running.  The FFT plan of a grid shape is kept
    (module docstring): a repeated call with the same shape, spacing, depths, nu and
    kernel costs the transforms and the host copies only.
    """
    force_map = np.asarray(force_map, dtype=np.float64)
    if force_map.ndim != 3 or force_map.shape[2] != 3:
        raise ValueError(f"force_map must have shape (nx, ny, 3), got {force_map.shape}")
    depths = np.atleast_1d(np.asarray(depths, dtype=np.float64))
    if np.any(depths <= 0.0):
        raise ValueError("every depth must be > 0")
    nus = np.broadcast_to(np.asarray(nu, dtype=np.float64), depths.shape)
    if np.any(nus < 1.0):
        raise ValueError(f"nu must be >= 1, got {nu}")
    if kernel not in ("point", "cell"):
        raise ValueError(f"kernel must be 'point' or 'cell', got {kernel!r}")
    nx, ny = force_map.shape[:2]
    plan = _current_cache().plan(nx, ny, len(depths))
    plan.load(nx, ny, float(spacing), list(depths), list(nus), kernel)
    return plan.compute_map(force_map)
