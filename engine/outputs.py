"""The run directory every scenario writes, and the device-to-host diagnostics recorder.

Files (all written atomically: a temporary file renamed into place, so an interrupted
or failed run never leaves a half-written file and never clobbers a good one):

* ``config.yaml``    the fully resolved input (named soils/tires inlined, overrides applied)
* ``meta.json``      version, git commit, arch, threads, precision, sim/wall time, real-time factor
* ``summary.json``   the headline numbers of the run
* ``timeseries.csv`` header row, SI units (documented in the README)
* ``fields.npz``     final per-cell fields and grid geometry
* ``status.json``    running / complete / failed (with the message) / interrupted, with times
* ``*.png``          figures
"""
from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import subprocess
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import yaml


def _file_mode() -> int:
    """The mode ``open()`` would give a new file: 0o666 less the umask (0644 under umask 022)."""
    umask = os.umask(0o022)
    os.umask(umask)
    return 0o666 & ~umask


def _atomic_bytes(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, _file_mode())          # mkstemp makes 0600: others could not read the results
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_file(path: Path):
    """A binary file handle on a temporary file beside ``path``, flushed to disk and renamed to
    ``path`` when the block ends; removed instead if the block raises (a checkpoint's writer:
    a crash or a signal while writing leaves the previous file whole)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, _file_mode())
        with os.fdopen(fd, "wb") as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


RUN_FILES = ("config.yaml", "meta.json", "summary.json", "status.json")   # any of them marks a terratire run directory


def check_out_dir(path: os.PathLike, overwrite: Optional[bool] = None) -> Path:
    """Refuse a run directory that cannot receive the run, before anything is simulated.

    Always refused: ``path`` is a file, lies below a file, or cannot be written.  With
    ``overwrite=False`` an existing non-empty folder is refused too; with ``True`` it may
    be cleared (:func:`clear_run_dir`), but only if it holds a terratire run (one of
    :data:`RUN_FILES`), so that a mistyped ``--out`` never deletes an unrelated folder.
    ``None`` (library callers: sweeps, validation) keeps writing into an existing folder.
    Nothing is created.  Bad input raises a one-line :class:`ConfigError`.
    """
    from .yaml_io import ConfigError

    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ConfigError(f"--out {p}: is a file (expected a folder for the run directory)")
    nearest = p
    while not nearest.exists():
        if nearest.parent == nearest:
            break
        nearest = nearest.parent
    if nearest.exists() and not nearest.is_dir():
        raise ConfigError(f"--out {p}: {nearest} is a file (expected a folder for the run directory)")
    try:                                   # a real probe: os.access says yes to root on a read-only mount
        probe = tempfile.mkdtemp(dir=nearest, prefix=".terratire-probe-")
        os.rmdir(probe)
    except OSError as exc:
        raise ConfigError(f"--out {p}: cannot write in {nearest} ({exc.strerror}; "
                          f"expected a writable folder)") from None
    if p.is_dir() and overwrite is not None and any(p.iterdir()):
        if not overwrite:
            raise ConfigError(f"--out {p}: folder is not empty (expected a new or empty folder, or --overwrite)")
        if p.resolve() in (Path.cwd().resolve(), *Path.cwd().resolve().parents, Path.home().resolve()):
            raise ConfigError(f"--out {p}: is the current folder, one above it or home, not cleared "
                              f"(expected a run directory below them)")
        if not any((p / name).is_file() for name in RUN_FILES):
            raise ConfigError(f"--out {p}: not a terratire run directory, not cleared (expected a folder with "
                              f"{' or '.join(RUN_FILES)} for --overwrite)")
    return p


def clear_run_dir(path: os.PathLike) -> None:
    """Empty the folder ``path`` (checked by :func:`check_out_dir` with ``overwrite=True``)."""
    import shutil

    for child in Path(path).iterdir():
        if child.is_dir() and not child.is_symlink():
            shutil.rmtree(child)
        else:
            child.unlink()


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if np.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    return obj


def _git(args: List[str], where: Optional[os.PathLike]) -> Optional[str]:
    """``git args`` run in ``where`` (default: this package's folder): its output, or None
    where that is not a checkout or git is missing."""
    try:
        out = subprocess.run(["git", *args], cwd=Path(where) if where else Path(__file__).resolve().parent,
                             capture_output=True, text=True, timeout=5)
        return out.stdout if out.returncode == 0 else None
    except Exception:
        return None


def git_commit(where: Optional[os.PathLike] = None) -> Optional[str]:
    """The source tree's git commit, if it is a checkout (None otherwise)."""
    out = _git(["rev-parse", "HEAD"], where)
    return (out.strip() or None) if out is not None else None


def git_tree_dirty(where: Optional[os.PathLike] = None) -> Optional[bool]:
    """Whether the checkout's tracked files differ from its commit (None: not a checkout).
    Benchmarks record it beside the commit, so that a number read on uncommitted code says
    so (2026-12-24: two A/Bs of a working copy could not be reproduced from any commit)."""
    out = _git(["status", "--porcelain", "--untracked-files=no"], where)
    return bool(out.strip()) if out is not None else None


class RunDirectory:
    """A folder that receives one run's files."""

    def __init__(self, path: os.PathLike):
        self.path = Path(path)
        self.path.mkdir(parents=True, exist_ok=True)
        self.written: List[str] = []

    def _file(self, name: str) -> Path:
        self.written.append(name)
        return self.path / name

    def write_yaml(self, name: str, data: Dict[str, Any]) -> None:
        _atomic_bytes(self._file(name), yaml.safe_dump(_jsonable(data), sort_keys=False).encode())

    def write_text(self, name: str, text: str) -> None:
        _atomic_bytes(self._file(name), text.encode())

    def write_json(self, name: str, data: Dict[str, Any]) -> None:
        _atomic_bytes(self._file(name), (json.dumps(_jsonable(data), indent=2) + "\n").encode())

    def write_csv(self, name: str, columns: Sequence[str], rows: np.ndarray) -> None:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(columns)
        for r in np.asarray(rows):
            w.writerow([f"{v:.9g}" for v in r])
        _atomic_bytes(self._file(name), buf.getvalue().encode())

    def write_npz(self, name: str, arrays: Dict[str, np.ndarray]) -> None:
        buf = io.BytesIO()
        np.savez_compressed(buf, **arrays)
        _atomic_bytes(self._file(name), buf.getvalue())

    def figure_path(self, name: str) -> Path:
        """Path for a figure; the caller saves through :func:`save_figure`."""
        return self._file(name)

    def save_figure(self, fig, name: str, dpi: int = 110) -> Path:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi)
        path = self._file(name)
        _atomic_bytes(path, buf.getvalue())
        return path


