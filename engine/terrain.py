"""The soil-column terrain: owns its Taichi fields; layered soil; one update per call.

Layout: ``nx x ny`` square columns (spacing ``dx``) of ``nz`` cells, index ``k = 0`` at
the top.  The bottom of the grid is fixed at ``z = -depth``; a column's surface is the
bottom plus the sum of its cell heights, so ruts and rebound follow from the density
law alone.  Soil properties vary with depth: each cell takes the layer that holds its
*initial* centre depth.

One :meth:`Terrain.update` = subsoil stress of the current loads (one launch: the loads'
reach, then one direct-summation task per run of layers with the same Froehlich nu; or
the FFT path of engine.stress_fft: ``stress.method``, chosen by
:func:`choose_stress_method` under ``auto``) + one compaction launch over the columns in
reach; :meth:`Terrain.update_from_contact` does a wheel run's whole update, the contact's
load list included, in one launch (kernels.terrain_update).  Nothing is copied to the host.
With ``stress.update: fast`` (the default; direct path) that launch updates the cells in
depth bands (:class:`FastBand`, :func:`fast_schedule`), each at its own period from the
load list of its interval's largest load, the deepest on coarse nodes; :meth:`flush`
brings them up to date before the host views read the fields (docs/performance.md, "Fast
soil update").

Re-exported here: :func:`subsoil_stress` and :func:`subsoil_stress_map`, the NumPy-in/NumPy-out
public stress functions (points, and a force map by FFT), from engine.stress_api.
"""
from __future__ import annotations

import math
from typing import Dict, List, Optional, Tuple

import numpy as np
import taichi as ti

from . import backend, reference
from .config import Soil, StressOptions, TerrainGrid, layer_of_depths, precompression_stress
from .stress_fft import FFTStress, fft_sizes
from .stress_api import subsoil_stress, subsoil_stress_map  # noqa: F401 - the public API, re-exported
from ..kernels import compaction as kc
from ..kernels import soil_flow as sf
from ..kernels import spread
from ..kernels import subsoil_stress as ks
from ..kernels import terrain_update as ku


# Cost model of the two stress paths on one CPU thread, from perf.bench_stress_fft on the
# development machine (2-core Xeon, f32): seconds per load-cell pair of direct summation
# and per butterfly of the transforms (each update: 3 forward + ceil(nz/2) inverse 2-D FFTs);
# direct: 4.5-4.8e-10 s per pair since the SOA load layout (6e-10 before)
DIRECT_S_PER_PAIR = 4.5e-10
FFT_S_PER_BUTTERFLY = 1e-8


