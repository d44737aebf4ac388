"""Run a scenario file end to end: validate, start the backend, simulate, write the run directory.

The CLI, the examples and the tests all come through :func:`run_scenario`, so a
scenario behaves the same whichever face starts it.  Validation happens before the
output directory is touched: bad input never leaves a half-made run behind.

What differs between scenario kinds (``kind:`` in the file) lives in one registry,
:data:`KINDS`: each :class:`ScenarioKind` names its input check, its simulation, its
figures and its lines of the summary screen.  Adding a kind is a pydantic model in
``config.SCENARIO_KINDS`` and one entry here; nothing else switches on the kind.
"""
from __future__ import annotations

import dataclasses
import datetime as _dt
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np

from . import backend
from .config import load_scenario, scenario_path
from .outputs import RunDirectory, RunStatus, check_out_dir, clear_run_dir, meta_record

NpzSet = Dict[str, np.ndarray]


@dataclasses.dataclass
class Simulated:
    """What a kind's simulation hands the runner: host data only, no live simulation objects.

    Attributes:
        columns: header of ``timeseries.csv``.
        timeseries: (rows, len(columns)) array, SI units.
        fields: the arrays of ``fields.npz``.
        summary: the ``summary.json`` record.
        sim_time_s: simulated time (0 for static solves).
        wall_time_s: wall time of the simulation.
        n_steps: time steps (or static solves) taken.
        first_interval: (wall s, simulated s) of a wheel run's first terrain interval, or None.
        extra_npz: more ``.npz`` files beside ``fields.npz``, file name -> arrays.
    """

    columns: List[str]
    timeseries: np.ndarray
    fields: NpzSet
    summary: Dict[str, Any]
    sim_time_s: float
    wall_time_s: float
    n_steps: int
    first_interval: Optional[Tuple[float, float]] = None
    extra_npz: Dict[str, NpzSet] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class ScenarioKind:
    """One ``kind:`` of scenario file: everything the runner and the CLI do differently for it.

    Attributes:
        name: the ``kind:`` value.
        simulate: ``(scenario, source, quiet) -> Simulated``.
        plot: ``(run_dir, summary, columns, timeseries, fields, extra_npz) -> None``: the
            figures, from a finished run's data (so ``terratire plot`` redraws them from files).
        screen: ``summary -> [lines]``: this kind's lines of the summary screen.
        check: ``(scenario, source) -> None``: refuses bad input (a time step above its
            stability limit) before anything is written; None when there is nothing to check.
        vtk: the kind honours ``vtk: true`` (ParaView files of the soil and the tire).
        checkpoints: the kind can checkpoint and resume (engine.checkpoint): its ``simulate``
            then also takes ``checkpoint=`` (a Checkpointer) and ``resume=`` (the restored run).
    """

    name: str
    simulate: Callable[[Any, str, bool], Simulated]
    plot: Callable[[RunDirectory, Dict, List[str], np.ndarray, NpzSet, Dict[str, NpzSet]], None]
    screen: Callable[[Dict], List[str]]
    check: Optional[Callable[[Any, str], Any]] = None
    vtk: bool = False
    checkpoints: bool = False


@dataclasses.dataclass
class RunResult:
    """What :func:`run_scenario` returns (everything in it is also in the run directory).

    Attributes:
        run_dir: the run directory.
        kind: the scenario kind.
        summary: the ``summary.json`` record.
        meta: the ``meta.json`` record.
        columns: header of ``timeseries.csv``.
        timeseries: the rows of ``timeseries.csv``.
        files: names of the files written into ``run_dir``.
    """

    run_dir: Path
    kind: str
    summary: Dict[str, Any]
    meta: Dict[str, Any]
    columns: List[str]
    timeseries: np.ndarray
    files: List[str]


# --------------------------------------------------------------------------- plate_load
def _simulate_plate(sc, source: str, quiet: bool) -> Simulated:
    from .plate import TIMESERIES_COLUMNS, run_plate

    res = run_plate(sc, quiet=quiet)
    return Simulated(list(TIMESERIES_COLUMNS), res["timeseries"], res["fields"][0], res["summary"],
                     res["sim_time_s"], res["wall_time_s"], res["n_steps"],
                     extra_npz={f"fields_plate{k}.npz": f for k, f in enumerate(res["fields"][1:], start=1)})


