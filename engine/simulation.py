"""The staggered tire-terrain loop (MODEL.md section 1) and the spindle API for co-simulation.

Per terrain interval (``coupling.terrain_dt_s``): one launch integrates the tire over
``n_sub`` sub-steps with soil contact in every sub-step (kernels.tire_dynamics with
kernels.contact); one launch (kernels.terrain_update) turns the reactions, averaged over
the interval, into the terrain's load list and computes subsoil stress and compaction over
the interval; one serial launch writes a diagnostics row on the device and adds the loads'
surface work.  ``time_stages`` splits the terrain launch into its stages for profiling.
Nothing is copied to the host inside the loop except the diagnostics buffer, in chunks.

Passes: every pass places the wheel at ``start_x_m`` and runs all phases on the terrain
(and Bekker memory) the earlier passes left.
"""
from __future__ import annotations

import contextlib
import gc
import math
import time
from pathlib import Path
from typing import Dict, List, Optional, Tuple, Union

import numpy as np
import taichi as ti

from . import backend, reference
from .config import ConfigError, GroundContact, TireSpec, WheelScenario, load_scenario, precompression_source
from .contact import LAWS, SoilContact, contact_parameters, node_contact_geometry
from .drivers import apply_drivers, drive_frame, heading_frame, rolling_radius, spin_speed
from .outputs import Recorder
from .progress import Progress
from .soil_balance import contact_work_rates, soil_balance
from .terrain import Terrain
from .tire import Tire, refuse_dt_above_limit, stable_time_step
from ..kernels import diagnostics as kd
from ..kernels import tire_dynamics as kt
from ..kernels import wheel_interval as kw

WHEEL_COLUMNS = kd.WHEEL_COLUMNS
RIGID_WHEEL_DT_S = 2e-4
# default tire sub-step as a fraction of the stability limit: on the reference rolling case
# the steady drawbar pull, torque and sinkage at 0.25, 0.5, 0.8 and 0.9 of the limit agree
# within their spread over the averaging window (DP 230-240 N, sinkage 58.6-58.7 mm)
DEFAULT_DT_FRACTION = 0.8
# terrain intervals between reads of the error word (kernels.diagnostics ERROR_*), counted
# over the whole run, and at the end of every phase: one 0-d copy per 25 intervals
CHECK_EVERY = 25
# "terrain": loads, stress and compaction in one launch (the run); separately when time_stages
# wall time per part (WheelRun.stage_s): "interval" holds the intervals launched as one
# (kernels.wheel_interval), the others the parts launched apart (the staged profile, a GPU)
STAGES = ("interval", "tire_contact", "terrain", "loads", "stress", "compaction", "diagnostics")
WHEEL_UPDATES = {"fast": kw.UPDATE_FAST, "exact": kw.UPDATE_EXACT, "loads": kw.UPDATE_LOADS}
# An interval's launches on the CPU (WheelRun ``launch``): "one" (kernels.wheel_interval's
# kernel_wheel_interval), or "two", the tire's sub-steps and then the terrain with the row
# (kernel_terrain_interval).  Same tasks in the same order, the same soil bit for bit.  Why
# two: Taichi's compile time grows faster than linearly in a kernel's size, and most of all
# without its control-flow optimisation, so "auto" takes one launch when that optimisation
# is on (the default: the fastest steady step) and two under --quick-compile
# (TI_CFG_OPTIMIZATION=0), where the fused kernel compiles 2-3x slower than the two
# (docs/performance.md, Compile time).
INTERVAL_LAUNCHES = ("auto", "one", "two")


def interval_launch(launch: str, cfg_optimization: bool) -> str:
    """"one" or "two" for a WheelRun's ``launch`` (INTERVAL_LAUNCHES) under the backend's
    control-flow optimisation setting."""
    if launch not in INTERVAL_LAUNCHES:
        raise ValueError(f"launch must be one of {INTERVAL_LAUNCHES}, not {launch!r}")
    if launch != "auto":
        return launch
    return "one" if cfg_optimization else "two"


def soil_contact_ground(spec: TireSpec, sc: WheelScenario) -> GroundContact:
    """The stiffest per-node contact the soil can offer, for the tire's stability limit."""
    area = float(node_contact_geometry(spec, 3 * spec.masses_per_plane)[0].max())
    if sc.contact.normal_law == "penalty":
        return GroundContact(stiffness_n_m=sc.contact.penalty_stiffness_pa_m * area,
                             damping_n_s_m=sc.contact.penalty_damping_pa_s_m * area)
    bk = sc.soil.bekker
    b = sc.contact.bekker_width_m or spec.width_m
    # slope of p = k z^n at 1 mm sinkage (steeper below that only for n < 1, over micrometres)
    slope = reference.bekker_modulus(bk.k_c, bk.k_phi, b) * bk.n * 1e-3 ** (bk.n - 1.0) * area
    return GroundContact(stiffness_n_m=max(slope, 1.0), damping_n_s_m=0.0)


def tire_time_step(sc: WheelScenario, source: str = "<scenario>") -> Dict:
    """The sub-step and its limit; a requested dt above the limit is a ConfigError."""
    limit = stable_time_step(sc.tire, soil_contact_ground(sc.tire, sc))
    default = DEFAULT_DT_FRACTION * limit
    if sc.tire.model == "rigid":
        # a rigid wheel's own limit is long; resolve the passage of one node spacing
        # (arc / V) and the shear build-up in it instead: 2e-4 s is < 1/20 of it below 5 m/s
        default = min(default, RIGID_WHEEL_DT_S)
    if sc.tire_dt_s is None:
        # the default sub-step divides the terrain interval exactly (at most ``default``):
        # with the implicit ring the LTX's default is ~6e-4 s, and rounding 2 ms / 6e-4 s to
        # 3 sub-steps would update the soil every 1.75 ms instead of every 2 ms
        n_sub = max(1, math.ceil(sc.coupling.terrain_dt_s / default - 1e-9))
        dt = sc.coupling.terrain_dt_s / n_sub
    else:
        dt = sc.tire_dt_s
        n_sub = max(1, int(round(sc.coupling.terrain_dt_s / dt)))
    refuse_dt_above_limit(source, "tire_dt_s", dt, sc.tire, limit)
    return {"dt": dt, "limit": limit, "n_sub": n_sub, "terrain_dt": n_sub * dt}


