"""Checkpoints of a wheel run, and resuming from them (issue 15, section 4).

A checkpoint is one ``checkpoint.npz`` in the run directory, written atomically (a
temporary file in the same folder, flushed to disk, then ``os.replace``), so a crash while
writing leaves the previous checkpoint whole.  It holds the whole state of a
:class:`engine.simulation.WheelRun` at the end of a terrain interval (or of a pass):

* **every Taichi field** of the run's state blocks, found generically (:func:`state_fields`):
  the attributes of the terrain, the contact, the tire and the run itself (and of the
  engine objects they hold: the recorder, the FFT stress path, the tire's placeholder
  contact) that are Taichi fields, 0-d or not, scalar, vector, matrix or struct
  (``SoilContact.prm``: one array per member).  A field added to one of these classes later
  is checkpointed without an edit here.  A field reached under two names (the contact's
  ``surface`` is the terrain's ``berm`` or ``surface``) is stored once, under the first;
* **host state** (``host`` JSON): the simulated time, the loop's :class:`Position` (pass,
  phase, interval within the phase, time into the pass, pending snapshot times, interval
  count, pass ends, the wall time so far and the first interval's), the snapshots, each
  pass's rut, the recorder's rows (host chunks + the device buffer, a field), the stage
  timers and the Python-side caches: every private attribute of the same objects that
  holds None, a bool, a number or a string (``Terrain._decay_dt``; :func:`host_caches`);
* **a signature**: the checkpoint format, the terratire version and git commit, and the
  validated scenario (precision and threads included), so that ``terratire resume``
  refuses a checkpoint whose config no longer matches it, or whose fields differ in name,
  shape or dtype from the ones the config builds.

Values are stored in the run's own precision, so a resumed run starts from exactly the
state the interrupted one had: at one CPU thread it equals an uninterrupted run bit for
bit (tests/test_checkpoint.py).  The file is an ordinary npz (no pickles): numpy.load
opens it.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import signal
import threading
import time
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Tuple

import numpy as np

CHECKPOINT_FILE = "checkpoint.npz"
FORMAT = 1
FIELD = "field/"          # npz key prefix of a field's array (struct members: field/NAME:MEMBER)
SNAP = "snapshot/"        # snapshot/K/KEY
ROWS = "recorder_rows"    # the recorder's host rows, (rows, columns) float64
HOST = "host"             # 0-d unicode array: the JSON host record


@dataclasses.dataclass
class Position:
    """Where a wheel run's loop stands at a safe point (the end of an interval or of a pass).

    Attributes:
        pass_index, phase_index: the pass and phase the loop is in.
        interval: the next interval of that phase (its count of intervals done).
        inside: True when the pass has been placed and the phase's drivers applied (a point
            after an interval); False at a pass's start (the point after the previous pass).
        t_pass: simulated time into the pass, s.
        snaps: snapshot times of this pass still to take, s.
        count: intervals done over the whole run (the error word is read every CHECK_EVERY).
        pass_ends: the simulated time at each finished pass's end.
        wall_s: wall time of the simulation so far, s.
        first_interval_s: wall time of the run's first interval (None before it ended).
    """

    pass_index: int = 0
    phase_index: int = 0
    interval: int = 0
    inside: bool = False
    t_pass: float = 0.0
    snaps: List[float] = dataclasses.field(default_factory=list)
    count: int = 0
    pass_ends: List[float] = dataclasses.field(default_factory=list)
    wall_s: float = 0.0
    first_interval_s: Optional[float] = None

    def record(self) -> Dict[str, Any]:
        return dataclasses.asdict(self)


# --------------------------------------------------------------------------- fields, generically
def _is_field(value) -> bool:
    from taichi.lang.field import Field

    return isinstance(value, Field)


def _walkable(value) -> bool:
    """An engine object whose attributes may hold state fields (a state block, the recorder,
    the FFT stress path), not a config model, a dict or the backend record."""
    if value is None or isinstance(value, (str, bytes, int, float, bool, np.ndarray, dict, list, tuple, type)):
        return False
    mod = type(value).__module__ or ""
    if not (mod.startswith("terratire.") or mod.startswith("engine.")):
        return False
    try:
        from pydantic import BaseModel

        if isinstance(value, BaseModel):
            return False
    except ImportError:  # pragma: no cover
        pass
    return hasattr(value, "__dict__")


def _walk(roots: Iterable[Tuple[str, Any]]) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    """(fields, objects): ``{path: field}`` and ``{path: object}`` of everything reachable from
    the roots' attributes (see :func:`state_fields`)."""
    fields: Dict[str, Any] = {}
    objects: Dict[str, Any] = {}
    seen_fields, seen_objs = set(), set()
    roots = list(roots)

    def visit(name: str, value, depth: int) -> None:
        if _is_field(value):
            if id(value) not in seen_fields:
                seen_fields.add(id(value))
                fields[name] = value
            return
        if isinstance(value, (list, tuple)):
            for k, v in enumerate(value):
                visit(f"{name}.{k}", v, depth)
            return
        if isinstance(value, dict):
            for k, v in value.items():
                if isinstance(k, (str, int)):
                    visit(f"{name}.{k}", v, depth)
            return
        if depth > 4 or not _walkable(value) or id(value) in seen_objs or any(value is o for _, o in roots):
            return
        seen_objs.add(id(value))
        objects[name] = value
        for attr, v in vars(value).items():
            visit(f"{name}.{attr}", v, depth + 1)

    for name, obj in roots:           # a root met inside another root is walked under its own name
        if id(obj) in seen_objs:
            continue
        seen_objs.add(id(obj))
        objects[name] = obj
        for attr, v in vars(obj).items():
            visit(f"{name}.{attr}", v, 1)
    return fields, objects


