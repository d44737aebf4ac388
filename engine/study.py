"""Studies: one scenario run over axes of parameter values, on Dask (``terratire sweep``).

A study file (``configs/studies/*.yaml``, format in docs/studies.md) names a base
scenario (a path, a shipped name, or an inline mapping), fixed overrides (``set``), axes
(a list of values, a ``range`` of ``start``/``stop``/``num``, or a ``zip`` of several keys
moving together), ``repeats`` and an optional ``filter`` over the axis values.  The points
are the product of the axes, each repeated, less those the filter drops; every point is
validated as a run would be (the tire's sub-step limit and ``terrain_state`` included)
before the first one runs.

Points run on ``dask.distributed``: by default a ``LocalCluster`` of worker processes
(workers x threads per point = the machine's cores), or an existing cluster
(``--scheduler tcp://HOST:PORT``).  Each worker process starts Taichi once and keeps a
small cache of :class:`engine.simulation.WheelRun` objects keyed by the point's
:func:`static_signature`; a point whose signature the worker has seen is run on a
rewound run (:meth:`WheelRun.rewind`), which pays no kernel compilation.  A worker runs
one point at a time (a Taichi runtime is one per process).

The client is the only writer: a worker returns the point's run-directory files as
bytes (made by the same :class:`outputs.RunDirectory` as every run), so workers need no
shared file system.  As each point finishes, its run directory ``OUT/<point>/`` is
written (``summary.json`` last) and ``results.csv`` is rewritten atomically with one
row per finished point (axis values, headline numbers, compaction risk, times, status,
error line).  A failing point is recorded and the others go on.  Rerunning the same
study into the same folder skips the finished points (resume); Ctrl-C leaves
``results.csv`` consistent.  At the end the sweep figures are drawn
(:mod:`engine.sweep`).
"""
from __future__ import annotations

import ast
import csv
import dataclasses
import hashlib
import io
import itertools
import json
import math
import os
import re
import socket
import sys
import tempfile
import threading
import time
from collections import OrderedDict
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import yaml
from pydantic import Field, model_validator

from .config import (CONFIG_ROOT, SCENARIO_KINDS, ConfigError, Strict, apply_overrides, load_scenario, read_yaml,
                     scenario_path, validate)

# headline numbers of a point, from its summary.json (wheel runs; other kinds leave them blank)
HEADLINES = ("drawbar_pull_n", "torque_nm", "sinkage_m", "fz_n", "fy_n", "mz_nm", "rut_depth_m", "soil_energy_j",
             "measured_slip_ratio", "measured_slip_angle_deg", "max_pressure_pa")
# the summary.json key of each headline column (the measured slip beside the axis that sets it)
SUMMARY_KEYS = {h: h.replace("measured_", "") for h in HEADLINES}
RISK_COLUMNS = ("max_density_increase_kg_m3", "max_risk_ratio", "risk_depth_m")
TIME_COLUMNS = ("wall_s", "start_s", "first_interval_s", "sim_s", "write_s", "kernels_compiled", "worker")
RISK_RATIO = 1.1          # sigma_z / sigma_pc above which a cell is at risk (plots.RISK_BOUNDS[1])
# keys of a wheel scenario that may differ between two points run on one WheelRun (rewind):
# everything else fixes field shapes, compile-time switches or per-run parameter fields
DYNAMIC_KEYS = ("description", "drivers", "phases", "passes", "start_x_m", "start_clearance_m", "snapshot_times_s",
                "steady_window_s", "figures", "vtk")
RESERVED = {"point", "status", "repeat", "error", *HEADLINES, *RISK_COLUMNS, *TIME_COLUMNS}
MAX_CACHED_RUNS = 8       # WheelRuns kept per worker; beyond it Taichi is restarted (frees their fields)


# --------------------------------------------------------------------------- study file
class Range(Strict):
    """Evenly spaced values from ``start`` to ``stop``, both included."""

    start: float = Field(description="first value")
    stop: float = Field(description="last value (included)")
    num: int = Field(ge=1, le=100000, description="number of values (1: start alone)")

    def values(self) -> List[float]:
        if self.num == 1:
            return [self.start]
        # rounded to 12 significant digits: 0.3, not 0.30000000000000004, in names and configs
        return [float(f"{v:.12g}") for v in np.linspace(self.start, self.stop, self.num)]