def choose_stress_method(shape, expected_loads: int, reach: float, spacing: float) -> str:
    """``direct`` or ``fft``, whichever the cost model expects to be faster per update.

    Direct summation visits the columns within ``reach`` of the loads (all of them when the
    loads spread over the grid) for every load; the FFT path costs the same whatever the
    loads.  A tire's few dozen contact nodes favour direct summation; a dense load map
    (a plate, a vehicle's footprints) favours the FFT.
    """
    nx, ny, nz = shape
    span = int(2 * reach / spacing) + 1
    cells = min(nx, span) * min(ny, span) * nz
    direct = expected_loads * cells * DIRECT_S_PER_PAIR
    p0, p1 = fft_sizes(nx, ny)
    fft = (3 + (nz + 1) // 2) * 0.5 * p0 * p1 * math.log2(p0 * p1) * FFT_S_PER_BUTTERFLY
    return "fft" if fft < direct else "direct"


def first_yield_stress(rho0: float, rho_ks: float, c: float, cs: float, sigma_k: float,
                       sigma_s: float) -> float:
    """Stress where the elastic line from rho_0 meets the virgin line (engine.reference)."""
    return float(reference.first_yield_stress(rho0, rho_ks, c, cs, sigma_k, sigma_s))


# The fast update's schedule (stress.update: fast; docs/performance.md "Fast soil update"). A
# cell whose centre lies z below the surface sees a stress bulb about z wide, which a wheel
# at 1 m/s crosses in z / (1 m/s): its band is updated every P terrain intervals dt, P the
# largest power of two <= fast_period_s(z) / dt (at most FAST_MAX_PERIOD), and summed on nodes
# c columns apart, c the largest power of two <= z / (FAST_COARSE_DEPTHS x spacing) (at most
# FAST_MAX_COARSE; 1 where the cells need footprint quadrature).
#   fast_period_s(z) = FAST_PERIOD_S_PER_M z max(1, z / FAST_PERIOD_SQUARE_FROM_M):
# linear near the surface, in z^2 below 0.15 m. Why z^2: sampling a stress pulse z / V long
# every T misses its peak by about (V T / z)^2 of it, and the pulse's height falls as W / z^2,
# so against the field's largest value (the accuracy contract's measure) the error goes as
# (V T)^2 / z^4, the same at every depth for T ~ z^2. The main job (dt = 2 ms): cells 0-3
# every interval, 4-6 every 2, 7-9 every 4, 10-13 every 8, 14-19 every 16.
# Measured on the main job and cornering_ltx (tests/test_fast_update.py): a period of 8
# intervals from 0.1 m, or of 2 in the top cell, takes density change and energy past 2 % of
# their largest values (the layers at first yield are the sensitive ones); coarse nodes from 4
# columns' depth take them to 4 %; z^2 from 0.1 m (cells 6-7 every 4, 8-10 every 8) takes
# cornering's sigma_z_max to 2.4 % (cell 8), from 0.15 m it stays at 1.4 %.
FAST_PERIOD_S_PER_M = 0.04
FAST_PERIOD_SQUARE_FROM_M = 0.15
# the bands are grouped for this terrain interval (the main job's); another interval keeps
# the groups and gives each band the period of its top cell
FAST_REFERENCE_DT_S = 0.002
FAST_MAX_PERIOD = 32
FAST_COARSE_DEPTHS = 8.0
FAST_MAX_COARSE = 4
# a band is updated early when the total load moves by more than this fraction of its last
# update's (a rolling LTX's nodes make it oscillate by about +-6 % as they pass)
FAST_LOAD_CHANGE = 0.05


def _pow2_floor(x: float, largest: int) -> int:
    p = 1
    while 2 * p <= min(x, largest) + 1e-9:
        p *= 2
    return p


def fast_period_s(z: float) -> float:
    """The time between updates of a fast-update cell whose centre lies z (m) below the
    surface, s (the schedule's comment above)."""
    return FAST_PERIOD_S_PER_M * z * max(1.0, z / FAST_PERIOD_SQUARE_FROM_M)


def fast_period(z: float, dt: float, largest: Optional[int] = None) -> int:
    """That time in terrain intervals of dt: the largest power of two it holds, 1 to ``largest``
    (FAST_MAX_PERIOD, read when called)."""
    return _pow2_floor(fast_period_s(z) / dt, FAST_MAX_PERIOD if largest is None else largest)


def fast_schedule(top_depths, quadrature, nus, spacing: float, dt: float = FAST_REFERENCE_DT_S,
                  max_period: int = FAST_MAX_PERIOD, coarse_depths: float = FAST_COARSE_DEPTHS,
                  max_coarse: int = FAST_MAX_COARSE) -> List[Tuple[int, int, int, int]]:
    """(k0, k1, period, c) of the fast update's depth bands: runs of cells with the same
    period, coarse spacing and (coarse bands) Froehlich nu (module constants above).
    ``top_depths[k]``: the initial depth of cell k's centre, m; ``quadrature[k]``: its
    footprint points (along, across); ``nus[k]``: its nu; ``dt``: the terrain interval, s."""
    bands: List[Tuple[int, int, int, int]] = []
    for k, z in enumerate(top_depths):
        period = fast_period(z, dt, max_period)
        c = _pow2_floor(z / (coarse_depths * spacing), max_coarse) if tuple(quadrature[k]) == (1, 1) else 1
        if bands and bands[-1][1] == k and bands[-1][2:] == (period, c) and (c == 1 or nus[k] == nus[k - 1]):
            bands[-1] = (bands[-1][0], k + 1, period, c)
        else:
            bands.append((k, k + 1, period, c))
    return bands


# A group of cells whose footprint quadrature has at least this many points a load sums
# over its loads' sub-points with the point-load kernel (kernels.subsoil_stress.SubPointList):
# the main job ran 8-11 % faster so, its top cell (3 x 10) being the one such group
# (docs/performance.md).  Groups of a few points (cell 1's 1 x 4, cells 2-4's 1 x 2) keep
# the footprint kernel: not measured, but their list would be 2-4x as long and their
# columns are 5x as many as the top cell's, where the lists' expansion costs nothing.
SUB_POINTS_MIN = 8


# On the CPU the fast update's bands sort their sub-point lists by column, so that a cell
# sums only the points within kernels.subsoil_stress.bin_reach_depths of it (BinnedSubPoints),
# where that spans at most FAST_BIN_MAX_COLUMNS columns across (the main job's top cell: 5).
# Wider, the points left out are few and the sort, serial, costs more than it saves; on a GPU
# the sort would run on one thread (not measured there).  The exact update sums every point.
# In the Terrain's reuse signature (Terrain._static_signature).
FAST_BINNED_SUB_POINTS = True
FAST_BIN_MAX_COLUMNS = 9


def sub_point_lists(groups, max_loads: int, binned_grid=None) -> Tuple[tuple, Tuple[bool, ...]]:
    """(lists, used): per stress group (or a band's run; Terrain.stress_groups' tuples) its
    SubPointList, or None where it sums through the footprint kernel, and whether it has
    one (static, for the kernels: Taichi cannot test ``is None``).  ``binned_grid`` (shape,
    spacing, cell height; a fast band's runs): lists binned by column where a cell's points
    span at most FAST_BIN_MAX_COLUMNS columns (FAST_BINNED_SUB_POINTS)."""
    def make(g):
        if g[6] * g[7] < SUB_POINTS_MIN:
            return None
        if binned_grid is not None and FAST_BINNED_SUB_POINTS and spread.on_cpu():
            shape, spacing, h0 = binned_grid
            width = ks.bin_half_width((g[5] - 0.5) * h0, spacing, g[0])   # the run's deepest initial centre
            if 2 * width + 1 <= FAST_BIN_MAX_COLUMNS:
                return ks.BinnedSubPoints(max_loads, g[6], g[7], shape, width)
        return ks.SubPointList(max_loads, g[6], g[7])

    lists = tuple(make(g) for g in groups)
    return lists, tuple(sub is not None for sub in lists)


class FastBand:
    """One depth band of the fast update: cells [k0, k1), updated every ``period``
    intervals, summed on nodes ``c`` columns apart (c = 1: on every column).

    Static: index (in Terrain.bands), k0, k1, period, c, reach (m: the reach of stress.fast_cutoff
    at the band's deepest initial depth), runs (the stress tasks: Terrain.stress_groups'
    tuples cut to the band), the coarse nodes' levels (n_levels from z_first, h_level
    apart; level_lanes), the runs' sub-point lists (sub_points, sub_used: sub_point_lists,
    binned on the grid of ``shape`` and ``spacing``).  Fields: the load list of the interval with the largest total
    vertical load since the last update (xy, force, axis, half, count; w_max, N; cap, Pa;
    w_last, N: the total load of the last update's list),
    its box and regions (bbox; region: now, before, the one before; sregion,
    cregion: this update's stress and compaction regions, empty when not due); tick
    (intervals since the last update, for the schedule, starting staggered), period_now
    (the period for the run's interval, Terrain._ensure_bands), elapsed,
    dt (s, the interval of the last update), power (W, the band's power total at its last
    update) and coarse (the nodes' sigma z^2).
    """
    _data_oriented = True

    def __init__(self, index, k0, k1, period, c, reach, runs, max_loads, shape, h0, spacing):
        nx, ny, _ = shape
        self.index = int(index)
        # the coarse nodes' levels, h0 apart: the cells' initial centre depths and as many
        # above them as half their depth (compaction only lifts a cell towards its column's
        # top: under the main job's rut the cells above compact by up to a third)
        extra = min(int(k0), int(math.ceil(0.5 * (k0 + 0.5))))
        self.n_levels = int(k1 - k0 + extra)
        self.h_level = float(h0)
        self.z_first = float((k0 + 0.5 - extra) * h0)
        self.level_lanes = ks.depth_lanes(self.n_levels)
        self.k0, self.k1, self.period, self.c, self.reach, self.runs = int(k0), int(k1), int(period), int(c), \
            float(reach), tuple(runs)
        n = int(max_loads)
        self.sub_points, self.sub_used = sub_point_lists(self.runs, n, (shape, spacing, h0))
        self.xy, self.force = ks.load_fields(n)
        self.axis, self.half = ks.footprint_fields(n)
        self.count = ti.field(ti.i32, ())
        self.bbox = ti.Vector.field(4, float, ())
        self.region = ti.Vector.field(4, ti.i32, 3)
        self.sregion = ti.Vector.field(4, ti.i32, ())
        self.cregion = ti.Vector.field(4, ti.i32, ())
        self.tick, self.elapsed, self.period_now = (ti.field(ti.i32, ()) for _ in range(3))
        self.w_max, self.w_last, self.cap, self.dt, self.power = (ti.field(float, ()) for _ in range(5))
        self.coarse = ti.field(float, (nx // self.c + 2, ny // self.c + 2, self.n_levels)) if self.c > 1 \
            else ti.field(float, (1, 1, 1))

    def reset(self, tick: int) -> None:
        for f in (self.region, self.coarse):
            f.fill(0)
        for f in (self.elapsed, self.count):
            f[None] = 0
        for f in (self.cap, self.power):
            f[None] = 0.0
        self.w_max[None] = -1.0
        self.w_last[None] = -1.0
        self.dt[None] = 1.0
        self.sregion[None] = [0, 0, 0, 0]
        self.cregion[None] = [0, 0, 0, 0]
        self.tick[None] = int(tick)
        self.period_now[None] = self.period


def _static_signature(grid: TerrainGrid, soil: Soil, stress: StressOptions, max_loads: int,
                      expected_loads: Optional[int], footprint_m, soil_flow) -> tuple:
    """Everything of a Terrain's arguments that fixes its fields' shapes or a compile-time
    constant of its kernels (engine.backend.reusable): the grid, the stress options, the load
    capacity, the footprint, the one-soil flow, of the soil the layer, Froehlich nu and
    law of each cell (the layers' other parameters are fields, set by Terrain._load_soil),
    and whether the fast update's bands bin their sub-points (FAST_BINNED_SUB_POINTS)."""
    nz = grid.shape[2]
    h0 = float(grid.depth_m) / nz
    index = layer_of_depths(soil, [(k + 0.5) * h0 for k in range(nz)])
    cells = tuple((int(n), float(soil.layers[n].froehlich_nu), getattr(soil.layers[n].compression, "law", "larson"))
                  for n in index)
    return (grid.model_dump_json(), stress.model_dump_json(), int(max_loads),
            None if expected_loads is None else int(expected_loads),
            None if footprint_m is None else tuple(float(v) for v in footprint_m),
            None if soil_flow is None else tuple(soil_flow), cells, (FAST_BINNED_SUB_POINTS, FAST_BIN_MAX_COLUMNS))


class Terrain(backend.StateBlock):
    """Soil-column grid and its state.

    A new Terrain whose static signature (grid, stress options, loads, footprint, one-soil
    flow, and the soil's layer, nu and law at each cell) matches one built earlier in the
    process that is no longer referenced reuses that object, fields and compiled kernels
    included, as undisturbed soil of its own soil: drop the old one (``del``) before
    building the next, and nothing compiles again.

    Attributes (Taichi fields, shape (nx, ny, nz) unless noted):
        rho: bulk density kg/m^3.  rho_p: plastic (fully unloaded) density.
        mass: rho_0 h_0, kg/m^2, fixed.  depth: cell-centre depth below the column top.
        sigma: applied vertical stress of the last update (Pa, compression +).
        sigma_prev: clipped stress of the last update (trapezoid rule).
        sigma_peak: largest compressive stress seen.
        energy, energy_plastic: accumulated deformation work J per cell.
        power: W per cell over the last update.
        surface: (nx, ny) column surface height m: base + cell heights + surface_offset.
        displaced, berm: (nx, ny) soil moved out of / onto each column, m (one soil,
            kernels.soil_flow); displacement_work: (nx, ny) J, the work of moving it;
            surface_offset = berm - displaced; berm_from: (nx, ny) vec2 i32, the first
            berm column on each side of a rut column (or UNSET);
            flow: 0-d vec3, volumes displaced, in berms and off the grid, m^3.
        loads: ``load_xy`` (K,) vec2 m, ``load_force`` (K,) vec3 N on the soil,
            ``load_count`` 0-d; fill with :meth:`set_loads` or from a kernel.
        totals: 0-d vec4 (energy of last update, energy total, plastic total, power).
        stress_cap: 0-d, Pa; when > 0 caps sigma at the surface contact pressure.
    """

    def __new__(cls, grid: TerrainGrid, soil: Soil, stress: StressOptions = StressOptions(),
                max_loads: int = 8192, expected_loads: int = None,
                footprint_m: Optional[Tuple[float, float]] = None,
                soil_flow: Optional[Tuple[int, float, float]] = None):
        return backend.taken_or_new(cls, _static_signature(grid, soil, stress, max_loads, expected_loads,
                                                           footprint_m, soil_flow))

    def __init__(self, grid: TerrainGrid, soil: Soil, stress: StressOptions = StressOptions(),
                 max_loads: int = 8192, expected_loads: int = None,
                 footprint_m: Optional[Tuple[float, float]] = None,
                 soil_flow: Optional[Tuple[int, float, float]] = None):
        """``soil_flow`` (one soil with a Bekker contact): (lateral axis 0 or 1, berm width m,
        half the tread's width m): the rut the compaction does not explain is displaced into
        berms across that axis, outside the tread (kernels.soil_flow); None: the surface
        follows the compaction alone."""
        if self._renew:                  # a built Terrain of this signature (see __new__)
            self._renew = False
            self.grid, self.stress = grid, stress
            self._load_soil(soil)
            self.renew()
            return
        self.info = backend.ensure()
        self.generation = self.info.generation
        self.grid, self.soil, self.stress = grid, soil, stress
        self.shape = grid.shape
        nx, ny, nz = self.shape
        self.dx = float(grid.spacing_m)
        self.origin = tuple(float(v) for v in grid.origin)
        self.cell_area = self.dx * self.dx
        self.depth_total = float(grid.depth_m)
        self.h0 = self.depth_total / nz
        self.base_z = -self.depth_total
        self.max_loads = int(max_loads)

        centre_depths = [(k + 0.5) * self.h0 for k in range(nz)]
        self.layer_index = np.array(layer_of_depths(soil, centre_depths), dtype=np.int32)
        layers = [soil.layers[n] for n in self.layer_index]
        self.nu_by_k = np.array([layer.froehlich_nu for layer in layers])
        # runs of consecutive cells with the same nu: one stress task each
        self.nu_groups: List[Tuple[int, int, float]] = []
        for k, nu in enumerate(self.nu_by_k):
            if self.nu_groups and self.nu_groups[-1][2] == nu:
                self.nu_groups[-1] = (self.nu_groups[-1][0], k + 1, nu)
            else:
                self.nu_groups.append((k, k + 1, float(nu)))

        # how far (m) a load's stress reaches sideways at the deepest cell under stress.cutoff:
        # the columns the exact update's stress and compaction visit (the fast update's bands
        # reach by stress.fast_cutoff: FastBand.reach)
        self.reach = min((nx + ny) * self.dx,            # the whole grid (cutoff off)
                         max(ks.cutoff_factor(nu, stress.cutoff) for _, _, nu in self.nu_groups) * self.depth_total)
        # the direct-summation task of each run of cells with one nu and one footprint
        # quadrature, static in kernels.terrain_update: (nu, 2 nu for a compile-time power
        # or -1, cutoff factor, depth lanes, k0, k1, points along, points across).
        # ``footprint_m`` (the largest load footprint, along and across) spreads each load
        # over its footprint where a cell is shallow enough to see it (the top few layers;
        # kernels.subsoil_stress.func_sum_footprints, or as listed sub-points where a group
        # needs SUB_POINTS_MIN or more a load); deeper cells take the point load.
        self.footprint_m = tuple(float(v) for v in footprint_m) if footprint_m is not None else (0.0, 0.0)
        self.stress_groups = tuple(
            (nu, ks.nu_quarters(nu), ks.cutoff_factor(nu, stress.cutoff), ks.depth_lanes(k1 - k0), int(k0), int(k1),
             m_along, m_across) for k0, k1, nu, m_along, m_across in self._quadrature_runs(centre_depths))
        f3 = lambda: ti.field(float, (nx, ny, nz))  # noqa: E731
        self.rho, self.rho_p, self.mass = f3(), f3(), f3()
        self.sigma_yield = f3()          # stress at which the virgin line reaches rho_p (a cache)
        self.sigma, self.sigma_prev, self.sigma_peak = f3(), f3(), f3()
        self.energy, self.energy_plastic, self.power, self.depth = f3(), f3(), f3(), f3()
        self.surface = ti.field(float, (nx, ny))
        self.surface_change = ti.field(float, (nx, ny))    # over the last update, m (up +)
        # one soil (kernels.soil_flow): soil displaced out of each column and deposited on it
        self.displaces = soil_flow is not None
        self.berm_axis = int(soil_flow[0]) if soil_flow is not None else 1
        width = float(soil_flow[1]) if soil_flow is not None else self.dx
        self.berm_columns = max(1, int(round(width / self.dx)))
        self.berm_clearance = float(soil_flow[2]) if soil_flow is not None else 0.0
        self.displaced, self.berm = ti.field(float, (nx, ny)), ti.field(float, (nx, ny))
        self.displacement_work = ti.field(float, (nx, ny))      # J per column
        self.surface_offset = ti.field(float, (nx, ny))    # berm - displaced: surface above the cells
        self.berm_from = ti.Vector.field(2, ti.i32, (nx, ny))
        # the contact memory the pipelined interval's flow reads, and the berms its tire
        # read: copies taken before the next interval's tire moves on
        # (kernels.terrain_update.func_copy_flow_memory)
        self.flow_memory = ti.field(float, (nx, ny)) if self.displaces else None
        self.flow_berm = ti.field(float, (nx, ny)) if self.displaces else None
        # displaced, berm, off-grid volume, m^3, per line along the track (one task each, so
        # that two threads give the same bits: kernels.soil_flow.func_displace)
        self.flow = ti.Vector.field(3, float, (nx, ny)[1 - self.berm_axis])
        per_k = lambda: ti.field(float, nz)  # noqa: E731
        self.rho_ks, self.c_index, self.cs_index = per_k(), per_k(), per_k()
        self.sigma_k, self.sigma_s, self.tau = per_k(), per_k(), per_k()
        self.decay = per_k()
        self._decay_dt = None
        # the law of each cell row (kernels.compaction.LAW_*) and the lines of the
        # O'Sullivan-Robertson layers (MODEL 5b), compiled in only when a layer has that law
        self.law = ti.field(ti.i32, nz)
        self.with_osr = any(layer.compression.law == "osullivan_robertson" for layer in layers)
        self.osr_rho_s, self.osr_v_i, self.osr_l_y, self.osr_n = per_k(), per_k(), per_k(), per_k()
        self.osr_lambda, self.osr_kappa, self.osr_kappa2, self.osr_p_per_sigma = per_k(), per_k(), per_k(), per_k()
        # direct summation or the FFT path (engine.stress_fft); auto asks the cost model
        # (auto without an expected load count: direct, which takes loads anywhere exactly)
        self.stress_method = stress.method
        if stress.method == "auto":
            self.stress_method = "direct" if expected_loads is None else choose_stress_method(
                self.shape, int(expected_loads), self.reach, self.dx)
        self.fft = None
        if self.stress_method == "fft":
            self.fft = FFTStress(nx, ny, self.dx, centre_depths, self.nu_by_k, stress.kernel, self.info.real_np)
        # the fast update's depth bands (wheel runs, direct path; see fast_schedule)
        # (grouped for FAST_REFERENCE_DT_S; the first update's dt sets the bands' periods)
        self.update_mode = stress.update if self.stress_method == "direct" else "exact"
        self.bands: Tuple[FastBand, ...] = ()
        self._fast_dt: Optional[float] = None
        self._band_heights_stale = True
        if self.update_mode == "fast":
            self._make_fast_blocks(centre_depths)
        self._pending_dt: Optional[float] = None
        # the contact of the last update from one (the one-soil flow of flush reads its memory)
        self.flow_contact = None
        self.load_xy, self.load_force = ks.load_fields(self.max_loads)   # SOA: see func_sum_loads
        self.load_axis, self.load_half = ks.footprint_fields(self.max_loads)
        self.load_count = ti.field(ti.i32, ())
        self.sub_points, self.sub_used = sub_point_lists(self.stress_groups, self.max_loads)
        self.bbox = ti.Vector.field(4, float, ())
        self.region = ti.Vector.field(4, ti.i32, 3)   # columns in reach: now, last update, the one before
        self.stress_cap = ti.field(float, ())   # Pa; 0 = no cap (see func_stress_grid)
        self.totals = ti.Vector.field(4, float, ())
        self._load_soil(soil)
        self.reset()
        self._built()

    def _load_soil(self, soil: Soil) -> None:
        """The soil's per-cell parameters into their fields (the layer and nu of each cell
        are this Terrain's, part of its static signature)."""
        self.soil = soil
        layers = [soil.layers[n] for n in self.layer_index]
        real = self.info.real_np
        lay = lambda f: np.array([f(layer) for layer in layers], dtype=real)  # noqa: E731
        # each law's parameters where it holds, idle values (never read) elsewhere
        lar = lambda f, idle: lay(lambda L: f(L) if L.compression.law == "larson" else idle)  # noqa: E731
        osr = lambda f: lay(lambda L: f(L.compression, L) if L.compression.law != "larson" else 1.0)  # noqa: E731
        self.rho_ks.from_numpy(lar(lambda L: reference.reference_density(
            L.compression.rho_k_kg_m3, L.compression.saturation_slope_kg_m3, L.saturation,
            L.compression.saturation_ref), 0.0))
        self.c_index.from_numpy(lar(lambda L: L.compression.index_c_kg_m3, 1.0))
        self.cs_index.from_numpy(lar(lambda L: L.compression.recompression_index_kg_m3, 0.0))
        self.sigma_k.from_numpy(lar(lambda L: L.compression.sigma_k_pa, 1.0))
        self.sigma_s.from_numpy(lar(lambda L: L.compression.elastic_offset_pa, 1.0))
        self.tau.from_numpy(lay(lambda L: L.compression.tau_s))
        self.law.from_numpy(np.array([kc.LAW_LARSON if L.compression.law == "larson" else kc.LAW_OSULLIVAN_ROBERTSON
                                      for L in layers], dtype=np.int32))
        self.osr_rho_s.from_numpy(osr(lambda c, L: c.particle_density_kg_m3))
        self.osr_v_i.from_numpy(osr(lambda c, L: c.particle_density_kg_m3 / L.density_kg_m3))
        self.osr_l_y.from_numpy(osr(lambda c, L: reference.osr_points(
            c.particle_density_kg_m3 / L.density_kg_m3, c.n_vcl, c.lambda_vcl, c.kappa, c.kappa2_value, c.m)[0]))
        self.osr_n.from_numpy(osr(lambda c, L: c.n_vcl))
        self.osr_lambda.from_numpy(osr(lambda c, L: c.lambda_vcl))
        self.osr_kappa.from_numpy(osr(lambda c, L: c.kappa))
        self.osr_kappa2.from_numpy(osr(lambda c, L: c.kappa2_value))
        # p (kPa) per sigma_z (Pa): (1 + 2 K) / 3 / 1000
        self.osr_p_per_sigma.from_numpy(osr(lambda c, L: reference.mean_normal_stress(1.0, c.horizontal_stress_ratio)
                                            / reference.OSR_P_REF_PA))
        self.rho0_by_k = lay(lambda L: L.density_kg_m3).astype(np.float64)
        self._decay_dt = None                      # tau may have changed

    def _quadrature_runs(self, centre_depths) -> List[Tuple[int, int, float, int, int]]:
        """(k0, k1, nu, points along, points across) for each run of cells sharing nu and the
        footprint quadrature that their depth needs."""
        runs: List[Tuple[int, int, float, int, int]] = []
        for k0, k1, nu in self.nu_groups:
            for k in range(k0, k1):
                m = (ks.footprint_points(self.footprint_m[0], centre_depths[k]),
                     ks.footprint_points(self.footprint_m[1], centre_depths[k]))
                if runs and runs[-1][1] == k and runs[-1][2] == nu and runs[-1][3:] == m:
                    runs[-1] = (runs[-1][0], k + 1, nu, *m)
                else:
                    runs.append((k, k + 1, nu, *m))
        return runs

    def _make_fast_blocks(self, centre_depths) -> None:
        """The fast update's bands and their fields."""
        nx, ny, nz = self.shape
        self.bands = self._make_bands(centre_depths, FAST_REFERENCE_DT_S)
        self.band_height = ti.field(float, (nx, ny, len(self.bands)))
        # the due bands' work on each row of columns of this update, BAND_WORK entries a
        # band (kernels.terrain_update.func_fast_band_sums)
        self.band_work = ti.Vector.field(ku.BAND_WORK * len(self.bands), float, nx)
        self.band_of_k = ti.field(ti.i32, nz)
        self.band_of_k.from_numpy(np.array([next(b for b, band in enumerate(self.bands) if band.k0 <= k < band.k1)
                                            for k in range(nz)], dtype=np.int32))
        self.fast_decay = ti.field(float, nz)
        self.cutoff_by_k = ti.field(float, nz)
        self.cutoff_by_k.from_numpy(np.array([ks.cutoff_factor(nu, self.stress.fast_cutoff) for nu in self.nu_by_k],
                                             dtype=self.info.real_np))
        # the fast update's column regions, [0] this update and [1] the one before (half-open
        # i0, i1, j0, j1): where a band moved (surf_region; [1] holds the union of both) and where
        # the one-soil flow ran (flow_region); the surface is rebuilt on their union
        self.surf_region = ti.Vector.field(4, ti.i32, 2)
        self.flow_region = ti.Vector.field(4, ti.i32, 2)
        # rows of func_fast_columns' region taken so far by the pipelined interval's workers
        # (kernels.wheel_interval: work shared through an atomic counter)
        self.rows_taken = ti.field(ti.i32, ())
        self.fast_load_change = float(FAST_LOAD_CHANGE)

    def _ensure_bands(self, dt: float) -> None:
        """The bands' periods for terrain intervals of dt: P of the band's top cell (set in
        fields, so that another dt does not recompile)."""
        if not self.bands or dt == self._fast_dt:
            return
        for band in self.bands:
            z = (band.k0 + 0.5) * self.h0
            band.period_now[None] = fast_period(z, float(dt))
        self._fast_dt = float(dt)

    def _make_bands(self, centre_depths, dt: float) -> Tuple[FastBand, ...]:
        """The fast update's bands (fast_schedule) with their stress tasks: the stress groups'
        runs cut to each band (a band with c > 1 sums point loads: its cells need no
        footprint quadrature)."""
        nz = self.shape[2]
        quad = [None] * nz
        for g in self.stress_groups:
            for k in range(g[4], g[5]):
                quad[k] = (g[6], g[7])
        top = [(k + 0.5) * self.h0 for k in range(nz)]
        bands = []
        # the periods are set in time (fast_period_s)
        for k0, k1, period, c in fast_schedule(top, quad, list(self.nu_by_k), self.dx, float(dt),
                                               FAST_MAX_PERIOD, FAST_COARSE_DEPTHS, FAST_MAX_COARSE):
            runs = []
            for nu, q, _, _, g0, g1, ma, mc in self.stress_groups:
                a, b = max(k0, g0), min(k1, g1)
                if a < b:   # with the bands' own cutoff factor (stress.fast_cutoff)
                    runs.append((nu, q, ks.cutoff_factor(nu, self.stress.fast_cutoff), ks.depth_lanes(b - a), a, b,
                                 ma, mc))
            reach = min((self.shape[0] + self.shape[1]) * self.dx,
                        max(r[2] for r in runs) * k1 * self.h0)
            bands.append(FastBand(len(bands), k0, k1, period, c, reach, runs, self.max_loads, self.shape, self.h0,
                                  self.dx))
        return tuple(bands)

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Undisturbed soil: initial densities, zero stress, energy and loads."""
        nx, ny, nz = self.shape
        real = self.info.real_np
        rho0 = np.broadcast_to(self.rho0_by_k, (nx, ny, nz)).astype(real)
        self.rho.from_numpy(rho0)
        self.rho_p.from_numpy(rho0)
        self.update_yield()
        self.mass.from_numpy((rho0 * self.h0).astype(real))
        for f in (self.sigma, self.sigma_prev, self.sigma_peak, self.energy, self.energy_plastic, self.power):
            f.fill(0.0)
        self.load_count[None] = 0
        self.stress_cap[None] = 0.0
        self.totals[None] = [0.0, 0.0, 0.0, 0.0]
        self.region.fill(0)
        self.surface_change.fill(0.0)
        for f in (self.displaced, self.berm, self.surface_offset, self.displacement_work):
            f.fill(0.0)
        self.berm_from.fill(sf.UNSET)
        self.flow.fill(0.0)
        kc.kernel_reset_depths(self.mass, self.rho, self.surface_offset, self.depth, self.surface, self.base_z)
        self._reset_bands()

    def renew(self) -> None:
        """The state of a new Terrain of this soil, field for field: :meth:`reset`, and what
        it leaves as the last run left it (the load list past its count, the loads' box, the
        decay caches, the fast update's band heights, the bands' held loads and the lists of
        sub-points: each written
        before it is read, cleared all the same; tests/test_study.py compares a rewound run
        with a new one, tests/test_stress_api.py a reused Terrain with a new one)."""
        self.reset()
        for name in ("load_xy", "load_force", "load_axis", "load_half", "bbox", "decay", "fast_decay",
                     "band_height"):
            if getattr(self, name, None) is not None:
                getattr(self, name).fill(0)
        for band in self.bands:
            for f in (band.xy, band.force, band.axis, band.half, band.bbox):
                f.fill(0)
        for sub in [s for s in self.sub_points if s is not None] + \
                [s for band in self.bands for s in band.sub_points if s is not None]:
            for f in (sub.xy, sub.force, sub.count):
                f.fill(0)
        self._decay_dt = None
        self.flow_contact = None

    def _reset_bands(self) -> None:
        """The fast update's state: no held loads, staggered schedules, heights from rho."""
        self._pending_dt = None
        self._fast_dt = None
        for b, band in enumerate(self.bands):
            band.reset(band.period - 1 - b % band.period)
        if self.bands:
            self.surf_region.fill(0)
            self.flow_region.fill(0)
        self._band_heights_stale = True

    def update_yield(self) -> None:
        """Recompute the cached yield stress of every cell (where its law's loading line reaches
        its plastic density) from its plastic density."""
        kc.kernel_update_yield(self.rho_ks, self.c_index, self.sigma_k, self.with_osr, self.law, self.osr_rho_s,
                               self.osr_v_i, self.osr_l_y, self.osr_n, self.osr_lambda, self.osr_kappa, self.osr_kappa2,
                               self.osr_p_per_sigma, self.rho_p, self.sigma_yield)

    def set_loads(self, xy: np.ndarray, force: np.ndarray, half: Optional[np.ndarray] = None,
                  axis: Optional[np.ndarray] = None) -> None:
        """Host-side load list (K, 2) m and (K, 3) N (force on the soil, down = -z).

        ``half`` (K, 2) m: each load's footprint half sizes (along ``axis``, across it),
        spread over where the Terrain was made with ``footprint_m``; default points.
        ``axis`` (K, 2): the footprints' horizontal unit vectors, default +x.
        """
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        force = np.asarray(force, dtype=np.float64).reshape(-1, 3)
        k = xy.shape[0]
        if k > self.max_loads:
            raise ValueError(f"{k} loads exceed max_loads={self.max_loads}")
        real = self.info.real_np
        buf_xy = np.zeros((self.max_loads, 2), real)
        buf_f = np.zeros((self.max_loads, 3), real)
        buf_xy[:k], buf_f[:k] = xy, force
        self.load_xy.from_numpy(buf_xy)
        self.load_force.from_numpy(buf_f)
        buf_half = np.zeros((self.max_loads, 2), real)
        buf_axis = np.zeros((self.max_loads, 2), real)
        buf_axis[:, 0] = 1.0
        if half is not None:
            buf_half[:k] = np.asarray(half, dtype=np.float64).reshape(-1, 2)
        if axis is not None:
            buf_axis[:k] = np.asarray(axis, dtype=np.float64).reshape(-1, 2)
        self.load_half.from_numpy(buf_half)
        self.load_axis.from_numpy(buf_axis)
        self.load_count[None] = k

    # ------------------------------------------------------------------ steps
    def compute_stress(self) -> None:
        """sigma of every cell from the current loads (influence-bounded gather)."""
        backend.require_generation(self.generation, "Terrain")
        ku.kernel_terrain_stress(self, self.fft is None)
        if self.fft is not None:
            self.fft.compute(self.load_xy, self.load_force, self.load_count, self.origin, self.dx,
                             self.stress_cap, self.region, self.sigma)

    def set_stress(self, sigma: np.ndarray) -> None:
        """Impose ``sigma`` (nx, ny, nz, Pa) from the host, for every cell (no loads)."""
        self.sigma.from_numpy(np.ascontiguousarray(np.broadcast_to(sigma, self.shape), dtype=self.info.real_np))
        whole = np.array([[0, self.shape[0], 0, self.shape[1]]] * 3, dtype=np.int32)
        self.region.from_numpy(whole)

    def compact(self, dt: float) -> None:
        """Advance the density law by dt under the current ``sigma`` (over the loads' reach,
        see kernels.compaction.func_compact; :meth:`set_stress` opens the whole grid)."""
        self._set_decay(dt)
        ku.kernel_terrain_compact(self, float(dt))
        self._band_heights_stale = True

    def _set_decay(self, dt: float) -> None:
        """exp(-dt / tau) per layer, computed once per distinct dt."""
        if dt != self._decay_dt:
            tau = self.tau.to_numpy().astype(np.float64)
            self.decay.from_numpy(np.where(tau > 0, np.exp(-float(dt) / np.maximum(tau, 1e-300)), 0.0)
                                  .astype(self.info.real_np))
            self._decay_dt = dt

    def update(self, dt: float) -> None:
        """One terrain update: stress of the current loads, then compaction over dt."""
        self.compute_stress()
        self.compact(dt)

    def take_contact_loads(self, contact, n_nodes: int, cap: bool) -> None:
        """The contact's mean reactions since the last call become the load list
        (``cap``: the stress cap follows the largest contact pressure); no update."""
        ku.kernel_contact_loads(self, contact, int(n_nodes), bool(cap))

    def update_from_contact(self, contact, n_nodes: int, cap: bool, dt: float) -> None:
        """:meth:`take_contact_loads` then :meth:`update`, in one launch when the stress is
        summed directly (kernels.terrain_update.kernel_terrain_update)."""
        plan = self.update_plan(dt, contact)
        if plan is None:
            self.take_contact_loads(contact, n_nodes, cap)
            self.update(dt)
            self.displace(contact)
            return
        kernel = ku.kernel_terrain_update_fast if plan == "fast" else ku.kernel_terrain_update
        kernel(self, contact, int(n_nodes), bool(cap), float(dt))

    def update_plan(self, dt: float, contact) -> Optional[str]:
        """Readies an update from ``contact`` over dt, which the caller then launches, and
        names it: "fast" or "exact", one launch of kernels.terrain_update's function of
        that name (kernel_terrain_update_fast, kernel_terrain_update, or inlined in a wheel
        run's interval, kernels.wheel_interval); None for the FFT path, which takes several
        (:meth:`update_from_contact`)."""
        backend.require_generation(self.generation, "Terrain")
        self._ensure_bands(dt)
        if self.fft is not None:
            return None
        if self.bands:
            self._refresh_band_heights()
            self._pending_dt = float(dt)
            self.flow_contact = contact
            return "fast"
        self._set_decay(dt)
        return "exact"

    def update_from_contact_staged(self, contact, n_nodes: int, cap: bool, dt: float, timed) -> None:
        """:meth:`update_from_contact` in its stages, each launched through ``timed(stage,
        function, *args)`` (WheelRun's profile: loads, stress, compaction)."""
        backend.require_generation(self.generation, "Terrain")
        self._ensure_bands(dt)
        if not self.bands:
            timed("loads", self.take_contact_loads, contact, n_nodes, cap)
            timed("stress", self.compute_stress)
            timed("compaction", self.compact, dt)
            timed("compaction", self.displace, contact)
            return
        self._refresh_band_heights()
        self.flow_contact = contact
        timed("loads", ku.kernel_fast_loads, self, contact, int(n_nodes), bool(cap), float(dt))
        timed("stress", ku.kernel_fast_stress, self)
        timed("compaction", ku.kernel_fast_compact, self)
        if self.displaces:
            timed("compaction", ku.kernel_fast_displace, self, contact)
        self._pending_dt = float(dt)

    def flush(self) -> None:
        """Fast update: bring every band up to date now (each applies the load list it holds
        over the time since its last update), so that the fields are those of the last
        interval. The host views (fields, totals_host, state_arrays) call it; nothing to do
        in exact mode or when no interval ran since."""
        if self.bands and self._pending_dt is not None:
            if self.displaces:
                # the contact of the last update: one soil's flow reads its memory
                ku.kernel_terrain_flush_displace(self, self.flow_contact, self._pending_dt)
            else:
                ku.kernel_terrain_flush(self, self._pending_dt)
            self._pending_dt = None

    def _refresh_band_heights(self) -> None:
        """The bands' column heights from rho, after anything but the fast update moved it."""
        if self._band_heights_stale:
            kc.kernel_band_heights(self.mass, self.rho, self.band_of_k, self.band_height)
            self._band_heights_stale = False

    def displace(self, contact) -> None:
        """One soil: bring the columns in reach to their displaced soil and berms
        (kernels.soil_flow; nothing without ``soil_flow``). Part of
        :meth:`update_from_contact`; separate for the staged profile and the FFT path."""
        if self.displaces:
            ku.kernel_terrain_displace(self, contact)

    def flow_host(self) -> Dict[str, float]:
        """Soil volumes moved so far (m^3): displaced out of ruts, in berms, off the grid."""
        f = self.flow.to_numpy().astype(np.float64).sum(axis=0)
        return {"displaced_m3": f[0], "berm_m3": f[1], "off_grid_m3": f[2]}

    def state_arrays(self) -> Dict[str, np.ndarray]:
        """The history a later run needs besides ``fields()`` (see :meth:`load_state`)."""
        self.flush()
        return {"rho_plastic": self.rho_p.to_numpy().astype(np.float64),
                "sigma_prev": self.sigma_prev.to_numpy().astype(np.float64),
                "berm_from": self.berm_from.to_numpy()}

    def load_state(self, arrays: Dict[str, np.ndarray]) -> None:
        """Continue from the soil of an earlier run: density, plastic density, stress history,
        energy (a run's ``fields.npz``); heights and surface follow from mass / density."""
        real = self.info.real_np
        pairs = [(self.rho, "density"), (self.rho_p, "rho_plastic"), (self.sigma_prev, "sigma_prev"),
                 (self.sigma_peak, "sigma_z_max"), (self.energy, "energy"), (self.energy_plastic, "energy_plastic")]
        for fld, key in pairs:
            if key in arrays:
                fld.from_numpy(np.asarray(arrays[key], dtype=real))
        if "rho_plastic" not in arrays:
            self.rho_p.copy_from(self.rho)
        self.update_yield()
        for fld, key in ((self.displaced, "displaced"), (self.berm, "berm"),
                         (self.displacement_work, "displacement_work")):
            if key in arrays:
                fld.from_numpy(np.asarray(arrays[key], dtype=real))
        if "berm_from" in arrays:
            self.berm_from.from_numpy(np.asarray(arrays["berm_from"], dtype=np.int32))
        self.surface_offset.from_numpy((self.berm.to_numpy() - self.displaced.to_numpy()).astype(real))
        flow = [float(np.sum(arrays.get(k, 0.0)) * self.cell_area) for k in ("displaced", "berm")]
        self.flow.fill(0.0)
        self.flow[0] = [flow[0], flow[1], max(0.0, flow[0] - flow[1])]
        energy = np.asarray(arrays.get("energy", 0.0)).sum()
        plastic = np.asarray(arrays.get("energy_plastic", 0.0)).sum()
        self.totals[None] = [0.0, float(energy), float(plastic), 0.0]
        kc.kernel_reset_depths(self.mass, self.rho, self.surface_offset, self.depth, self.surface, self.base_z)
        self._band_heights_stale = True

    # ------------------------------------------------------------------ host views
    def column_centres(self) -> Tuple[np.ndarray, np.ndarray]:
        nx, ny, _ = self.shape
        x = self.origin[0] + (np.arange(nx) + 0.5) * self.dx
        y = self.origin[1] + (np.arange(ny) + 0.5) * self.dx
        return x, y

    def fields(self) -> Dict[str, np.ndarray]:
        """Host copies of the per-cell fields (as written to ``fields.npz``)."""
        self.flush()
        rho = self.rho.to_numpy().astype(np.float64)
        energy = self.energy.to_numpy().astype(np.float64)
        plastic = self.energy_plastic.to_numpy().astype(np.float64)
        rho0 = np.broadcast_to(self.rho0_by_k, rho.shape)
        return {
            "density": rho,
            "density_change": rho - rho0,
            "density_initial": np.array(rho0),
            "sigma_z_max": self.sigma_peak.to_numpy().astype(np.float64),
            "energy": energy,
            "energy_plastic": plastic,
            "energy_recoverable": energy - plastic,
            "power": self.power.to_numpy().astype(np.float64),
            "surface_height": self.surface.to_numpy().astype(np.float64),
            "displaced": self.displaced.to_numpy().astype(np.float64),
            "berm": self.berm.to_numpy().astype(np.float64),
            "displacement_work": self.displacement_work.to_numpy().astype(np.float64),
            "cell_depth": self.depth.to_numpy().astype(np.float64),
            "mass_per_area": self.mass.to_numpy().astype(np.float64),
            "precompression_stress": np.array([precompression_stress(self.soil.layers[n])
                                               for n in self.layer_index]),
            "grid_origin": np.array([self.origin[0], self.origin[1], self.base_z]),
            "grid_spacing": np.array([self.dx, self.dx, self.h0]),
        }

    def totals_host(self) -> Dict[str, float]:
        self.flush()
        t = self.totals.to_numpy().astype(np.float64)
        return {"energy_step_j": t[0], "energy_j": t[1], "energy_plastic_j": t[2], "power_w": t[3]}