def state_fields(roots: Iterable[Tuple[str, Any]]) -> Dict[str, Any]:
    """``{name: field}`` of every Taichi field held as an attribute of the ``roots``
    (``(name, object)`` pairs, walked in order) or of the engine objects they hold, in
    lists, tuples and dicts too (``FFTStress.twiddle``).  Names are dotted attribute paths
    (``terrain.rho``, ``run.recorder.buffer``, ``terrain.fft.twiddle.0``); a field reached
    twice keeps its first name."""
    return _walk(roots)[0]


CACHE_TYPES = (type(None), bool, int, float, str)


def host_caches(roots: Iterable[Tuple[str, Any]]) -> Dict[str, Any]:
    """The Python-side caches of the same objects: every private attribute (``_name``) whose
    value is None, a bool, an int, a float or a string (``terrain._decay_dt``, the fast
    update's ``terrain._pending_dt``), as ``{path: value}``.  Found generically too, so a
    cache added later is checkpointed without an edit here."""
    out = {}
    for path, obj in _walk(roots)[1].items():
        for attr, v in vars(obj).items():
            if attr.startswith("_") and not attr.startswith("__") and isinstance(v, CACHE_TYPES):
                out[f"{path}.{attr}"] = v
    return out


def restore_host_caches(roots: Iterable[Tuple[str, Any]], caches: Dict[str, Any]) -> None:
    """Set the caches :func:`host_caches` recorded on the objects at the same paths (a cache
    of an object that this run does not have is left out)."""
    objects = _walk(roots)[1]
    for key, value in caches.items():
        path, attr = key.rsplit(".", 1)
        if path in objects:
            setattr(objects[path], attr, value)


def field_arrays(name: str, fld) -> Dict[str, np.ndarray]:
    """The npz arrays of one field: ``field/NAME``, or ``field/NAME:MEMBER`` per struct member."""
    data = fld.to_numpy()
    if isinstance(data, dict):
        flat: Dict[str, np.ndarray] = {}

        def put(prefix, d):
            for k, v in d.items():
                if isinstance(v, dict):
                    put(f"{prefix}:{k}", v)
                else:
                    flat[f"{prefix}:{k}"] = np.asarray(v)

        put(FIELD + name, data)
        return flat
    return {FIELD + name: np.asarray(data)}


def _struct_dict(prefix: str, arrays: Dict[str, np.ndarray]) -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for key, arr in arrays.items():
        if not key.startswith(prefix + ":"):
            continue
        parts = key[len(prefix) + 1:].split(":")
        d = out
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = arr
    return out


def restore_fields(fields: Dict[str, Any], arrays: Dict[str, np.ndarray], where: str) -> None:
    """Copy the checkpoint's arrays into the fields (already checked by :func:`check_fields`)."""
    for name, fld in fields.items():
        key = FIELD + name
        if key in arrays:
            fld.from_numpy(arrays[key])
        else:
            fld.from_numpy(_struct_dict(key, arrays))