def _plot_plate(run_dir, summary, columns, timeseries, fields, extra_npz) -> None:
    from .plots import plot_plate_run

    plot_plate_run(run_dir.path, summary, timeseries, fields, run_dir.save_figure)


def _screen_plate(s: Dict) -> List[str]:
    lines = [f"  plate {pl['plate_size_m'] * 1e3:.0f} mm: max sinkage {pl['max_sinkage_m'] * 1e3:.2f} mm, "
             f"soil energy {pl['soil_energy_j']:.3g} J over {len(pl['cycles'])} cycles" for pl in s["plates"]]
    fit = s.get("bekker_fit")
    if fit:
        lines.append(f"  Bekker fit: n {fit['n']:.3f}, k_c {fit['k_c'] / 1e3:.4g} kN/m^(n+1), "
                     f"k_phi {fit['k_phi'] / 1e3:.5g} kN/m^(n+2) (R^2 {fit['r2_loglog']:.4f})")
    return lines


# --------------------------------------------------------------------------- static_load
def _check_static(sc, source: str) -> None:
    from .checks import check_static

    check_static(sc, source)


def _simulate_static(sc, source: str, quiet: bool) -> Simulated:
    from .tire import STATIC_COLUMNS, run_static_load

    res = run_static_load(sc, source)
    return Simulated(list(STATIC_COLUMNS), res["timeseries"], res["fields"], res["summary"], res["sim_time_s"],
                     res["wall_time_s"], res["n_steps"])


def _plot_static(run_dir, summary, columns, timeseries, fields, extra_npz) -> None:
    from .plots import plot_static_run

    plot_static_run(run_dir.path, summary, timeseries, fields, run_dir.save_figure)


def _screen_static(s: Dict) -> List[str]:
    lines = [f"  {r['load_n']:.0f} N: deflection {r['deflection_m'] * 1e3:.2f} mm, contact length "
             f"{r['contact_length_m'] * 1e3:.0f} mm" for r in s["loads"]]
    lines.append(f"  vertical stiffness {s['vertical_stiffness_n_m'] / 1e3:.1f} kN/m")
    return lines


# --------------------------------------------------------------------------- wheel
def _check_wheel(sc, source: str) -> None:
    """The sub-step and its count, the phases against the terrain interval, the path on the grid,
    the grid's memory and the terrain_state file (engine.checks)."""
    from .checks import check_wheel

    check_wheel(sc, source)


def _check_plate(sc, source: str) -> None:
    from .checks import check_plate

    check_plate(sc, source)


def _simulate_wheel(sc, source: str, quiet: bool, checkpoint=None, resume=None) -> Simulated:
    """``checkpoint``: an engine.checkpoint.Checkpointer the run calls at its safe points;
    ``resume``: a WheelRun of ``sc`` restored from a checkpoint (terratire resume) to continue."""
    from .simulation import WHEEL_COLUMNS, WheelRun, run_wheel

    sim = resume if resume is not None else WheelRun(sc, source, quiet)
    sim.checkpointer = checkpoint
    res = run_wheel(sc, source, quiet=quiet, sim=sim)
    extra = {"contact_snapshots.npz": snapshot_arrays(res["snapshots"])} if res["snapshots"] else {}
    return Simulated(list(WHEEL_COLUMNS), res["timeseries"], res["fields"], res["summary"], res["sim_time_s"],
                     res["wall_time_s"], res["n_steps"], res["first_interval"], extra)


def _plot_wheel(run_dir, summary, columns, timeseries, fields, extra_npz) -> None:
    from .plots import plot_wheel_run

    plot_wheel_run(run_dir.path, summary, columns, timeseries, fields, extra_npz.get("contact_snapshots.npz"),
                   run_dir.save_figure)