STATUS_FILE = "status.json"
STATES = ("running", "complete", "failed", "interrupted")


def _now() -> str:
    import datetime as _dt

    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


class RunStatus:
    """The ``status.json`` record of a run directory, rewritten atomically at each change.

    ``state`` is ``running`` from the moment the folder is made, then ``complete``,
    ``failed`` (with ``message``, the one line the CLI printed) or ``interrupted`` (SIGINT or
    SIGTERM); ``started``/``ended`` are UTC ISO times, ``sim_time_s`` how far the simulation
    got, ``partial`` whether the time series and fields are those of an unfinished run.
    """

    def __init__(self, run_dir: "RunDirectory", kind: str, scenario: str, resumed: Optional[Dict[str, Any]] = None):
        """``resumed``: the earlier record of a run that ``terratire resume`` continues; its
        ``started`` stays, and ``resumes`` lists each resume (UTC time, from sim_time_s)."""
        import time

        self.run_dir = run_dir
        self._t0 = time.perf_counter()
        self.record: Dict[str, Any] = {"state": "running", "kind": kind, "scenario": scenario, "pid": os.getpid(),
                                       "started": _now(), "ended": None}
        if resumed is not None:
            self.record["started"] = resumed.get("started") or self.record["started"]
            self.record["resumes"] = list(resumed.get("resumes") or []) + [
                {"at": _now(), "from_sim_time_s": resumed.get("resume_from_s")}]
        self._write()

    def _write(self) -> None:
        _atomic_bytes(self.run_dir.path / STATUS_FILE, (json.dumps(_jsonable(self.record), indent=2) + "\n").encode())

    def finish(self, state: str, message: Optional[str] = None, **fields) -> None:
        import time

        assert state in STATES[1:], state
        self.record.update(state=state, ended=_now(), wall_time_s=time.perf_counter() - self._t0, **fields)
        if message is not None:
            self.record["message"] = message
        self._write()
        if STATUS_FILE not in self.run_dir.written:
            self.run_dir.written.append(STATUS_FILE)