class Axis(Strict):
    """One axis of a study: a config key and its values, or a ``zip`` of keys that move together."""

    key: Optional[str] = Field(None, description="dotted config key, as for --set (e.g. drivers.slip_ratio)")
    name: Optional[str] = Field(None, description="short name in point names, results.csv and the filter "
                                                  "(default: the key's last part)")
    values: Optional[List[Any]] = Field(None, min_length=1, description="the key's values (any YAML value: "
                                                                         "numbers, names, lists)")
    range: Optional[Range] = Field(None, description="the key's values as start, stop, num (instead of values)")
    zip: Optional[List["Axis"]] = Field(None, min_length=2, description="keys that move together: axes of equal "
                                                                        "length, the i-th values taken together")

    @model_validator(mode="after")
    def _one_form(self):
        if self.zip is not None:
            if self.key is not None or self.values is not None or self.range is not None:
                raise ValueError("zip: give either zip or key with values or range, not both")
            if any(a.zip is not None for a in self.zip):
                raise ValueError("zip: an axis inside zip cannot be a zip itself")
            lengths = {len(a.value_list()) for a in self.zip}
            if len(lengths) > 1:
                raise ValueError(f"zip: the axes must have equal lengths (got {sorted(lengths)})")
            return self
        if self.key is None:
            raise ValueError("key: missing (expected key with values or range, or zip)")
        if (self.values is None) == (self.range is None):
            raise ValueError(f"{self.key}: expected exactly one of values or range")
        return self

    def value_list(self) -> List[Any]:
        return list(self.values) if self.values is not None else self.range.values()

    def columns(self) -> List[Tuple[str, str]]:
        """(key, name) of every key this axis sets."""
        if self.zip is not None:
            return [c for a in self.zip for c in a.columns()]
        return [(self.key, self.name or self.key.split(".")[-1])]

    def steps(self) -> List[Tuple[Any, ...]]:
        """The axis' steps: a tuple of values (one per key of :meth:`columns`) each."""
        if self.zip is not None:
            return list(zip(*[a.value_list() for a in self.zip]))
        return [(v,) for v in self.value_list()]


class Study(Strict):
    """A study file (``terratire sweep STUDY.yaml``; docs/studies.md)."""

    name: Optional[str] = Field(None, description="study name (default: the file's stem); the default output "
                                                  "folder is runs/study_<name>")
    description: str = Field("", description="free text about the study")
    scenario: Union[str, Dict[str, Any]] = Field(description="the base scenario: a path (relative to the study "
                                                             "file), a shipped scenario's name, or an inline "
                                                             "scenario mapping")
    set: Dict[str, Any] = Field(default_factory=dict, description="overrides of every point, dotted key: value "
                                                                  "(as --set)")
    axes: List[Axis] = Field(min_length=1, description="the axes; the points are their product")
    repeats: int = Field(1, ge=1, le=1000, description="runs of every point (the repeat index is a column)")
    filter: Optional[str] = Field(None, description="keep only the points where this expression over the axis "
                                                    "names (and repeat) is true, e.g. 'slip_ratio <= 0.4 or "
                                                    "vertical_load_n == 4000'")
    point_figures: bool = Field(False, description="each point's run directory gets its figures too")
    point_fields: bool = Field(True, description="each point's run directory gets fields.npz (the soil's final "
                                                 "fields: about half a point's wall time on short runs of the "
                                                 "reference grid); false leaves it out, the compaction-risk "
                                                 "columns are still computed")

    @model_validator(mode="after")
    def _names(self):
        seen: Dict[str, str] = {}
        for key, name in (c for a in self.axes for c in a.columns()):
            if name in seen:
                raise ValueError(f"axes: the name {name!r} is used by {seen[name]} and {key} "
                                 f"(give one of them a name)")
            if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name) or name in RESERVED:
                raise ValueError(f"axes: name {name!r} of {key}: expected an identifier that is not already a "
                                 f"results.csv column (give the axis another name)")
            seen[name] = key
        return self


# --------------------------------------------------------------------------- filter
_FILTER_NODES = (ast.Expression, ast.BoolOp, ast.And, ast.Or, ast.UnaryOp, ast.Not, ast.USub, ast.UAdd, ast.Compare,
                 ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.In, ast.NotIn, ast.BinOp, ast.Add, ast.Sub,
                 ast.Mult, ast.Div, ast.Mod, ast.Pow, ast.FloorDiv, ast.Name, ast.Load, ast.Constant, ast.Tuple,
                 ast.List, ast.IfExp)


def compile_filter(text: str, names: Sequence[str], source: str) -> Callable[[Dict[str, Any]], bool]:
    """A point filter from an expression of comparisons, arithmetic, and/or/not over ``names``;
    anything else (calls, attributes, unknown names) is a ConfigError."""
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as exc:
        raise ConfigError(f"{source}: filter: {exc.msg} in {text!r} (expected an expression such as "
                          f"'slip_ratio <= 0.4')") from None
    for node in ast.walk(tree):
        if not isinstance(node, _FILTER_NODES):
            raise ConfigError(f"{source}: filter: {type(node).__name__} not allowed in {text!r} (expected "
                              f"comparisons, arithmetic, and/or/not over {', '.join(names)})")
        if isinstance(node, ast.Name) and node.id not in names:
            raise ConfigError(f"{source}: filter: unknown name {node.id!r} (expected one of {', '.join(names)})")
    code = compile(tree, f"<{source}: filter>", "eval")

    def keep(values: Dict[str, Any]) -> bool:
        try:
            return bool(eval(code, {"__builtins__": {}}, dict(values)))       # noqa: S307 (names checked above)
        except Exception as exc:
            raise ConfigError(f"{source}: filter: {text!r} fails at {values}: {exc}") from None
    return keep