def _screen_wheel(s: Dict) -> List[str]:
    w = s.get("window_s") or [0.0, 0.0]
    lines = [f"  {s['tire']}, {s['normal_law']} contact; steady means over t = {w[0]:.2f}..{w[1]:.2f} s:",
             f"  drawbar pull {s['drawbar_pull_n']:.1f} N, driving torque {s['torque_nm']:.1f} N m, "
             f"Fz {s['fz_n']:.0f} N, Fy {s['fy_n']:.1f} N",
             f"  sinkage {s['sinkage_m'] * 1e3:.1f} mm, rut {s['rut_depth_m'] * 1e3:.1f} mm, "
             f"slip {s['slip_ratio']:.3f}, slip angle {s['slip_angle_deg']:.1f} deg, "
             f"soil energy {s['soil_energy_j']:.3g} J"]
    if len(s.get("passes", [])) > 1:
        lines.append("  per pass: " + "; ".join(f"{p['pass']}: DP {p['drawbar_pull_n']:.0f} N, new sinkage "
                                               f"{p['pass_sinkage_m'] * 1e3:.1f} mm" for p in s["passes"]))
    lines.append(f"  tire dt {s['tire_dt_s']:.3g} s (limit {s['tire_dt_limit_s']:.3g} s), terrain every "
                 f"{s['terrain_dt_s'] * 1e3:.2f} ms")
    return lines


KINDS: Dict[str, ScenarioKind] = {k.name: k for k in (
    ScenarioKind("plate_load", _simulate_plate, _plot_plate, _screen_plate, check=_check_plate),
    ScenarioKind("static_load", _simulate_static, _plot_static, _screen_static, check=_check_static),
    ScenarioKind("wheel", _simulate_wheel, _plot_wheel, _screen_wheel, check=_check_wheel, vtk=True,
                 checkpoints=True),
)}


# --------------------------------------------------------------------------- running
def default_out_dir(kind: str, scenario: Optional[str] = None) -> Path:
    """``runs/<scenario>_<timestamp>-<n>`` (the scenario file's name, else the kind), where n
    counts up from 1 past every run already there, so runs started in the same second, or
    by several processes at once, each get a folder of their own (made here, empty)."""
    name = Path(scenario).stem if scenario else kind
    name = "".join(c if c.isalnum() or c in "-_." else "_" for c in name) or kind
    base = Path("runs") / f"{name}_{_dt.datetime.now().strftime('%Y%m%d-%H%M%S')}"
    n = 1
    while True:
        path = base.with_name(f"{base.name}-{n}")
        try:
            path.mkdir(parents=True)           # atomic: another process taking the name gets FileExistsError
            return path
        except FileExistsError:
            n += 1
        except OSError:                        # let check_out_dir report an unwritable runs/
            return path


def backend_overrides(arch: Optional[str], threads: Optional[int], precision: Optional[str]) -> List[str]:
    """CLI backend flags as ``--set`` overrides, so ``config.yaml`` records them."""
    out = []
    if arch:
        out.append(f"run.arch={arch}")
    if threads is not None:
        out.append(f"run.threads={int(threads)}")
    if precision:
        out.append(f"run.precision={precision}")
    return out


def _live_wheel_run(exc: BaseException):
    """The WheelRun whose simulation raised ``exc``, found in the traceback's frames (the
    ``self`` of WheelRun.run or the ``sim`` of run_wheel), or None if it was never built."""
    from .simulation import WheelRun

    tb, found = exc.__traceback__, None
    while tb is not None:
        loc = tb.tb_frame.f_locals
        for name in ("self", "sim"):
            if isinstance(loc.get(name), WheelRun):
                found = loc[name]
        tb = tb.tb_next
    return found