class RunStopped(RuntimeError):
    """A wheel run stopped by its error word (kernels.diagnostics.ERROR_*): exit 1, one line."""


def health_message(word: int, node: int, t: float, value: float, run: "WheelRun") -> str:
    """One line for the first error of a run's error word: what, when, where, the likely cause."""
    who = "the rim" if node < 0 else f"tire node {node}"
    dt = run.steps["dt"]
    if word & kd.ERROR_NOT_FINITE:
        what = (f"the run diverged at t = {t:.4f} s: the state of {who} is not finite or beyond 1e6 "
                f"(value {value:.4g})")
        cause = (f"reduce tire_dt_s below {dt:.3g} s or check the tire's elements, the soil and the drivers "
                 f"for NaN, inf or negative values")
    elif word & kd.ERROR_BELOW_GRID:
        what = f"the run stopped at t = {t:.4f} s: {who} went below the grid's bottom (z = {value:.4g} m)"
        cause = "the soil is too soft for the load or the grid too shallow: deepen terrain.depth_m or check the soil"
    elif word & kd.ERROR_BURIED:
        what = f"the run stopped at t = {t:.4f} s: {who} sank {-value:.4g} m, deeper than the tire's radius"
        cause = "check the load and the soil's Bekker parameters"
    elif word & kd.ERROR_OFF_GRID:
        box = run.grid_box.to_numpy()
        what = (f"the run stopped at t = {t:.4f} s: the wheel left the grid (axle x = {value:.4g} m; the grid "
                f"spans x {box[0]:.4g} .. {box[1]:.4g} m, y {box[2]:.4g} .. {box[3]:.4g} m)")
        cause = "lengthen terrain.length_m (or widen terrain.width_m), or shorten the phases"
    else:
        what = f"the run diverged at t = {t:.4f} s: the soil's energy is not finite"
        cause = "check the soil's compression parameters"
    return f"{what}; {cause}"


@contextlib.contextmanager
def frozen_gc():
    """Python's cycle collector kept off the objects that exist when a run's loop starts;
    yields a function that freezes those made since (call it after the first interval,
    whose compilation makes many).

    Why: the loop allocates a few small objects per interval, so the collector runs every
    few hundred intervals, and now and then it walks every object of the process (taichi's,
    numpy's and the configuration's): a stall of several intervals in a loop meant to keep
    up with real time (docs/performance.md, "Python's collector kept off the run's objects").
    ``gc.freeze`` moves them to a generation the collector never walks; garbage made during
    the loop is still collected.  At the end the frozen objects go back to the collector,
    unless a caller had frozen some before (then what it froze stays frozen with them)."""
    outer = gc.get_freeze_count() > 0
    gc.collect()
    gc.freeze()
    try:
        yield gc.freeze
    finally:
        if not outer:
            gc.unfreeze()