# --------------------------------------------------------------------------- points
def yaml_text(value: Any) -> str:
    """A value as the YAML text of a ``--set`` override (parsed back by config.parse_scalar)."""
    text = yaml.safe_dump(value, default_flow_style=True, width=10 ** 9).strip()
    return text[:-3].strip() if text.endswith("\n...") or text.endswith("...") else text


def _name_part(value: Any) -> str:
    """A point-name fragment of a value: letters, digits and _ . + - only, never '..' or a path."""
    text = format(value, "g") if isinstance(value, float) else yaml_text(value)
    text = re.sub(r"[^A-Za-z0-9_.+-]+", "-", text)
    text = re.sub(r"\.{2,}", ".", text).strip("-.")
    return text or "x"


@dataclasses.dataclass
class Point:
    """One run of a study.

    Attributes:
        name: its folder under the study's output folder (safe: see :func:`point_names`).
        values: axis name -> value (and ``repeat`` when the study repeats).
        overrides: the ``--set`` strings of the point (the study's set, then the axes).
        resolved: the validated scenario as a mapping (what config.yaml records).
        source: the file the scenario came from (for messages).
    """

    name: str
    values: Dict[str, Any]
    overrides: List[str]
    resolved: Dict[str, Any] = dataclasses.field(default_factory=dict)
    source: str = ""


def point_names(parts: List[List[str]], raw: Optional[List[str]] = None) -> List[str]:
    """Folder names from the name fragments of each point: joined by '_', at most 100
    characters; where two would collide, a short hash of the point's raw values (``raw``,
    one string per point) is added, and the point's index if they still do.  Every name is
    one path component below the study folder (no '/', no '..', no leading '.')."""
    raw = raw if raw is not None else [json.dumps(p) for p in parts]
    joined = ["_".join(p) or "point" for p in parts]
    names = [n if len(n) <= 100 else n[:90] + "-" + hashlib.sha1(n.encode()).hexdigest()[:8] for n in joined]
    for attempt in range(2):
        counts: Dict[str, int] = {}
        for n in names:
            counts[n] = counts.get(n, 0) + 1
        names = [n if counts[n] == 1 else (f"{n[:90]}-{hashlib.sha1(r.encode()).hexdigest()[:8]}" if attempt == 0
                                           else f"{n[:90]}-{i}")
                 for i, (n, r) in enumerate(zip(names, raw))]
    for n in names:
        assert "/" not in n and n not in (".", "..") and not n.startswith("."), n
    return names


@dataclasses.dataclass
class Plan:
    """A study expanded into points, each validated.

    Attributes:
        name: the study's name.
        source: the study file (or ``--vary`` for a command-line sweep).
        keys: (dotted key, name) of every axis column, in order.
        points: the points, in the order of the axes' product.
        study: the study record written to ``study.yaml`` in the output folder.
        point_figures: each point draws its own figures.
        point_fields: each point writes fields.npz.
    """

    name: str
    source: str
    keys: List[Tuple[str, str]]
    points: List[Point]
    study: Dict[str, Any]
    point_figures: bool = False
    repeats: int = 1
    point_fields: bool = True

    @property
    def names(self) -> List[str]:
        """The axis names, then ``repeat`` when the study repeats."""
        return [n for _, n in self.keys] + (["repeat"] if self.repeats > 1 else [])


def load_study(path: Union[str, Path]) -> Tuple[Study, Path]:
    """Read and validate a study file (a path, or a shipped study's name in configs/studies)."""
    p = Path(path)
    if not p.exists() and len(p.parts) == 1:
        shipped = CONFIG_ROOT / "studies" / (p.name if p.suffix in (".yaml", ".yml") else f"{p.name}.yaml")
        if shipped.is_file():
            p = shipped
    if not p.is_file():
        names = sorted(q.stem for q in (CONFIG_ROOT / "studies").glob("*.yaml"))
        raise ConfigError(f"{path}: study file not found (expected a YAML path or one of {', '.join(names)})")
    data = read_yaml(p)
    if isinstance(data, dict) and "kind" in data and "axes" not in data:
        raise ConfigError(f"{p}: axes: missing (this is a scenario: give --vary key=v1,v2 to sweep it, or "
                          f"write a study file; see docs/studies.md)")
    return validate(Study, data, p), p