def check_fields(fields: Dict[str, Any], arrays: Dict[str, np.ndarray], where: str) -> None:
    """Refuse (one-line ConfigError) a checkpoint whose fields are not those the config builds:
    a field missing on either side, or of another shape or dtype.  A private field that only
    the checkpoint has (``contact._rut``, a scratch field made on first use) is skipped."""
    from .yaml_io import ConfigError

    stored = {k[len(FIELD):].split(":")[0] for k in arrays if k.startswith(FIELD)}
    missing = [n for n in fields if n not in stored]
    if missing:
        raise ConfigError(f"{where}: has no field {missing[0]} that this config and code build "
                          f"({len(missing)} missing; expected a checkpoint of this run, made by this version)")
    extra = [n for n in stored if n not in fields and not any(p.startswith("_") for p in n.split("."))]
    if extra:
        raise ConfigError(f"{where}: holds field {sorted(extra)[0]} that this config and code do not build "
                          f"(expected a checkpoint of this run, made by this version)")
    for name, fld in fields.items():
        for key, (shape, dtype) in field_layout(FIELD + name, fld).items():
            got = arrays.get(key)
            if got is None or tuple(got.shape) != shape or got.dtype != dtype:
                have = f"{got.dtype} {tuple(got.shape)}" if got is not None else "absent"
                raise ConfigError(f"{where}: field {key[len(FIELD):]} is {have} where this config builds "
                                  f"{dtype} {shape} (expected a checkpoint of this run's grid, tire and precision)")


def field_layout(key: str, fld) -> Dict[str, Tuple[Tuple[int, ...], np.dtype]]:
    """``{npz key: (shape, dtype)}`` of the arrays :func:`field_arrays` makes of ``fld``, from
    the field's own description (no copy: every first to_numpy of a field is a kernel)."""
    from taichi.lang.matrix import MatrixField
    from taichi.lang.util import to_numpy_type

    members = getattr(fld, "field_dict", None)
    if isinstance(members, dict):
        out = {}
        for k, sub in members.items():
            out.update(field_layout(f"{key}:{k}", sub))
        return out
    shape = tuple(fld.shape)
    if isinstance(fld, MatrixField):
        shape += (fld.n,) if fld.ndim == 1 else (fld.n, fld.m)
    return {key: (shape, np.dtype(to_numpy_type(fld.dtype)))}


# --------------------------------------------------------------------------- the signature
def scenario_signature(sc) -> Dict[str, Any]:
    """The validated scenario as plain JSON (precision and threads included) and its hash."""
    data = sc.model_dump(mode="json")
    text = json.dumps(data, sort_keys=True, allow_nan=True)
    return {"sha256": hashlib.sha256(text.encode()).hexdigest(), "scenario": data}