def keep_partial(run_dir: RunDirectory, sc, exc: BaseException) -> Dict[str, Any]:
    """Write what an unfinished wheel run computed (its time series up to the last interval
    recorded, the soil and Bekker memory, the contact snapshots taken) and a summary marked
    incomplete; returns the fields for status.json (sim_time_s, partial, files)."""
    sim = _live_wheel_run(exc) if sc.kind == "wheel" else None
    if sim is None:
        return {"partial": False}
    from .simulation import WHEEL_COLUMNS

    try:
        table = sim.recorder.table()
        fields = sim.fields()
        snaps = list(sim.snapshots)
    except Exception as read_exc:          # the backend itself failed: nothing can be read back
        return {"partial": False, "partial_error": f"{type(read_exc).__name__}: {read_exc}"}
    run_dir.write_csv("timeseries.csv", list(WHEEL_COLUMNS), table)
    run_dir.write_npz("fields.npz", fields)
    if snaps:
        run_dir.write_npz("contact_snapshots.npz", snapshot_arrays(snaps))
    # the time the rows and the soil reached (a pipelined run's tire is an interval ahead)
    sim_t = getattr(sim, "recorded_t", sim.t)
    run_dir.write_json("summary.json", {"scenario": sc.kind, "complete": False, "sim_time_s": sim_t,
                                        "rows": int(len(table)), "tire": sc.tire.name, "soil": sc.soil.name,
                                        "note": "an unfinished run: time series and fields up to sim_time_s; "
                                                "no steady means"})
    return {"partial": True, "sim_time_s": sim_t, "rows": int(len(table))}


def check_checkpoint_every(every: Optional[float], kind: str, source: str) -> None:
    """``--checkpoint-every``: a finite number of seconds > 0, for a kind that checkpoints."""
    import math

    from .yaml_io import ConfigError

    if every is None:
        return
    if not isinstance(every, (int, float)) or not math.isfinite(every) or every <= 0:
        raise ConfigError(f"--checkpoint-every {every}: expected a finite number of seconds > 0")
    if not KINDS[kind].checkpoints:
        raise ConfigError(f"{source}: kind: {kind}: --checkpoint-every is for wheel runs (a {kind} run has no "
                          f"checkpoints; expected kind: wheel)")


def run_scenario(path, overrides: Optional[List[str]] = None, out: Optional[Path] = None,
                 quiet: bool = True, arch: Optional[str] = None, threads: Optional[int] = None,
                 precision: Optional[str] = None, overwrite: Optional[bool] = None,
                 checkpoint_every: Optional[float] = None) -> RunResult:
    """Run the scenario at ``path`` (a file, or a shipped scenario's name) and write its run directory.

    ``out`` is checked before anything is simulated (:func:`outputs.check_out_dir`): a file,
    a path below a file or an unwritable place is refused; ``overwrite=False`` (``terratire
    run``) also refuses a non-empty folder, ``True`` (``--overwrite``) clears it first, and
    ``None`` writes into an existing folder as before.

    The run directory holds ``status.json`` from the moment it is made (outputs.RunStatus):
    ``running``, then ``complete``, ``failed`` or ``interrupted``.  A wheel run that fails or
    is interrupted keeps what it computed (:func:`keep_partial`) before the exception goes on.

    ``checkpoint_every`` (s of wall time; wheel runs): write ``checkpoint.npz`` that often,
    and when the run stops early (engine.checkpoint), so that :func:`resume_run` can
    continue it; a run that completes removes its checkpoint."""
    source = str(scenario_path(path))
    sc, resolved = load_scenario(source, list(overrides or []) + backend_overrides(arch, threads, precision))
    kind = KINDS[sc.kind]
    check_checkpoint_every(checkpoint_every, sc.kind, source)
    if kind.check is not None:          # refuse bad input (dt, grid, path, memory) before anything is written
        kind.check(sc, source)
    made, runs_existed = None, Path("runs").exists()
    if out is None:
        out = made = default_out_dir(sc.kind, source)
    try:
        out = check_out_dir(out, overwrite if made is None else None)
        info = backend.init(sc.run.arch, sc.run.threads, sc.run.precision)
    except BaseException:
        if made is not None:              # the empty default folder (and runs/) were made here: leave nothing
            for folder in (made, made.parent) if not runs_existed else (made,):
                if folder.is_dir() and not any(folder.iterdir()):
                    folder.rmdir()
        raise
    if overwrite and out.is_dir():
        clear_run_dir(out)
    run_dir = RunDirectory(out)
    status = RunStatus(run_dir, sc.kind, source)
    return _simulate_and_write(run_dir, status, sc, kind, source, info, quiet, resolved, checkpoint_every)


