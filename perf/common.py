"""What every benchmark shares: the machine record and the JSON result file."""
from __future__ import annotations

import json
import os
import platform
from pathlib import Path
from typing import Dict, List


def machine() -> Dict:
    return {"platform": platform.platform(), "processor": platform.processor(), "cpu_count": os.cpu_count()}


def write_results(out_dir, name: str, rows: List[Dict], extra: Dict = None) -> Dict:
    """Write ``<out_dir>/bench_<name>.json`` (benchmark, machine, the source's git commit
    and whether its tree was dirty, rows) and say where."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    from ..engine.outputs import git_commit, git_tree_dirty

    source = {"git_commit": git_commit(), "tree_dirty": git_tree_dirty()}
    rec = {"benchmark": name, "machine": machine(), "source": source, "rows": rows, **(extra or {})}
    path = out_dir / f"bench_{name}.json"
    path.write_text(json.dumps(rec, indent=2))
    print(f"wrote {path}")
    return rec


def best_time(fn, repeats: int = 3) -> float:
    """Shortest wall time (s) of ``repeats`` calls of ``fn``, each ended by a device sync.
    Warm up (compile) before: the first call of a kernel includes its compilation."""
    import math
    import time

    from ..engine import backend

    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        backend.sync()
        best = min(best, time.perf_counter() - t0)
    return best


def sets_run_keys(overrides) -> bool:
    """Whether ``--set`` overrides name a ``run.*`` key, which a benchmark with its own fixed
    backend (CPU, f32, its --threads) cannot apply."""
    return any(o.split("=", 1)[0].strip().startswith("run.") for o in overrides)


def upper_middle(items, key=None):
    """The median item, the upper middle one of an even count: an item that was measured
    (a block, a round), not the mean of two."""
    return sorted(items, key=key)[len(items) // 2]


def rolling_run(scenario, overrides, warmup: int, **wheel_run_options):
    """A WheelRun of ``scenario`` (in f32, with ``overrides``) placed with its last phase's
    drivers and rolled ``warmup`` intervals (compiles its kernels; the rolling settles), on
    the backend already started: (run, drivers)."""
    from ..engine.config import load_scenario
    from ..engine.drivers import apply_drivers
    from ..engine.simulation import WheelRun

    sc, _ = load_scenario(scenario, ["run.precision=f32"] + list(overrides))
    run = WheelRun(sc, **wheel_run_options)
    drivers = sc.phases[-1].drivers
    run.place(drivers)
    apply_drivers(run.tire, drivers)
    for _ in range(warmup):
        run.pipelined_interval(0, drivers)        # as WheelRun.run steps (pipelined where it can be)
    return run, drivers


def positive_int(text: str) -> int:
    """argparse type of a count of rounds or intervals: a whole number >= 1."""
    import argparse

    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return value


def print_table(header: str, lines: List[str]) -> None:
    print(header)
    print("-" * len(header))
    for line in lines:
        print(line)


def standard_parser(doc: str):
    """The flags the grid benchmarks share: --threads, --precision, --arch, --quick, --out."""
    import argparse

    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--precision", nargs="+", default=["f32", "f64"])
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", type=Path, default=Path("perf/results"))
    return ap