class WheelRun:
    """Tire + terrain + contact of a ``kind: wheel`` scenario, stepped phase by phase."""

    def __init__(self, sc: WheelScenario, source: str = "<scenario>", quiet: bool = True,
                 step_kernel: str = "auto", time_stages: bool = False, launch: str = "auto",
                 pipeline: bool = True):
        """``time_stages``: launch the loads, stress and compaction separately and wait for
        each stage, so that ``stage_s`` splits the time (the profile of perf.bench_rolling);
        otherwise an interval is one or two launches (``launch``, INTERVAL_LAUNCHES) and
        nothing waits (kernels.wheel_interval; on a GPU three, tire, terrain and row, which
        return before they finish).  ``pipeline``: :meth:`run` takes each interval's soil
        beside the next interval's tire where that is safe (:attr:`pipelined`); ``False``
        keeps the plain order (the baseline of ``perf.ab_rolling``'s ``plain`` variant)."""
        self.info = backend.ensure()
        self.launch = interval_launch(launch, self.info.cfg_optimization)
        # the interval's launch, past taichi's per-call template lookup (backend.PreparedLaunch)
        self._launch_interval = backend.PreparedLaunch(kw.kernel_wheel_interval)
        self._launch_terrain_interval = backend.PreparedLaunch(kw.kernel_terrain_interval)
        self._launch_pipelined = backend.PreparedLaunch(kw.kernel_wheel_interval_pipelined)
        self.time_stages = bool(time_stages)
        self.sc = sc
        self.steps = tire_time_step(sc, source)
        self.tire = Tire(sc.tire, ground=None, step_kernel=step_kernel)
        n_nodes = self.tire.pos.shape[0]          # at most one load per tire node
        footprint = None
        if sc.stress.footprints:                  # the largest node footprint: arc along, strip across
            area, arc, _ = node_contact_geometry(sc.tire, n_nodes)
            footprint = (float(arc.max()), float(np.max(area / np.maximum(arc, 1e-12))))
        # one soil: a Bekker contact's rut the compaction does not explain is displaced into
        # berms across the heading (kernels.soil_flow); the penalty contact presses into the grid
        self.one_soil = sc.coupling.terrain and sc.coupling.surface == "one_soil"
        bekker = LAWS[sc.contact.normal_law] != LAWS["penalty"]
        flow = None
        if self.one_soil and bekker:
            heading = heading_frame(sc.phases[0].drivers)[:, 0]
            flow = (1 if abs(heading[0]) >= abs(heading[1]) else 0, sc.coupling.berm_width_m, 0.5 * sc.tire.width_m)
        self.terrain = Terrain(sc.terrain, sc.soil, sc.stress, max_loads=max(8192, n_nodes), expected_loads=n_nodes,
                               footprint_m=footprint, soil_flow=flow)
        surface = None                                   # separate: the contact's own flat surface
        if self.one_soil:
            surface = self.terrain.berm if bekker else self.terrain.surface
        self.contact = SoilContact(sc.tire, n_nodes, sc.soil, sc.contact, sc.terrain, surface=surface)
        self.tire.attach_soil(self.contact)
        self.terrain.flow_contact = self.contact          # Terrain.flush's one-soil flow
        if sc.terrain_state:
            self.load_state(Path(sc.terrain_state), source)
        self.surface_work = ti.field(float, ())
        # the error word the diagnostics kernel sets (kernels.diagnostics.ERROR_*) and the
        # plan it checks the axle against
        self.health = ti.Vector.field(4, float, ())
        self.grid_box = ti.Vector.field(4, float, ())
        x0, y0 = self.terrain.origin
        self.grid_box[None] = [x0, x0 + sc.terrain.shape[0] * self.terrain.dx, y0,
                               y0 + sc.terrain.shape[1] * self.terrain.dx]
        self.heading = ti.Matrix.field(3, 3, float, ())
        self._heading_of = None            # the driver set the heading field was written for
        self.zero_totals = ti.Vector.field(4, float, ())
        # the row's tire half between the two halves of the pipelined interval's row
        self.row_stage = ti.Vector.field(kd.ROW_STAGE, float, ())
        # The pipelined interval (kernels.wheel_interval.kernel_wheel_interval_pipelined):
        # interval n's soil and row beside interval n + 1's tire, in one launch.  Only where
        # the tire reads nothing the column task writes and the row reads nothing the next
        # tire writes: the fast update on the CPU in one launch, with a Bekker contact on
        # one soil (the tire on the berms, the row's rut on the grid), not on the grid's
        # surface (the penalty law) nor on its own (the row's rut is the contact memory's).
        self.pipelined = bool(pipeline and sc.coupling.terrain and self.launch == "one" and not time_stages
                              and self.info.arch == "cpu" and not self.tire.block_step
                              and self.terrain.fft is None and self.terrain.bands
                              and self.terrain.displaces and surface is self.terrain.berm)
        # 1 once the pipelined interval's tire met a berm its soil had just changed: from then
        # on the run's tire runs after the soil (kernels.wheel_interval.func_flag_fresh_berms)
        self.serial_tire = ti.field(ti.i32, ())
        # the time at the end of the interval whose soil and row are pending (None: none is)
        self._pending_t: Optional[float] = None
        self._pipelined_launches = 0
        self._first_sim_s: Optional[float] = None       # sim time of run()'s first, compiling, part
        n_rows = self.rows_per_pass() * sc.passes
        self.recorder = Recorder(WHEEL_COLUMNS, chunk=max(1, min(2048, n_rows)))
        self.t = 0.0
        self.stage_s = {k: 0.0 for k in STAGES}
        self.snapshots: List[Dict] = []
        self.pass_ruts: List[Optional[float]] = []     # steady_track_rut() of each pass
        self.quiet = quiet
        r_contact = sc.tire.unloaded_radius_m + (sc.tire.lug_height_m if sc.tire.lug_count else 0.0)
        self.r_contact = r_contact

    # ------------------------------------------------------------------ set-up
    def rows_per_pass(self) -> int:
        return sum(max(1, int(round(ph.duration_s / self.steps["terrain_dt"]))) for ph in self.sc.phases)

    def load_state(self, path: Path, source: str) -> None:
        """Start from the soil an earlier run left (its fields.npz), read and checked by
        engine.checks.read_terrain_state (every array's shape, finite values, a readable npz)."""
        from .checks import read_terrain_state

        arrays = read_terrain_state(path, self.sc.terrain, source)
        self.terrain.load_state(arrays)
        if "bekker_lowest" in arrays:
            self.contact.lowest.from_numpy(arrays["bekker_lowest"].astype(self.info.real_np))

    def rut_map(self) -> np.ndarray:
        """(nx, ny) rut depth now (m, positive down; a berm is negative): one soil, the
        grid's surface; separate, the Bekker memory after Wong's rebound."""
        if self.one_soil:
            return -self.terrain.surface.to_numpy().astype(np.float64)
        return self.contact.bekker_rut()

    def _track_columns(self, x_from: float, x_to: float) -> np.ndarray:
        """Mask of the columns whose centres lie in [x_from, x_to] and under the tread."""
        nx, ny = self.terrain.shape[:2]
        xc = self.terrain.origin[0] + (np.arange(nx) + 0.5) * self.terrain.dx
        yc = self.terrain.origin[1] + (np.arange(ny) + 0.5) * self.terrain.dx
        half = 0.5 * self.sc.tire.width_m
        return ((xc >= x_from) & (xc <= x_to))[:, None] & (np.abs(yc) <= half)[None, :]

    def place(self, drv) -> None:
        """Put the wheel at the pass start, just above the soil under it, moving as the
        drivers say.

        On a later pass the soil under the start is the rut the earlier passes left: the
        wheel starts just above the rut's floor, not above the undisturbed surface, so it
        does not drop into its own track and dig a pit at the start of every pass.
        """
        q = drive_frame(drv)
        v = (drv.forward_speed_m_s, 0.0, 0.0)
        omega = spin_speed(drv, self.sc.tire) * q[:, 1]
        height = self.r_contact + self.sc.start_clearance_m
        if self.contact.law != LAWS["penalty"] or self.one_soil:
            under = self._track_columns(self.sc.start_x_m - self.terrain.dx, self.sc.start_x_m + self.terrain.dx)
            if under.any():
                height -= float(np.min(self.rut_map()[under]))    # the highest soil point under the axle
        if drv.vertical == "height" and drv.height_m is not None:
            height = max(height, float(drv.height_m))
        self.tire.place(height=height, x=self.sc.start_x_m, velocity=v, omega=omega, orientation=q)
        self.contact.reset_nodes()

    # ------------------------------------------------------------------ stepping
    def _timed(self, stage: str, fn, *args) -> None:
        t0 = time.perf_counter()
        fn(*args)
        if self.time_stages:
            backend.sync()
        self.stage_s[stage] += time.perf_counter() - t0

    def interval(self, pass_index: int, drv) -> None:
        """One terrain interval: tire sub-steps with contact, loads, terrain, diagnostics;
        one launch where it can be (kernels.wheel_interval), else one per part.  A pending
        interval (:meth:`pipelined_interval`) is finished first."""
        self.drain(pass_index, drv)
        sc, st, tr = self.sc, self.steps, self.terrain
        n_nodes, cap = self.tire.pos.shape[0], sc.coupling.cap_at_contact_pressure
        self._set_heading(drv)
        if not self.time_stages and not self.tire.block_step:
            update = tr.update_plan(st["terrain_dt"], self.contact) if sc.coupling.terrain else "loads"
            if update is not None:
                self._interval_launch(pass_index, drv, update, n_nodes, cap)
                return
        self._timed("tire_contact", self.tire.step, st["n_sub"], st["dt"])
        if sc.coupling.terrain and not self.time_stages:
            self._timed("terrain", tr.update_from_contact, self.contact, n_nodes, cap, st["terrain_dt"])
        elif sc.coupling.terrain:
            tr.update_from_contact_staged(self.contact, n_nodes, cap, st["terrain_dt"], self._timed)
        else:
            self._timed("loads", tr.take_contact_loads, self.contact, n_nodes, cap)
        self.t += st["terrain_dt"]
        row, checks = self._row_args(pass_index, drv)
        self._timed("diagnostics", kd.kernel_record_wheel, *row, self.tire.rigid, self.tire, self.contact,
                    self.contact.law, tr, *checks)
        self.recorder.advance()

    def _set_heading(self, drv) -> None:
        """The heading field (the row's frame) for driver set ``drv``, written when it changes."""
        if self._heading_of is not drv:
            self.heading[None] = heading_frame(drv).tolist()
            self._heading_of = drv

    @property
    def launched_every_kernel(self) -> bool:
        """Whether the intervals so far launched every kernel the steady ones will: after
        the first interval, or pipelined after the second (the first is the tire's alone),
        so that what follows no longer compiles."""
        return not self.pipelined or self._pipelined_launches > 0

    def pipelined_interval(self, pass_index: int, drv) -> None:
        """One terrain interval as :meth:`run` takes it: where the run is :attr:`pipelined`,
        this interval's tire sub-steps in one launch with the soil and the row of the
        interval before (kernels.wheel_interval.kernel_wheel_interval_pipelined), whose
        soil was pending; this interval's soil is then pending until the next call or
        :meth:`drain`.  The first interval after a drain is the tire's alone.  Elsewhere
        :meth:`interval`.

        What it changes: the tire of interval n + 1 reads the berms as interval n - 1 left
        them (2 ms late); rows, fields and totals are otherwise those of the interval they
        belong to, and the soil is the same bit for bit on any number of threads (after a
        fall-back too: the guard's test does not depend on the threads).  Once a
        tire node comes near a berm the soil has just changed (a cornering wheel riding
        onto its own berm), the kernel runs the tire after the soil for the rest of the run:
        :attr:`tire_after_soil` (tests/test_pipelined_interval.py)."""
        if not self.pipelined or self.time_stages:
            self.interval(pass_index, drv)
            return
        st = self.steps
        self._set_heading(drv)
        t0 = time.perf_counter()
        if self._pending_t is None:
            self.tire.step(st["n_sub"], st["dt"])
        else:
            self._launch_pending(pass_index, drv, st["n_sub"])
        self.stage_s["interval"] += time.perf_counter() - t0
        self.t += st["terrain_dt"]
        self._pending_t = self.t

    @property
    def recorded_t(self) -> float:
        """The time the time series and the soil have reached: a pending interval's tire
        (:meth:`pipelined_interval`) is one interval ahead of them."""
        return self.t if self._pending_t is None else self.t - self.steps["terrain_dt"]

    @property
    def tire_after_soil(self) -> bool:
        """Whether the pipelined interval has fallen back to the plain order (its tire after
        the soil) since the run began: a host copy, for reports and tests."""
        return bool(self.serial_tire[None])

    def drain(self, pass_index: int, drv) -> None:
        """The pending interval's soil and row (:meth:`pipelined_interval`), the tire held:
        at the end of every phase, and before a plain :meth:`interval`."""
        if self._pending_t is None:
            return
        t0 = time.perf_counter()
        self._launch_pending(pass_index, drv, 0)
        self.stage_s["interval"] += time.perf_counter() - t0
        self._pending_t = None

    def _launch_pending(self, pass_index: int, drv, n_sub: int) -> None:
        """The pipelined launch: the pending interval's soil and row beside ``n_sub`` sub-steps
        of the tire (0: none, a drain)."""
        sc, st, tr = self.sc, self.steps, self.terrain
        update = tr.update_plan(st["terrain_dt"], self.contact)
        if update != "fast":
            raise RuntimeError(f"the pipelined interval needs the fast update, not {update!r}")
        row, checks = self._row_args(pass_index, drv, self._pending_t)
        self._launch_pipelined(*self.tire.substep_args(n_sub, st["dt"]), tr, int(self.tire.pos.shape[0]),
                               bool(sc.coupling.cap_at_contact_pressure), float(st["terrain_dt"]), *row, *checks,
                               self.row_stage, self.serial_tire)
        self._pipelined_launches += 1
        self.recorder.advance()

    def _row_args(self, pass_index: int, drv, t: Optional[float] = None) -> Tuple[tuple, tuple]:
        """The row kernel's arguments (kernels.diagnostics.func_record_wheel) before the tire,
        contact and terrain blocks, and after them, for the interval that ends at ``t``
        (default self.t)."""
        sc, tr = self.sc, self.terrain
        row = (self.recorder.row, self.t if t is None else t, pass_index, rolling_radius(drv, sc.tire),
               sc.tire.unloaded_radius_m + 0.1, 0.5 * sc.tire.width_m, self.heading)
        checks = (tr.totals if sc.coupling.terrain else self.zero_totals, self.one_soil, self.grid_box, tr.base_z,
                  sc.tire.unloaded_radius_m, self.surface_work, self.health, self.recorder.buffer)
        return row, checks

    def _interval_launch(self, pass_index: int, drv, update: str, n_nodes: int, cap: bool) -> None:
        """interval() in one or two launches (self.launch; kernels.wheel_interval); ``update``:
        the terrain's part, "fast", "exact" (Terrain.update_plan, already readied) or "loads"."""
        st = self.steps
        self.t += st["terrain_dt"]
        row, checks = self._row_args(pass_index, drv)
        terrain = (self.terrain, WHEEL_UPDATES[update], int(n_nodes), bool(cap), float(st["terrain_dt"]))
        t0 = time.perf_counter()
        if self.launch == "one":
            self._launch_interval(*self.tire.substep_args(st["n_sub"], st["dt"]), *terrain, *row, *checks)
        else:
            self.tire.step(st["n_sub"], st["dt"])
            self._launch_terrain_interval(self.tire.rigid, self.contact.law, self.tire, self.contact, *terrain,
                                          *row, *checks)
        self.stage_s["interval"] += time.perf_counter() - t0
        self.recorder.advance()

    def check_health(self) -> None:
        """Raise RunStopped (a run failure, exit 1) if the diagnostics kernel set an error bit:
        one 0-d copy every CHECK_EVERY intervals and at each phase's end, not every step.
        The message names the first error's time, node and value and its likely cause."""
        word, node, t, value = (float(v) for v in self.health.to_numpy())
        if word != 0.0:
            raise RunStopped(health_message(int(word), int(node), t, value, self))

    def snapshot(self, pass_index: int) -> None:
        n = self.tire.n_nodes
        self.snapshots.append({"t_s": self.t, "pass": pass_index,
                               "pos": self.tire.pos.to_numpy()[:n].astype(np.float64),
                               "pressure": self.contact.pressure.to_numpy()[:n].astype(np.float64),
                               "tau": self.contact.tau.to_numpy()[:n].astype(np.float64)})

    def run(self) -> Dict:
        """Every pass, phase and terrain interval; returns the time series and timings.

        Resumable (engine.checkpoint): after :meth:`restore_state` the loop starts from the
        checkpoint's :class:`~engine.checkpoint.Position` instead of the first pass, and
        continues exactly as the interrupted run would have.  With a ``checkpointer``
        attribute (an engine.checkpoint.Checkpointer, set by engine.runner) the loop calls
        it at every safe point (the end of an interval, and of a pass), where it writes a
        checkpoint once its wall-time period has elapsed; SIGINT and SIGTERM are then held
        back to the next safe point, and a run stopped early (a signal, an error) writes one
        more checkpoint of its last safe point, unless its error word is set."""
        from .checkpoint import DeferSignals, Position

        sc = self.sc
        start = getattr(self, "_resume_at", None) or Position(snaps=sorted(sc.snapshot_times_s))
        self._resume_at = None
        hook = getattr(self, "checkpointer", None)
        total = sum(ph.duration_s for ph in sc.phases) * sc.passes
        progress = Progress(total_sim_s=max(total - self.t, 0.0), quiet=self.quiet, label="wheel")
        snaps = list(start.snaps)
        self._wall0 = wall0 = time.perf_counter() - start.wall_s
        first_interval_s = start.first_interval_s
        pass_ends = list(start.pass_ends)
        count = start.count
        self._at = start if hook is not None else None        # the last safe point (None: between them)
        defer = DeferSignals() if hook is not None else None

        def safe_point(pos: Position) -> None:
            self._at = pos
            if defer is not None:
                defer.release()                  # a signal held back stops the run here
            if hook is not None and hook.due():
                hook.write(self)

        try:
            with defer if defer is not None else contextlib.nullcontext(), frozen_gc() as freeze_new_objects:
                for p in range(start.pass_index, sc.passes):
                    resumed = p == start.pass_index and start.inside
                    if resumed:
                        t_pass = start.t_pass
                    else:
                        self._at = None
                        self.place(sc.phases[0].drivers)
                        t_pass = 0.0
                    for k, ph in enumerate(sc.phases):
                        if resumed and k < start.phase_index:
                            continue
                        within = resumed and k == start.phase_index
                        if not within:
                            self._at = None
                            apply_drivers(self.tire, ph.drivers)
                        n_intervals = max(1, int(round(ph.duration_s / self.steps["terrain_dt"])))
                        for n in range(start.interval if within else 0, n_intervals):
                            self._at = None
                            self.pipelined_interval(p, ph.drivers)
                            if first_interval_s is None and self.launched_every_kernel:
                                # the first interval compiles every kernel (or loads it from Taichi's
                                # offline cache; pipelined, the first two): timed apart so the steady
                                # rate can be reported
                                backend.sync()
                                first_interval_s = time.perf_counter() - wall0
                                self._first_sim_s = self.t        # (resumed: t since the run began)
                                freeze_new_objects()
                            count += 1
                            if count % CHECK_EVERY == 0:
                                self.check_health()
                            t_pass += self.steps["terrain_dt"]
                            while snaps and t_pass >= snaps[0]:
                                snaps.pop(0)
                                self.snapshot(p)
                            progress.advance(self.steps["terrain_dt"])
                            if hook is not None:
                                safe_point(Position(p, k, n + 1, True, t_pass, list(snaps), count, list(pass_ends),
                                                    time.perf_counter() - wall0, first_interval_s))
                        self.drain(p, ph.drivers)           # the phase's last soil and row
                        self.check_health()                 # every phase, however short
                    self._at = None
                    snaps = sorted(sc.snapshot_times_s)
                    pass_ends.append(self.t)
                    self.pass_ruts.append(self.steady_track_rut())
                    if hook is not None:
                        safe_point(Position(p + 1, 0, 0, False, 0.0, list(snaps), count, list(pass_ends),
                                            time.perf_counter() - wall0, first_interval_s))
        except BaseException as exc:
            if hook is not None and self._at is not None and not isinstance(exc, RunStopped):
                try:                 # the last safe point's state: Ctrl-C loses nothing since it
                    hook.write(self, reason="interrupted" if isinstance(exc, KeyboardInterrupt) else "failed")
                except Exception:    # e.g. the disk is full: the periodic checkpoint stays
                    pass
            progress.close()
            raise
        backend.sync()
        wall = time.perf_counter() - wall0
        progress.close()
        table = self.recorder.table()
        return {"timeseries": table, "pass_ends": pass_ends, "sim_time_s": self.t, "wall_time_s": wall,
                "first_interval": (first_interval_s, self._first_sim_s or self.steps["terrain_dt"]),
                "stage_s": dict(self.stage_s)}

    # ------------------------------------------------------------------ checkpoints (engine.checkpoint)
    def state_fields(self) -> Dict[str, "ti.Field"]:
        """Every Taichi field of this run's state (engine.checkpoint.state_fields): the
        terrain's, the contact's, the tire's and the run's own (recorder buffer included)."""
        from .checkpoint import state_fields

        return state_fields(self._state_roots())

    def _state_roots(self):
        """The state blocks a checkpoint walks, in order (names of its fields and caches)."""
        return [("terrain", self.terrain), ("contact", self.contact), ("tire", self.tire), ("run", self)]

    def checkpoint_state(self) -> Tuple[Dict[str, np.ndarray], Dict]:
        """(arrays, host record) of the run at its last safe point (see :meth:`run`), for
        engine.checkpoint.write_checkpoint; reads the device, changes nothing."""
        from .checkpoint import FIELD, ROWS, SNAP, Position, field_arrays, host_caches

        pos = getattr(self, "_at", None)
        if pos is None:
            raise RuntimeError("checkpoint_state: the run is not at a safe point (the end of an interval)")
        arrays: Dict[str, np.ndarray] = {}
        for name, fld in self.state_fields().items():
            arrays.update(field_arrays(name, fld))
        rec = self.recorder.state()
        arrays[ROWS] = rec.pop("rows")
        for k, snap in enumerate(self.snapshots):
            for key, value in snap.items():
                arrays[f"{SNAP}{k}/{key}"] = np.asarray(value)
        host = {"t": self.t, "position": pos.record(), "pass_ruts": list(self.pass_ruts),
                "snapshots": len(self.snapshots), "snapshot_keys": [list(s) for s in self.snapshots],
                "recorder": rec, "stage_s": dict(self.stage_s),
                "caches": {k: v for k, v in host_caches(self._state_roots()).items() if k != "run._wall0"},
                "fields": len([k for k in arrays if k.startswith(FIELD)])}
        assert isinstance(pos, Position)
        return arrays, host

    def restore_state(self, arrays: Dict[str, np.ndarray], host: Dict, where: str = "checkpoint") -> None:
        """Put this run (built for the checkpoint's scenario) into the checkpoint's state, so
        that :meth:`run` continues from its position; a checkpoint whose fields differ in
        name, shape or dtype from this run's is a one-line ConfigError (nothing changed)."""
        from .checkpoint import ROWS, SNAP, Position, check_fields, restore_fields, restore_host_caches

        fields = self.state_fields()
        check_fields(fields, arrays, where)
        if host["recorder"]["chunk"] != self.recorder.chunk:
            raise ConfigError(f"{where}: recorder chunk {host['recorder']['chunk']} where this config makes "
                              f"{self.recorder.chunk} rows (expected a checkpoint of this run)")
        restore_fields(fields, arrays, where)
        self.recorder.restore(arrays[ROWS], host["recorder"]["row"])
        self.snapshots = [{key: (arrays[f"{SNAP}{k}/{key}"] if arrays[f"{SNAP}{k}/{key}"].ndim else
                                 arrays[f"{SNAP}{k}/{key}"].item()) for key in keys}
                          for k, keys in enumerate(host["snapshot_keys"])]
        self.pass_ruts = list(host["pass_ruts"])
        self.t = float(host["t"])
        self.stage_s = {k: float(host["stage_s"].get(k, 0.0)) for k in STAGES}
        restore_host_caches(self._state_roots(), host["caches"])    # terrain._decay_dt and the like
        self._heading_of = None              # the heading field is restored; rewritten (same values) on use
        self._resume_at = Position(**host["position"])

    def steady_track(self) -> Optional[Tuple[float, float]]:
        """(x_from, x_to): the track the axle crossed in this pass's steady window, as the soil
        has it now: from the axle's position at the window's start to one column behind the
        rearmost node still in contact (the soil there has been left by the whole contact
        patch, rebound included). None without rows in the window."""
        window = steady_window(self.sc)
        rows = steady_rows(self.recorder.table(), self.t, window)
        if len(rows) == 0:
            return None
        c = {name: i for i, name in enumerate(WHEEL_COLUMNS)}
        x_from = float(rows[0, c["x_m"]])
        n = self.tire.n_nodes
        in_contact = self.contact.pressure.to_numpy()[:n] > 0.0
        x_to = float(rows[-1, c["x_m"]])
        if in_contact.any():
            x_to = float(self.tire.pos.to_numpy()[:n, 0][in_contact].min())
        return x_from, x_to - self.terrain.dx

    def steady_track_rut(self) -> Optional[float]:
        """Mean rut over the steady track (:meth:`steady_track`) under the tread (m).

        The time series' rut, a fixed distance behind the axle, reads the start of the
        track early in a pass, where the wheel settled and spun up: that is no steady rut.
        None when the window's track is shorter than one column.
        """
        track = self.steady_track()
        if track is None:
            return None
        mask = self._track_columns(*track)
        if not mask.any():
            return None
        return float(np.mean(self.rut_map()[mask]))

    def soil_balance(self, fields: Optional[Dict[str, np.ndarray]] = None) -> Dict[str, float]:
        """Volume and energy balance over the steady track (engine.soil_balance); {} without
        a terrain grid, a Bekker contact or a steady track."""
        track = self.steady_track()
        if not self.sc.coupling.terrain or self.contact.law == LAWS["penalty"] or track is None:
            return {}
        law = contact_parameters(self.sc.soil, self.sc.contact, self.sc.tire, self.sc.terrain)
        window = steady_window(self.sc)
        rates = contact_work_rates(steady_rows(self.recorder.table(), self.t, window), WHEEL_COLUMNS)
        return soil_balance(fields if fields is not None else self.fields(), law, *track,
                            contact_surface="berm" if self.one_soil else "flat", rates=rates)

    # ------------------------------------------------------------------ results
    def fields(self) -> Dict[str, np.ndarray]:
        out = self.terrain.fields() if self.sc.coupling.terrain else {
            "grid_origin": np.array([*self.terrain.origin, self.terrain.base_z]),
            "grid_spacing": np.array([self.terrain.dx, self.terrain.dx, self.terrain.h0])}
        if self.sc.coupling.terrain:
            out.update(self.terrain.state_arrays())
        out["bekker_lowest"] = self.contact.lowest.to_numpy().astype(np.float64)
        out["bekker_rut"] = self.contact.bekker_rut()
        out["rut_depth"] = self.rut_map()
        return out

    # ------------------------------------------------------------------ reuse (engine.study)
    def rewind(self, sc: WheelScenario, source: str = "<scenario>") -> "WheelRun":
        """Return this run to the state it had just after construction, now for ``sc``; returns self.

        ``sc`` must have this run's static signature (engine.study.static_signature): the
        same tire, soil, grid, stress, contact, coupling, tire_dt_s, terrain_state and
        backend; only the drivers, phases, passes, start position, snapshot times, steady
        window and outputs may differ.  Every field is kept, so the kernels Taichi compiled
        for them (keyed on the state blocks and fields passed as ``ti.template()``) run
        again without compiling or loading from the offline cache: a sweep worker pays the
        start-up once per signature.  A rewound run gives the same results as a new
        ``WheelRun(sc)``, bit for bit (tests/test_study.py).
        """
        steps = tire_time_step(sc, source)
        if steps["n_sub"] != self.steps["n_sub"] or steps["dt"] != self.steps["dt"]:
            raise ValueError("rewind: the scenario's tire sub-step differs from this run's; build a new WheelRun")
        self.sc, self.steps = sc, steps
        tire, contact = self.tire, self.contact
        # the tire as a new Tire of its spec (Tire.renew), with this run's soil attached again
        tire.renew()
        tire.attach_soil(contact)
        # the contact: node state, and the Bekker memory and surface of an untouched grid
        contact.reset_nodes()
        contact.normal_work_total.fill(0.0)
        self.health.fill(0.0)
        contact.lowest.fill(0.0)
        contact.own_surface.fill(0.0)
        self.terrain.renew()
        self.terrain.flow_contact = self.contact
        if sc.terrain_state:
            self.load_state(Path(sc.terrain_state), source)
        self.surface_work.fill(0.0)
        self.heading.fill(0.0)
        self._heading_of = None
        self.zero_totals.fill(0.0)
        self.row_stage.fill(0.0)
        self.serial_tire.fill(0)
        self._pending_t = None
        self._pipelined_launches = 0
        self._first_sim_s = None
        # the recorder: empty; its buffer (a kernel argument) kept when it is large enough
        chunk = max(1, min(2048, self.rows_per_pass() * sc.passes))
        if chunk <= self.recorder.chunk:
            self.recorder.buffer.fill(0.0)
            self.recorder.row = 0
            self.recorder._host = []
        else:
            self.recorder = Recorder(WHEEL_COLUMNS, chunk=chunk)
        self.t = 0.0
        self.stage_s = {k: 0.0 for k in STAGES}
        self.snapshots = []
        self.pass_ruts = []
        return self