def _validate_point(base: Union[str, Dict[str, Any]], study_file: Path, overrides: List[str]):
    """(model, resolved dict, source) of one point: its scenario loaded, overridden and validated."""
    if isinstance(base, str):
        ref = Path(base)
        path = ref if ref.is_absolute() or not (study_file.parent / ref).is_file() else study_file.parent / ref
        source = str(scenario_path(path))
        sc, resolved = load_scenario(source, overrides)
        return sc, resolved, source
    # an inline scenario: as config.load_scenario, names resolved beside the study file
    from .config import NAMED_REFERENCES, _resolve_named

    data = json.loads(json.dumps(base))
    named = [o for o in overrides if o.split("=", 1)[0].strip() in NAMED_REFERENCES]
    apply_overrides(data, named, study_file)
    for key, folder in NAMED_REFERENCES.items():
        _resolve_named(data, key, folder, study_file)
    apply_overrides(data, [o for o in overrides if o not in named], study_file)
    kind = data.get("kind")
    if kind not in SCENARIO_KINDS:
        raise ConfigError(f"{study_file}: scenario.kind: expected one of {', '.join(SCENARIO_KINDS)} (got {kind!r})")
    model = validate(SCENARIO_KINDS[kind], data, f"{study_file}: scenario")
    return model, model.model_dump(mode="json"), str(study_file)


def check_point(sc, source: str) -> None:
    """Everything ``terratire run`` refuses before it starts, beyond the config models: the
    kind's check (engine.checks: a wheel's sub-step and its limit, the phases against the
    terrain interval, the path on the grid, the grid's memory, the ``terrain_state`` file)."""
    from .runner import KINDS

    kind = KINDS[sc.kind]
    if kind.check is not None:
        kind.check(sc, source)


def plan_study(study: Study, study_file: Path, extra_overrides: Sequence[str] = (),
               name: Optional[str] = None) -> Plan:
    """Expand a study into its points and validate every one (ConfigError naming the point)."""
    keys = [c for a in study.axes for c in a.columns()]
    names = [n for _, n in keys] + (["repeat"] if study.repeats > 1 else [])
    keep = compile_filter(study.filter, names, str(study_file)) if study.filter else None
    base = [f"{k}={yaml_text(v)}" for k, v in study.set.items()] + list(extra_overrides)
    combos = []
    for steps in itertools.product(*[a.steps() for a in study.axes]):
        flat = [v for step in steps for v in step]
        for r in range(study.repeats):
            values = {n: v for (_, n), v in zip(keys, flat)}
            if study.repeats > 1:
                values["repeat"] = r
            if keep is None or keep(values):
                combos.append((flat, values, r))
    if not combos:
        raise ConfigError(f"{study_file}: filter: {study.filter!r} keeps no point (expected at least one)")
    parts = [[f"{n}{_name_part(v)}" for (_, n), v in zip(keys, flat)] + ([f"r{r}"] if study.repeats > 1 else [])
             for flat, _, r in combos]
    points = []
    raw = [json.dumps([flat, r], default=str) for flat, _, r in combos]
    for name_, (flat, values, _) in zip(point_names(parts, raw), combos):
        overrides = base + [f"{k}={yaml_text(v)}" for (k, _), v in zip(keys, flat)] + ["figures=false", "vtk=false"]
        if study.point_figures:
            overrides[-2] = "figures=true"
        try:
            sc, resolved, source = _validate_point(study.scenario, study_file, overrides)
            check_point(sc, source)
        except ConfigError as exc:
            raise ConfigError(f"{exc} (study point {name_})") from None
        points.append(Point(name_, values, overrides, resolved, source))
    record = {"name": name or study.name or study_file.stem, "source": str(study_file),
              **study.model_dump(mode="json", exclude_none=True),
              "overrides": list(extra_overrides)}
    return Plan(record["name"], str(study_file), keys, points, record, study.point_figures, study.repeats,
                study.point_fields)