def read_status(run_dir: os.PathLike) -> Optional[Dict[str, Any]]:
    """A run directory's ``status.json`` (None for a run made before there was one); a damaged
    record is a one-line ConfigError."""
    from .yaml_io import ConfigError

    path = Path(run_dir) / STATUS_FILE
    if not path.is_file():
        return None
    try:
        rec = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{run_dir}: {STATUS_FILE}: unreadable ({type(exc).__name__}; expected the run's status "
                          f"record)") from None
    if not isinstance(rec, dict) or rec.get("state") not in STATES:
        raise ConfigError(f"{run_dir}: {STATUS_FILE}: no state of {', '.join(STATES)} (expected the run's status "
                          f"record)")
    return rec


def meta_record(info, sim_time_s: float, wall_time_s: float, scenario: str, extra: Optional[Dict] = None,
                first_interval: Optional[Tuple[float, float]] = None):
    """The ``meta.json`` record of a run.

    ``first_interval`` = (wall s, simulated s) of a wheel run's first terrain interval,
    which compiles every kernel (or loads it from Taichi's offline cache: seconds either
    way).  With it the record adds ``first_interval_wall_s`` and
    ``steady_real_time_factor``, wall/sim over the rest of the run: the rate a long run
    approaches, which ``real_time_factor`` (the whole run) understates on short ones.
    """
    import taichi as ti

    from .._version import __version__

    rec = {
        "terratire_version": __version__,
        "taichi_version": ".".join(str(v) for v in ti.__version__),
        "git_commit": git_commit(),
        "scenario": scenario,
        "arch": info.arch,
        "threads": info.threads,
        "pinned_cpus": list(getattr(info, "pinned_cpus", ())),  # engine.backend.pin_workers; []: left to the OS
        "precision": info.precision,
        "cfg_optimization": info.cfg_optimization,
        "sim_time_s": sim_time_s,
        "wall_time_s": wall_time_s,
        "real_time_factor": wall_time_s / sim_time_s if sim_time_s > 0 else None,
    }
    if first_interval is not None and first_interval[0] is not None:
        first_wall, first_sim = first_interval
        rest_sim = sim_time_s - first_sim
        rec["first_interval_wall_s"] = first_wall
        rec["steady_real_time_factor"] = (wall_time_s - first_wall) / rest_sim if rest_sim > 0 else None
    rec.update(extra or {})
    return rec


class Recorder:
    """Device-side diagnostics buffer flushed to the host every ``chunk`` rows."""

    def __init__(self, columns: Sequence[str], chunk: int = 512):
        import taichi as ti

        self.columns = list(columns)
        self.chunk = int(chunk)
        self.buffer = ti.field(float, (self.chunk, len(self.columns)))
        self.row = 0
        self._host: List[np.ndarray] = []

    def advance(self) -> None:
        """Call after a kernel wrote row ``self.row``; flushes a full chunk."""
        self.row += 1
        if self.row == self.chunk:
            self.flush()

    def flush(self) -> None:
        if self.row:
            self._host.append(self.buffer.to_numpy()[: self.row].astype(np.float64))
            self.row = 0

    def state(self) -> Dict[str, Any]:
        """The rows so far, without flushing (a checkpoint must not change the run): the host
        chunks as one array, and the device row index (the buffer is a field, checkpointed
        with the others)."""
        rows = np.concatenate(self._host, axis=0) if self._host else np.zeros((0, len(self.columns)))
        return {"rows": rows, "row": int(self.row), "chunk": int(self.chunk)}

    def restore(self, rows: np.ndarray, row: int) -> None:
        """Back to :meth:`state`'s rows (with the buffer field restored separately)."""
        rows = np.asarray(rows, dtype=np.float64).reshape(-1, len(self.columns))
        self._host = [rows] if len(rows) else []
        self.row = int(row)

    def table(self) -> np.ndarray:
        self.flush()
        if not self._host:
            return np.zeros((0, len(self.columns)))
        return np.concatenate(self._host, axis=0)