def steady_window(sc: WheelScenario) -> float:
    """The steady window's length, s: ``steady_window_s``, by default half the last phase."""
    return sc.steady_window_s or 0.5 * sc.phases[-1].duration_s


def steady_rows(table: np.ndarray, t_end: float, window_s: float) -> np.ndarray:
    """The rows of a wheel time series in the steady window (t_end - window, t_end]."""
    t = table[:, WHEEL_COLUMNS.index("t_s")]
    return table[(t > t_end - window_s - 1e-12) & (t <= t_end + 1e-12)]


def steady_means(table: np.ndarray, t_end: float, window_s: float) -> Dict[str, float]:
    """Means of the wheel columns over [t_end - window, t_end]."""
    c = {name: i for i, name in enumerate(WHEEL_COLUMNS)}
    rows = steady_rows(table, t_end, window_s)
    if len(rows) == 0:
        return {}
    m = rows.mean(axis=0)
    sink = max(m[c["sinkage_left_m"]], m[c["sinkage_right_m"]], m[c["sinkage_belt_m"]])
    return {"window_s": [t_end - window_s, t_end], "drawbar_pull_n": m[c["fx_n"]], "torque_nm": m[c["my_nm"]],
            "sinkage_m": sink, "fz_n": m[c["fz_n"]], "fy_n": m[c["fy_n"]], "mz_nm": m[c["mz_nm"]],
            "rut_depth_m": m[c["rut_depth_m"]], "soil_energy_j": rows[-1, c["soil_energy_j"]],
            "slip_ratio": m[c["slip_ratio"]], "slip_angle_deg": m[c["slip_angle_deg"]],
            "forward_speed_m_s": m[c["forward_speed_m_s"]], "omega_rad_s": m[c["omega_rad_s"]],
            "surface_work_j": rows[-1, c["surface_work_j"]], "max_pressure_pa": m[c["max_pressure_pa"]]}