def plan_vary(scenario: Union[str, Path], vary: List[Tuple[str, List]], overrides: Sequence[str] = ()) -> Plan:
    """The plan of ``terratire sweep SCENARIO --vary key=v1,v2 ... --set ...`` (the ``--set``
    strings applied as given, before the varied keys)."""
    source = str(scenario_path(scenario))
    data = read_yaml(Path(source)) if Path(source).is_file() else None
    if isinstance(data, dict) and "axes" in data:
        raise ConfigError(f"{source}: --vary: this is a study file (it has axes): leave out --vary, or give a "
                          f"scenario to vary")
    short = [k.split(".")[-1] for k, _ in vary]
    # two keys ending alike (phases.0.drivers.slip_ratio, drivers.slip_ratio) take their whole key as name
    names = [s if short.count(s) == 1 else re.sub(r"[^A-Za-z0-9_]", "_", k) for s, (k, _) in zip(short, vary)]
    axes = [{"key": k, "values": list(v), "name": n if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", n) else f"k_{n}"}
            for (k, v), n in zip(vary, names)]
    study = validate(Study, {"scenario": str(Path(source).resolve()), "axes": axes}, "--vary")
    return plan_study(study, Path(source), overrides, name=Path(source).stem)


# --------------------------------------------------------------------------- worker side
_LOCK = threading.Lock()              # one point at a time per process: one Taichi runtime
_RUNS: "OrderedDict[str, Any]" = OrderedDict()
_RUNS_GENERATION: Optional[int] = None


def static_signature(resolved: Dict[str, Any]) -> str:
    """Hash of everything in a wheel scenario that fixes field shapes, compile-time switches
    or per-run parameter fields: all keys but :data:`DYNAMIC_KEYS`.  Two points of one
    signature can run on one :class:`WheelRun` (:meth:`WheelRun.rewind`)."""
    static = {k: v for k, v in resolved.items() if k not in DYNAMIC_KEYS}
    phases = resolved.get("phases") or []
    if phases:       # WheelRun builds the soil flow along the first phase's heading axis (x or y)
        alpha = math.radians(float((phases[0].get("drivers") or {}).get("slip_angle_deg", 0.0)))
        static["first_heading_along_x"] = abs(math.cos(alpha)) >= abs(math.sin(alpha))
    return hashlib.sha1(json.dumps(static, sort_keys=True, default=str).encode()).hexdigest()


def kernels_compiled() -> int:
    """Kernel instances compiled (or loaded from Taichi's offline cache) so far in this
    process by terratire's kernels: each ``@ti.kernel`` keeps one per template key."""
    from .. import kernels as kpkg

    total = 0
    for mod in list(sys.modules.values()):
        if mod is None or not getattr(mod, "__name__", "").startswith(kpkg.__name__ + "."):
            continue
        for obj in vars(mod).values():
            primal = getattr(obj, "_primal", None)
            compiled = getattr(primal, "compiled_kernels", None)
            if isinstance(compiled, dict):
                total += len(compiled)
    return total


def _ensure_backend(run) -> Any:
    """Taichi as the point asks (arch, threads, precision), started only when it differs
    from the one running; a restart drops the cached runs (their fields die with it)."""
    global _RUNS_GENERATION
    from . import backend

    cur = backend.current()
    threads = int(run.threads) if run.threads is not None else os.cpu_count()
    if cur is None or cur.requested_arch != run.arch or cur.precision != run.precision or (
            cur.arch == "cpu" and cur.threads != threads):
        cur = backend.init(run.arch, run.threads, run.precision)
    if _RUNS_GENERATION != cur.generation:
        _RUNS.clear()
        _RUNS_GENERATION = cur.generation
    return cur


def simulate_point(sc, source: str, resolved: Dict[str, Any]):
    """Run one validated scenario on this process' Taichi: ``(runner.Simulated, info)``, info
    holding ``start_s`` (building or rewinding the run) and ``reused`` (a cached run)."""
    from . import backend, runner

    t0 = time.perf_counter()
    if sc.kind != "wheel":
        res = runner.KINDS[sc.kind].simulate(sc, source, True)
        return res, {"start_s": 0.0, "reused": False}
    from .simulation import WHEEL_COLUMNS, WheelRun, run_wheel

    sig = static_signature(resolved)
    sim = _RUNS.pop(sig, None)
    reused = sim is not None
    if reused:
        sim.rewind(sc, source)
    else:
        if len(_RUNS) >= MAX_CACHED_RUNS:           # Taichi frees fields only on a restart
            info = backend.current()
            backend.init(info.requested_arch, info.threads, info.precision)
            _ensure_backend(sc.run)
        sim = WheelRun(sc, source, quiet=True)
    _RUNS[sig] = sim
    start = time.perf_counter() - t0
    res = run_wheel(sc, source, quiet=True, sim=sim)
    extra = {"contact_snapshots.npz": runner.snapshot_arrays(res["snapshots"])} if res["snapshots"] else {}
    return runner.Simulated(list(WHEEL_COLUMNS), res["timeseries"], res["fields"], res["summary"],
                            res["sim_time_s"], res["wall_time_s"], res["n_steps"], res["first_interval"],
                            extra), {"start_s": start, "reused": reused}


def compaction_risk(fields: Dict[str, np.ndarray]) -> Dict[str, float]:
    """Largest density increase (kg/m^3), largest sigma_z / sigma_pc, and the depth (m, cell
    centre below the undisturbed surface) of the deepest cell where it exceeds 1.1."""
    if "density_change" not in fields or "sigma_z_max" not in fields or "precompression_stress" not in fields:
        return {}
    from .plots import risk_ratio

    ratio = risk_ratio(fields)
    h0 = float(fields["grid_spacing"][2])
    over = np.nonzero((ratio > RISK_RATIO).any(axis=(0, 1)))[0]
    return {"max_density_increase_kg_m3": float(np.max(fields["density_change"])),
            "max_risk_ratio": float(np.max(ratio)),
            "risk_depth_m": float((over.max() + 0.5) * h0) if len(over) else 0.0}


def one_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}"[:500]