def _simulate_and_write(run_dir: RunDirectory, status: RunStatus, sc, kind: ScenarioKind, source: str, info,
                        quiet: bool, resolved: Optional[Dict], checkpoint_every: Optional[float],
                        resume=None) -> RunResult:
    """The run's simulation and its files (``resolved``: config.yaml to write; None when it is
    there already, on a resume); status.json says how it ended."""
    extra: Dict[str, Any] = {}
    checkpointer = None
    if checkpoint_every is not None:
        from .checkpoint import Checkpointer

        checkpointer = extra["checkpoint"] = Checkpointer(run_dir.path, checkpoint_every, sc)
    if resume is not None:
        extra["resume"] = resume
    simulated = False
    try:
        if resolved is not None:
            run_dir.write_yaml("config.yaml", resolved)
        else:
            run_dir.written.append("config.yaml")
        res = kind.simulate(sc, source, quiet, **extra)
        simulated = True
        run_dir.write_csv("timeseries.csv", res.columns, res.timeseries)
        run_dir.write_npz("fields.npz", res.fields)
        for name, arrays in res.extra_npz.items():
            run_dir.write_npz(name, arrays)
        run_dir.write_json("summary.json", res.summary)
        meta = meta_record(info, res.sim_time_s, res.wall_time_s, sc.kind, {"steps": res.n_steps},
                           res.first_interval)
        run_dir.write_json("meta.json", meta)
        if sc.figures:
            kind.plot(run_dir, res.summary, res.columns, res.timeseries, res.fields, res.extra_npz)
        if kind.vtk and sc.vtk:
            from .vtk_export import export_run

            run_dir.written += [p.name for p in export_run(run_dir.path)]
    except BaseException as exc:
        state = "interrupted" if isinstance(exc, KeyboardInterrupt) else "failed"
        where = "after the simulation, writing its files" if simulated else "during the simulation"
        message = " ".join(str(exc).split()) or type(exc).__name__
        try:                              # never let the record of a failure hide the failure itself
            kept = {"partial": False} if simulated else keep_partial(run_dir, sc, exc)
        except Exception as keep_exc:     # e.g. the disk that failed the run is full
            kept = {"partial": False, "partial_error": f"{type(keep_exc).__name__}: {keep_exc}"}
        if checkpointer is not None:
            kept["checkpoint"] = _checkpoint_record(checkpointer)
        try:
            status.finish(state, message=f"{where}: {message}", **kept)
        except Exception:
            pass
        raise
    done = {}
    if checkpointer is not None:          # a complete run needs no checkpoint (resume refuses it)
        done["checkpoints_written"] = checkpointer.stats["count"]
        checkpointer.remove()
    status.finish("complete", sim_time_s=res.sim_time_s, partial=False, **done)
    return RunResult(run_dir.path, sc.kind, res.summary, meta, res.columns, res.timeseries, run_dir.written)


def _checkpoint_record(ck) -> Dict[str, Any]:
    """status.json's ``checkpoint``: the file, the simulated time it holds, its size and write time."""
    from .checkpoint import CHECKPOINT_FILE

    err = {"error": ck.stats["error"]} if ck.stats.get("error") else {}
    if not ck.path.is_file():
        return {"file": None, "note": "no checkpoint was written (the run stopped before its first safe point "
                                      "or its error word was set)", **err}
    return {"file": CHECKPOINT_FILE, "sim_time_s": ck.stats["sim_time_s"], "bytes": ck.path.stat().st_size,
            "write_s": ck.stats["write_s"], "written": ck.stats["count"], **err}