def run_wheel(sc: WheelScenario, source: str = "<scenario>", quiet: bool = True,
              sim: Optional[WheelRun] = None) -> Dict:
    """Run a wheel scenario; returns tables, fields, snapshots and the summary.

    ``sim``: a :class:`WheelRun` built for ``sc`` or rewound to it (:meth:`WheelRun.rewind`),
    to reuse its fields and compiled kernels; None builds a new one."""
    if sim is None:
        sim = WheelRun(sc, source, quiet)
    elif sim.sc is not sc:
        raise ValueError("run_wheel: sim was built for another scenario (call sim.rewind(sc) first)")
    res = sim.run()
    window = steady_window(sc)
    passes = []
    for p, t_end in enumerate(res["pass_ends"]):
        rec = steady_means(res["timeseries"], t_end, window)
        rec["pass"] = p + 1
        if sim.pass_ruts[p] is not None:      # the steady track's rut, not the start's
            rec["rut_depth_m"] = sim.pass_ruts[p]
        # new sinkage of this pass: below the rut the earlier passes left (multi-pass)
        rec["pass_sinkage_m"] = rec.get("sinkage_m", 0.0) - (passes[-1]["rut_depth_m"] if passes else 0.0)
        passes.append(rec)
    summary = {"scenario": "wheel", "tire": sc.tire.name, "soil": sc.soil.name,
               "normal_law": sc.contact.normal_law, "terrain": sc.coupling.terrain,
               "surface": sc.coupling.surface,
               "tire_dt_s": sim.steps["dt"], "tire_dt_limit_s": sim.steps["limit"],
               "terrain_dt_s": sim.steps["terrain_dt"], "substeps_per_update": sim.steps["n_sub"],
               **{k: v for k, v in passes[-1].items() if k != "pass"}, "passes": passes,
               "stage_time_s": res["stage_s"],
               "precompression_source": precompression_source(sc.soil),
               "slip_definition": "SAE: (omega R_e - V_x) / max(omega R_e, V_x), R_e = "
                                  f"{rolling_radius(sc.phases[-1].drivers, sc.tire):.4f} m"}
    if not math.isfinite(summary.get("sinkage_m", 0.0)) or not math.isfinite(summary.get("fz_n", 0.0)):
        raise RuntimeError("the run diverged (non-finite sinkage or force); reduce tire_dt_s")
    fields = sim.fields()
    balance = sim.soil_balance(fields)
    if balance:
        summary["soil_balance"] = balance
    if sim.terrain.displaces:
        summary["soil_flow_m3"] = sim.terrain.flow_host()
    return {"timeseries": res["timeseries"], "fields": fields, "snapshots": sim.snapshots,
            "summary": summary, "sim_time_s": res["sim_time_s"], "wall_time_s": res["wall_time_s"],
            "first_interval": res["first_interval"],
            "n_steps": int(round(res["sim_time_s"] / sim.steps["dt"])), "sim": sim}