def run_point(task: Dict[str, Any]) -> Dict[str, Any]:
    """Run one point (in a Dask worker, or in this process): the point's run-directory files
    as bytes, its summary row and times, or its status ``failed`` and one-line error."""
    with _LOCK:
        return _run_point(task)


def _run_point(task: Dict[str, Any]) -> Dict[str, Any]:
    from . import runner
    from .outputs import RunDirectory, RunStatus, meta_record

    t0 = time.perf_counter()
    out = {"name": task["name"], "worker": f"{socket.gethostname()}:{os.getpid()}", "status": "failed"}
    try:
        resolved, source = task["resolved"], task["source"]
        sc = validate(SCENARIO_KINDS[resolved["kind"]], resolved, source)
        info = _ensure_backend(sc.run)
        n0 = kernels_compiled()
        t_backend = time.perf_counter() - t0
        res, how = simulate_point(sc, source, resolved)
        out["kernels_compiled"] = kernels_compiled() - n0
        first = res.first_interval[0] if res.first_interval else None
        meta_extra = {"steps": res.n_steps, "study_point": task["name"], "worker": out["worker"],
                      "reused_run": how["reused"], "kernels_compiled": out["kernels_compiled"]}
        meta = meta_record(info, res.sim_time_s, res.wall_time_s, sc.kind, meta_extra, res.first_interval)
        t_write = time.perf_counter()
        with tempfile.TemporaryDirectory(prefix="terratire-point-") as tmp:
            rd = RunDirectory(tmp)
            status = RunStatus(rd, sc.kind, source)
            rd.write_yaml("config.yaml", resolved)
            rd.write_csv("timeseries.csv", res.columns, res.timeseries)
            if task.get("fields", True):
                rd.write_npz("fields.npz", res.fields)
            for name, arrays in res.extra_npz.items():
                rd.write_npz(name, arrays)
            rd.write_json("meta.json", meta)
            if sc.figures:
                runner.KINDS[sc.kind].plot(rd, res.summary, res.columns, res.timeseries, res.fields, res.extra_npz)
            rd.write_json("summary.json", res.summary)
            status.finish("complete", sim_time_s=res.sim_time_s, partial=False, study_point=task["name"])
            out["files"] = {n: (Path(tmp) / n).read_bytes() for n in dict.fromkeys(rd.written)}
        out.update(status="ok", summary={h: res.summary.get(SUMMARY_KEYS[h]) for h in HEADLINES},
                   risk=compaction_risk(res.fields), start_s=t_backend + how["start_s"],
                   first_interval_s=first, sim_s=res.wall_time_s, write_s=time.perf_counter() - t_write)
    except Exception as exc:                     # recorded in results.csv; the other points go on
        out["error"] = one_line(exc)
    out["wall_s"] = time.perf_counter() - t0
    return out


# --------------------------------------------------------------------------- results
def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.9g}" if math.isfinite(v) else ""
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, str):
        return v
    return yaml_text(v)


class Results:
    """``results.csv``: one row per finished point, rewritten atomically after every point
    (a temporary file renamed into place), so an interrupted study always leaves a whole,
    readable file.  Rows are in the plan's point order."""

    def __init__(self, path: Path, plan: Plan):
        self.path = path
        self.columns = (["point", "status"] + plan.names + list(HEADLINES) + list(RISK_COLUMNS)
                        + list(TIME_COLUMNS) + ["error"])
        self.order = {p.name: i for i, p in enumerate(plan.points)}
        self.rows: Dict[str, Dict[str, str]] = {}
        if path.is_file():
            with open(path, newline="") as fh:
                reader = csv.DictReader(fh)
                if reader.fieldnames != self.columns:
                    theirs = list(reader.fieldnames or [])
                    theirs = theirs[2:theirs.index(HEADLINES[0])] if HEADLINES[0] in theirs else theirs
                    raise ConfigError(f"{path}: written by another study (its columns {', '.join(theirs)}; "
                                      f"expected {', '.join(self._names())}): give a new --out")
                for row in reader:
                    self.rows[row["point"]] = row

    def done(self, name: str, out_dir: Path, retry_failed: bool) -> bool:
        row = self.rows.get(name)
        if row is None:
            return False
        if row["status"] == "ok":
            return (out_dir / name / "summary.json").is_file()
        return not retry_failed

    def add(self, point: Point, result: Dict[str, Any]) -> None:
        row = {"point": point.name, "status": result["status"], **{n: point.values.get(n) for n in self._names()},
               **(result.get("summary") or {}), **(result.get("risk") or {}),
               **{k: result.get(k) for k in TIME_COLUMNS}, "error": result.get("error", "")}
        self.rows[point.name] = {c: _cell(row.get(c)) for c in self.columns}
        self.write()

    def _names(self) -> List[str]:
        return self.columns[2:self.columns.index(HEADLINES[0])]

    def write(self) -> None:
        from .outputs import _atomic_bytes

        buf = io.StringIO()
        w = csv.DictWriter(buf, self.columns, lineterminator="\n")
        w.writeheader()
        for name in sorted(self.rows, key=lambda n: self.order.get(n, len(self.order))):
            w.writerow(self.rows[name])
        _atomic_bytes(self.path, buf.getvalue().encode())