def resume_run(run_dir, quiet: bool = True, checkpoint_every: Optional[float] = None) -> RunResult:
    """Continue an interrupted or failed wheel run from its ``checkpoint.npz`` (``terratire resume``).

    The run directory's ``config.yaml`` is the scenario; the checkpoint must be one of it: its
    signature (the validated scenario, precision and threads included) and every field's
    name, shape and dtype must match, or the resume is refused with one line
    (ConfigError, exit 2), as it is for a complete run, a run still running or a folder
    without a checkpoint.  The run then finishes writing its directory exactly as an
    uninterrupted run would have (status complete, the checkpoint removed); at one CPU
    thread its files equal the uninterrupted run's bit for bit.  ``checkpoint_every``: go
    on checkpointing (default: the period of the interrupted run)."""
    from .checkpoint import CHECKPOINT_FILE, first_difference, read_checkpoint, scenario_signature
    from .outputs import read_status
    from .yaml_io import ConfigError

    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise ConfigError(f"{run_dir}: not a folder (expected the run directory of an interrupted run)")
    status_rec = read_status(run_dir)
    if status_rec is not None and status_rec.get("state") == "complete":
        raise ConfigError(f"{run_dir}: status.json: the run is complete (nothing to resume)")
    if status_rec is not None and status_rec.get("state") == "running" and _alive(status_rec.get("pid")):
        raise ConfigError(f"{run_dir}: status.json: the run is still running (pid {status_rec.get('pid')}; "
                          f"expected an interrupted or failed run)")
    ck_path = run_dir / CHECKPOINT_FILE
    if not ck_path.is_file():
        raise ConfigError(f"{run_dir}: {CHECKPOINT_FILE}: missing (expected a run made with "
                          f"terratire run --checkpoint-every SECONDS that stopped after its first checkpoint)")
    if not (run_dir / "config.yaml").is_file():
        raise ConfigError(f"{run_dir}: config.yaml: missing (expected the run's resolved config)")
    source = str(run_dir / "config.yaml")
    sc, _ = load_scenario(source)
    kind = KINDS[sc.kind]
    if not kind.checkpoints:
        raise ConfigError(f"{source}: kind: {sc.kind}: only wheel runs resume (expected kind: wheel)")
    where = f"{run_dir}: {CHECKPOINT_FILE}"
    arrays, host = read_checkpoint(ck_path, where)
    diff = first_difference(host.get("signature", {}).get("scenario"), scenario_signature(sc)["scenario"])
    if diff:
        raise ConfigError(f"{source}: no longer the checkpoint's scenario: {diff} (expected the config the run "
                          f"was started with)")
    if kind.check is not None:
        kind.check(sc, source)
    every = checkpoint_every if checkpoint_every is not None else host.get("every_s")
    check_checkpoint_every(every, sc.kind, source)
    info = backend.init(sc.run.arch, sc.run.threads, sc.run.precision)
    from .simulation import WheelRun

    sim = WheelRun(sc, source, quiet)
    sim.restore_state(arrays, host, where)          # a field of another shape: refused, nothing written
    del arrays
    rd = RunDirectory(run_dir)
    status = RunStatus(rd, sc.kind, (status_rec or {}).get("scenario", source),
                       resumed={**(status_rec or {}), "resume_from_s": host.get("t")})
    return _simulate_and_write(rd, status, sc, kind, source, info, quiet, None, every, resume=sim)


def _alive(pid) -> bool:
    import os

    if not isinstance(pid, int) or pid <= 0 or pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _read_text(path: Path, run_dir: Path, what: str) -> str:
    from .yaml_io import ConfigError

    if not path.is_file():
        raise ConfigError(f"{run_dir}: {path.name}: missing (expected {what} in a run directory)")
    try:
        return path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise ConfigError(f"{run_dir}: {path.name}: cannot read it ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{run_dir}: {path.name}: not UTF-8 text (expected {what})") from None


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def read_timeseries(path: Path, run_dir: Path) -> Tuple[List[str], np.ndarray]:
    """The header and rows of a run's ``timeseries.csv``; a truncated or damaged file is a
    one-line ConfigError naming its line."""
    from .yaml_io import ConfigError

    lines = _read_text(path, run_dir, "timeseries.csv, a header and rows of numbers").splitlines()
    if not lines or not lines[0].strip():
        raise ConfigError(f"{run_dir}: timeseries.csv: empty (expected a header and rows of numbers)")
    columns = lines[0].split(",")
    rows = []
    for n, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        if len(cells) != len(columns):
            raise ConfigError(f"{run_dir}: timeseries.csv: line {n}: {len(cells)} values where the header has "
                              f"{len(columns)} columns (a truncated or damaged file; expected rows of "
                              f"{len(columns)} numbers)")
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            bad = next(c for c in cells if not _is_number(c))
            raise ConfigError(f"{run_dir}: timeseries.csv: line {n}: {bad[:20]!r} is not a number (a damaged "
                              f"file; expected rows of {len(columns)} numbers)") from None
    return columns, np.array(rows, dtype=np.float64).reshape(len(rows), len(columns))