class Spindle:
    """Co-simulation at the wheel spindle (seed 004: "interface begins at the wheel spindle").

    A vehicle model in another code owns the spindle's motion.  Each :meth:`advance`
    takes the spindle pose and velocity, holds the rim to them for ``dt`` (tire
    sub-steps, contact, terrain updates as in a run) and returns the mean force and
    moment the soil exerts on the wheel, about the spindle centre, in world axes, which
    the vehicle model applies to its wheel carrier.  For the deformable tire this is the
    load the tire passes to the rim once its own inertia has settled (within the
    tire's transient of a few ms).

        spindle = Spindle("configs/scenarios/rolling_ltx.yaml")   # or a loaded WheelScenario
        out = spindle.advance(position, rotation, velocity, omega, dt=0.01)
        out["force_n"], out["moment_nm"]
    """

    def __init__(self, sc: Union[WheelScenario, str, Path], source: str = "<scenario>"):
        if isinstance(sc, (str, Path)):
            source = str(sc)
            sc = load_scenario(sc)[0]
            if not isinstance(sc, WheelScenario):
                raise ConfigError(f"{source}: kind: expected wheel for a Spindle (got {sc.kind!r})")
        self.run = WheelRun(sc, source, quiet=True)
        self.sc = sc
        drv = sc.phases[0].drivers
        self.run.place(drv)
        self.drivers = drv
        self.tire = self.run.tire
        self.tire.hold([kt.HOLD_SPEED] * 6, [0.0] * 6)
        self.tire.rim_force[None] = [0.0, 0.0, 0.0]
        self.tire.rim_torque[None] = [0.0, 0.0, 0.0]

    def advance(self, position, rotation, velocity, omega, dt: float) -> Dict[str, np.ndarray]:
        real = self.tire.info.real_np
        R = np.asarray(rotation, float)
        w = np.asarray(omega, float)
        self.tire.X[None] = np.asarray(position, float).astype(real)
        self.tire.R[None] = R.astype(real)
        self.tire.drive_frame[None] = R.astype(real)
        self.tire.hold([kt.HOLD_SPEED] * 6, list(np.asarray(velocity, float)) + list(R.T @ w))
        n = max(1, int(round(dt / self.run.steps["terrain_dt"])))
        first = self.run.recorder.row
        if first + n > self.run.recorder.chunk:
            self.run.recorder.flush()
            first = 0
        for _ in range(n):
            self.run.interval(0, self.drivers)
        self.run.check_health()
        rows = self.run.recorder.buffer.to_numpy()[first:first + n].astype(np.float64)
        c = {name: i for i, name in enumerate(WHEEL_COLUMNS)}
        h = heading_frame(self.drivers)
        f_h = rows[:, [c["fx_n"], c["fy_n"], c["fz_n"]]].mean(axis=0)
        m_h = rows[:, [c["mx_nm"], c["my_nm"], c["mz_nm"]]].mean(axis=0)
        # the my column is the driving torque, minus the soil's moment about the spin axis
        # (the heading's y axis but for camber, which the co-simulation's rotation carries)
        m_world = h @ np.array([m_h[0], -m_h[1], m_h[2]])
        return {"force_n": h @ f_h, "moment_nm": m_world, "t_s": self.run.t,
                "sinkage_m": float(rows[-1, [c["sinkage_left_m"], c["sinkage_right_m"], c["sinkage_belt_m"]]].max())}