def read_results(path: Path) -> List[Dict[str, str]]:
    """The rows of a ``results.csv``."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def write_point(out_dir: Path, result: Dict[str, Any]) -> None:
    """A finished point's files into ``out_dir/<point>/``, summary.json and then status.json
    last (they mark the directory complete)."""
    from .outputs import _atomic_bytes

    files = result.get("files") or {}
    d = out_dir / result["name"]
    if d.resolve().parent != out_dir.resolve():          # never outside the study folder
        raise ConfigError(f"point {result['name']!r}: not a folder name below {out_dir}")
    for name in sorted(files, key=lambda n: (n == "status.json", n == "summary.json")):
        _atomic_bytes(d / name, files[name])


def write_steady_series(out_dir: Path, names: Sequence[str]) -> str:
    """``steady_series.npz``: the time series rows of every finished point within its steady
    window (``columns``: the column names; ``points``: the point names; ``p_<point>``: its
    rows), one file to plot families of time series from; the file's name."""
    from .outputs import RunDirectory

    arrays: Dict[str, np.ndarray] = {}
    columns: List[str] = []
    for name in names:
        d = out_dir / name
        try:
            summary = json.loads((d / "summary.json").read_text())
            header, *rows = (d / "timeseries.csv").read_text().splitlines()
            columns = header.strip().split(",")
            # a point shorter than one recorded row has its header alone: no rows, no warning
            table = np.loadtxt(rows, delimiter=",", ndmin=2) if rows else np.empty((0, len(columns)))
        except (OSError, ValueError):
            continue
        window = summary.get("window_s")
        if window and "t_s" in columns and table.size:
            t = table[:, columns.index("t_s")]
            table = table[(t > window[0] - 1e-12) & (t <= window[1] + 1e-12)]
        arrays[f"p_{name}"] = table
    RunDirectory(out_dir).write_npz("steady_series.npz", {"columns": np.array(columns), "points": np.array(
        [k[2:] for k in arrays]), **arrays})
    return "steady_series.npz"


# --------------------------------------------------------------------------- running
def default_workers(threads: Optional[int]) -> int:
    return max(1, (os.cpu_count() or 1) // max(1, threads or 1))


def cluster_client(scheduler: Optional[str], workers: int):
    """A ``dask.distributed`` Client of ``scheduler`` (an address), or of a new LocalCluster
    of ``workers`` processes, one thread each (a Taichi runtime per process, one point at
    a time); returns (client, cluster or None)."""
    import logging

    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout="10s"), None
        except Exception as exc:
            raise ConfigError(f"--scheduler {scheduler}: cannot connect ({one_line(exc)}; expected the address "
                              f"of a running 'dask scheduler', e.g. tcp://HOST:8786)") from None
    # The worker processes inherit an ignored SIGINT, so that Ctrl-C in a terminal (sent to the
    # whole process group) reaches the client alone, which stops the study and closes the
    # cluster, instead of every worker dying with a traceback of its own.
    import signal

    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        # a point that kills its worker (a crash, not an exception) is reported, not retried on the others
        with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                                   silence_logs=logging.ERROR)
            client = Client(cluster)
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
    return client, cluster


def _execute(plan: Plan, todo: List[Point], tasks: List[Dict],
             client) -> Iterator[Tuple[Point, Dict[str, Any]]]:
    """(point, result) as each point finishes: on ``client``'s cluster, or here when it is None."""
    if client is None:
        for point, task in zip(todo, tasks):
            yield point, run_point(task)
        return
    from distributed import as_completed

    futures = {}
    try:
        for point, task in zip(todo, tasks):
            futures[client.submit(run_point, task, key=f"terratire-{plan.name}-{point.name}-{time.time_ns()}",
                                  pure=False)] = point
        for future in as_completed(list(futures)):
            point = futures.pop(future)
            try:
                result = future.result()
            except Exception as exc:            # the worker died (a crash, memory): the point fails
                result = {"name": point.name, "status": "failed", "error": one_line(exc)}
            future.release()                    # the workers drop the point's files now, not at the end
            yield point, result
    finally:
        for f in futures:
            f.cancel()