def load_run(run_dir: Path, require_complete: bool = False) -> Dict:
    """Read a run directory back (config, summary, time series, fields, status).

    Every damaged or missing file is a one-line :class:`ConfigError` naming it: no
    config.yaml, YAML or JSON that does not parse, a truncated timeseries.csv or fields.npz.
    ``require_complete``: a run whose ``status.json`` says it did not finish is refused too."""
    import json

    from .checks import read_npz
    from .config import read_yaml
    from .outputs import read_status
    from .yaml_io import ConfigError

    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise ConfigError(f"{run_dir}: not a folder (expected a run directory)")
    status = read_status(run_dir)
    if require_complete and status is not None and status.get("state") != "complete":
        raise ConfigError(f"{run_dir}: status.json: the run is {describe_status(status)} (expected a complete run)")
    if not (run_dir / "config.yaml").is_file():
        raise ConfigError(f"{run_dir}: config.yaml: missing (expected the run's resolved config; not a complete "
                          f"run directory)")
    config = read_yaml(run_dir / "config.yaml")
    if config.get("kind") not in KINDS:
        raise ConfigError(f"{run_dir}: config.yaml: kind: {config.get('kind')!r} (expected one of {', '.join(KINDS)})")
    out = {"config": config, "status": status}
    for name, required in (("summary.json", True), ("meta.json", False)):
        path = run_dir / name
        if not path.is_file() and not required:
            out[name.split(".")[0]] = None
            continue
        try:
            rec = json.loads(_read_text(path, run_dir, "a JSON record"))
        except json.JSONDecodeError as exc:
            raise ConfigError(f"{run_dir}: {name}: line {exc.lineno}: not valid JSON ({exc.msg}; expected the "
                              f"run's JSON record)") from None
        if not isinstance(rec, dict):
            raise ConfigError(f"{run_dir}: {name}: a JSON {type(rec).__name__}, not a record (expected a mapping)")
        out[name.split(".")[0]] = rec
    out["timeseries_columns"], out["timeseries"] = read_timeseries(run_dir / "timeseries.csv", run_dir)
    out["fields"] = read_npz(run_dir / "fields.npz", "fields.npz", str(run_dir))
    return out


def describe_status(status: Dict) -> str:
    """``interrupted at t = 1.2 s`` and the like, for messages about an incomplete run."""
    state = status.get("state", "unknown")
    t = status.get("sim_time_s")
    where = f" at t = {t:.4g} s" if isinstance(t, (int, float)) else ""
    msg = f": {status['message']}" if status.get("message") else ""
    return f"{state}{where}{msg}"


def snapshot_arrays(snapshots: List[Dict]) -> Dict[str, np.ndarray]:
    """Contact-pressure snapshots as stacked arrays (t_s, pass, pos, pressure, tau)."""
    return {k: np.array([s[k] for s in snapshots]) for k in snapshots[0]}


def replot(run_dir: Path) -> List[str]:
    """Redraw the figures of a finished run from its files; an incomplete or damaged run is a
    one-line ConfigError before anything is drawn."""
    from .checks import read_npz
    from .yaml_io import ConfigError

    run = load_run(run_dir, require_complete=True)
    rd = RunDirectory(run_dir)
    extra = {p.name: read_npz(p, p.name, str(run_dir)) for p in sorted(Path(run_dir).glob("*.npz"))
             if p.name != "fields.npz"}
    try:
        KINDS[run["config"]["kind"]].plot(rd, run["summary"], run["timeseries_columns"], run["timeseries"],
                                          run["fields"], extra)
    except (KeyError, IndexError, TypeError, ValueError) as exc:
        raise ConfigError(f"{run_dir}: the run's files do not fit together ({type(exc).__name__}: "
                          f"{' '.join(str(exc).split())}; expected summary.json, timeseries.csv and fields.npz "
                          f"of one run)") from None
    return rd.written