def first_difference(a, b, path: str = "") -> Optional[str]:
    """The dotted key of the first difference between two JSON values, with both values."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in list(a) + [k for k in b if k not in a]:
            if k not in a or k not in b:
                return f"{path}{k}: {'absent' if k not in a else a[k]!r} in the checkpoint, " \
                       f"{'absent' if k not in b else b[k]!r} in config.yaml"
            d = first_difference(a[k], b[k], f"{path}{k}.")
            if d:
                return d
        return None
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for k, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{path}{k}.")
            if d:
                return d
        return None
    if a != b and not (isinstance(a, float) and isinstance(b, float) and a != a and b != b):
        return f"{path.rstrip('.')}: {a!r} in the checkpoint, {b!r} in config.yaml"
    return None


# --------------------------------------------------------------------------- the file
def write_checkpoint(path: Path, arrays: Dict[str, np.ndarray], host: Dict[str, Any]) -> int:
    """Write ``arrays`` and the ``host`` record to ``path`` atomically; returns its size in bytes."""
    from .outputs import atomic_file

    arrays = dict(arrays)
    arrays[HOST] = np.array(json.dumps(host, allow_nan=True))
    with atomic_file(Path(path)) as fh:
        np.savez(fh, **arrays)
    return Path(path).stat().st_size


def read_checkpoint(path: Path, where: str) -> Tuple[Dict[str, np.ndarray], Dict[str, Any]]:
    """The arrays and host record of a checkpoint; a damaged file is a one-line ConfigError."""
    import zipfile

    from .yaml_io import ConfigError

    try:
        with np.load(path, allow_pickle=False) as f:
            arrays = {k: f[k] for k in f.files}
        host = json.loads(str(arrays.pop(HOST)))
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, json.JSONDecodeError) as exc:
        raise ConfigError(f"{where}: unreadable ({type(exc).__name__}: {' '.join(str(exc).split())[:120]}; "
                          f"expected a checkpoint written by terratire run --checkpoint-every)") from None
    if not isinstance(host, dict) or host.get("format") != FORMAT:
        raise ConfigError(f"{where}: checkpoint format {host.get('format') if isinstance(host, dict) else None!r} "
                          f"(expected {FORMAT}: made by another version of terratire)")
    return arrays, host


class Checkpointer:
    """Writes a run's checkpoint every ``every_s`` seconds of wall time (checked at each safe
    point of the run's loop), and once more when the run stops early (engine.simulation
    WheelRun.run).  ``stats`` records the writes: count, last size (bytes) and seconds."""

    def __init__(self, run_dir: Path, every_s: float, sc, clock=time.monotonic):
        self.path = Path(run_dir) / CHECKPOINT_FILE
        self.every_s = float(every_s)
        self.signature = scenario_signature(sc)
        self._clock = clock
        self._last = clock()
        self.stats = {"count": 0, "bytes": 0, "write_s": 0.0, "total_write_s": 0.0, "sim_time_s": None}

    def due(self) -> bool:
        return self._clock() - self._last >= self.every_s

    def write(self, sim, reason: str = "periodic") -> bool:
        """Checkpoint ``sim`` (at a safe point) unless its error word is set (a diverged state
        is never a checkpoint); returns whether it wrote one.

        A checkpoint that cannot be written (a full disk, a folder gone read-only) does not
        stop the run: the previous checkpoint stays, one warning line goes to stderr (the
        first time), ``stats["error"]`` records it and the next period tries again."""
        import sys

        t0 = time.perf_counter()
        if float(sim.health.to_numpy()[0]) != 0.0:
            return False
        arrays, host = sim.checkpoint_state()
        host.update(format=FORMAT, reason=reason, every_s=self.every_s, signature=self.signature,
                    versions=versions(), written=_now())
        try:
            size = write_checkpoint(self.path, arrays, host)
        except OSError as exc:
            msg = f"{self.path}: cannot write the checkpoint ({exc.strerror or exc}); the run goes on"
            if "error" not in self.stats:
                print(f"terratire: warning: {msg}", file=sys.stderr, flush=True)
            self.stats["error"] = msg
            self._last = self._clock()
            return False
        dt = time.perf_counter() - t0
        self.stats.update(count=self.stats["count"] + 1, bytes=size, write_s=dt,
                          total_write_s=self.stats["total_write_s"] + dt, sim_time_s=sim.t)
        self._last = self._clock()
        return True

    def remove(self) -> None:
        """Delete the checkpoint (a run that completed does not need it)."""
        try:
            self.path.unlink()
        except FileNotFoundError:
            pass


def versions() -> Dict[str, Any]:
    from .._version import __version__
    from .outputs import git_commit

    return {"terratire": __version__, "git_commit": git_commit()}


def _now() -> str:
    import datetime as _dt

    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


# --------------------------------------------------------------------------- signals
class DeferSignals:
    """Hold SIGINT and SIGTERM back until the run's next safe point (:meth:`release`), so that
    the state a stop leaves (and its checkpoint) is that of a whole interval.

    The handler in force before (Python's KeyboardInterrupt, the CLI's SIGTERM) runs at the
    safe point; a second signal before it runs at once.  Only in the main thread (elsewhere,
    e.g. a sweep worker thread, signals are not touched)."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.previous: Dict[int, Any] = {}
        self.pending: Optional[Tuple[int, Any]] = None

    def __enter__(self) -> "DeferSignals":
        if threading.current_thread() is threading.main_thread():
            for s in self.SIGNALS:
                self.previous[s] = signal.signal(s, self._hold)
        return self

    def _hold(self, signum, frame) -> None:
        if self.pending is not None:          # a second signal: stop now
            self._deliver(signum, frame)
        self.pending = (signum, frame)

    def _deliver(self, signum, frame) -> None:
        prev = self.previous.get(signum, signal.SIG_DFL)
        if callable(prev):
            prev(signum, frame)
        elif prev == signal.SIG_DFL:
            if signum == signal.SIGINT:
                raise KeyboardInterrupt
            signal.signal(signum, signal.SIG_DFL)
            os.kill(os.getpid(), signum)

    def release(self) -> None:
        """At a safe point: run the handler of a signal held back (it raises, as a rule)."""
        if self.pending is not None:
            signum, frame = self.pending
            self.pending = None
            self._deliver(signum, frame)

    def __exit__(self, *exc) -> None:
        for s, prev in self.previous.items():
            signal.signal(s, prev)
        if exc[0] is None:
            pending, self.pending = self.pending, None
            if pending is not None:
                self.previous = {s: signal.getsignal(s) for s in self.SIGNALS}
                self._deliver(*pending)