def run_study(plan: Plan, out: Path, workers: Optional[int] = None, threads: Optional[int] = None,
              scheduler: Optional[str] = None, serial: bool = False, retry_failed: bool = False,
              figures: bool = True, progress: Callable[[str], None] = None) -> Dict[str, Any]:
    """Run the plan's unfinished points into ``out`` and draw the figures; see the module doc.

    ``threads``: Taichi CPU threads per point (default: the scenario's run.threads, else 1
    on a cluster); ``workers``: LocalCluster processes (default cores // threads).
    """
    from .outputs import RunDirectory, check_out_dir

    progress = progress or (lambda line: print(line, file=sys.stderr, flush=True))
    out = check_out_dir(out)
    results = Results(out / "results.csv", plan)
    todo = [p for p in plan.points if not results.done(p.name, out, retry_failed)]
    skipped = len(plan.points) - len(todo)
    if skipped:
        failed = sum(1 for p in plan.points if results.rows.get(p.name, {}).get("status") == "failed")
        progress(f"{plan.name}: {skipped} of {len(plan.points)} points already finished in {out}, skipped"
                 + (f" ({failed} failed: --retry-failed reruns them)" if failed and not retry_failed else ""))
    tasks = []
    for p in todo:
        resolved = json.loads(json.dumps(p.resolved))
        if threads is not None or resolved["run"].get("threads") is None:
            # one thread per point on a cluster (workers x threads = cores); all cores in this process
            resolved["run"]["threads"] = int(threads or (os.cpu_count() if serial else 1))
        tasks.append({"name": p.name, "resolved": resolved, "source": p.source, "fields": plan.point_fields})
    workers = workers or default_workers(threads)
    done = 0
    t0 = time.perf_counter()
    client = cluster = None
    if todo and not serial:                  # connected before anything is written: a bad address writes nothing
        client, cluster = cluster_client(scheduler, min(workers, len(todo)))
    finished = _execute(plan, todo, tasks, client)
    try:
        RunDirectory(out).write_yaml("study.yaml", plan.study)
        for point, result in finished:
            if result["status"] == "ok":
                write_point(out, result)
            results.add(point, result)
            done += 1
            how = (f"{result['wall_s']:.1f} s (start {result.get('start_s', 0):.2f} s, "
                   f"{result.get('kernels_compiled', 0)} kernels compiled)" if result["status"] == "ok"
                   else f"FAILED: {result.get('error', '')}")
            progress(f"point {skipped + done}/{len(plan.points)} {point.name}: {how}")
    except KeyboardInterrupt:
        progress(f"{plan.name}: interrupted after {skipped + done} of {len(plan.points)} points; results.csv holds "
                 f"them; run the same command again to resume")
        raise
    finally:
        finished.close()                  # cancels what is still queued, before the client goes
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    wall = time.perf_counter() - t0
    written = [write_steady_series(out, [p.name for p in plan.points if results.rows.get(p.name, {}).get("status")
                                         == "ok"])]
    if figures:
        from .sweep import plot_study

        written += plot_study(out)
    rows = [results.rows[p.name] for p in plan.points if p.name in results.rows]
    return {"dir": out, "plan": plan, "rows": rows, "ran": done, "skipped": skipped, "wall_s": wall,
            "failed": [r["point"] for r in rows if r["status"] != "ok"], "figures": written}


# --------------------------------------------------------------------------- docs
DOCS_PATH = Path(__file__).resolve().parent.parent / "docs" / "studies.md"
DOCS_BEGIN = "<!-- study keys: generated by `python -m terratire.engine.study` from engine/study.py -->"
DOCS_END = "<!-- end of study keys -->"


def keys_markdown() -> str:
    """The key tables of the study file (Study, Axis, Range), as in docs/configuration.md."""
    from .config_docs import _cell, constraints, default_text, type_name

    lines = [DOCS_BEGIN, ""]
    for model in (Study, Axis, Range):
        lines += [f"#### {model.__name__}", "", _cell(" ".join((model.__doc__ or "").split())), "",
                  "| key | type | default | allowed | description |", "| --- | --- | --- | --- | --- |"]
        for name, f in model.model_fields.items():
            lines.append(f"| `{name}` | {_cell(type_name(f.annotation))} | {_cell(default_text(f))} | "
                         f"{_cell(constraints(f))} | {_cell(f.description)} |")
        lines.append("")
    return "\n".join(lines + [DOCS_END])


def docs_text(current: str) -> str:
    """``current`` (docs/studies.md) with its key tables replaced by :func:`keys_markdown`."""
    head, rest = current.split(DOCS_BEGIN, 1)
    return head + keys_markdown() + rest.split(DOCS_END, 1)[1]


if __name__ == "__main__":       # python -m terratire.engine.study [--check]: the key tables of docs/studies.md
    text = DOCS_PATH.read_text(encoding="utf-8")
    new = docs_text(text)
    if "--check" in sys.argv[1:]:
        if new != text:
            print(f"{DOCS_PATH} is out of date with engine/study.py: run python -m terratire.engine.study",
                  file=sys.stderr)
            sys.exit(1)
        sys.exit(0)
    DOCS_PATH.write_text(new, encoding="utf-8")
    print(f"wrote {DOCS_PATH}")
