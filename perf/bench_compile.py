"""The main job's compile time against its steady speed: with and without Taichi's
control-flow optimisation, the interval in one launch or two.

Why: by default a wheel run's interval is one kernel (kernels.wheel_interval), and
Taichi's compile time, its control-flow optimisation pass (``cfg_optimization``) most of
all, grows faster than linearly in a kernel's size.  ``--quick-compile``
(``TI_CFG_OPTIMIZATION=0``) skips the pass and launches the interval as two kernels (the
tire; the terrain and the row; engine.simulation INTERVAL_LAUNCHES).  This measures both
sides of that trade on the main job (configs/scenarios/rolling_ltx.yaml, f32), each
setting in fresh processes, the two choices apart as well as together:

* ``cold``: a process with an empty kernel cache: the WheelRun's set-up and its first
  interval (in the setting's launches: one, or two as under --quick-compile), which compile;
* ``cached``: a second process on the cache the first one filled: the same, loaded;
* ``wall/sim``: each process then rolls ``--seconds`` after 0.15 s of warm-up; the table
  gives both processes' values (the VM is shared: compare rows of one run).

    python -m terratire.perf.bench_compile [--threads 1] [--seconds 1.0] [--settings ...]

Prints a table and writes perf/results/bench_compile.json (or --out).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .common import print_table, write_results

MAIN_JOB = Path(__file__).resolve().parent.parent / "configs" / "scenarios" / "rolling_ltx.yaml"
# name: (TI_CFG_OPTIMIZATION, WheelRun launch); the first is the default, the second --quick-compile
SETTINGS = {"optimised": ("1", "one"), "quick": ("0", "two"), "optimised-two": ("1", "two"),
            "quick-one": ("0", "one")}


def child(threads: int, seconds: float, launch: str) -> dict:
    """One process's measure (its environment sets the cache and the setting)."""
    from ..engine import backend
    from ..engine.config import load_scenario
    from ..engine.drivers import apply_drivers
    from ..engine.simulation import WheelRun

    info = backend.init("cpu", threads, "f32")
    sc, _ = load_scenario(MAIN_JOB, ["run.precision=f32"])
    t0 = time.perf_counter()
    run = WheelRun(sc, launch=launch)
    roll = sc.phases[-1].drivers
    run.place(roll)
    apply_drivers(run.tire, roll)
    backend.sync()
    setup = time.perf_counter() - t0
    t0 = time.perf_counter()
    run.interval(0, roll)
    backend.sync()
    first = time.perf_counter() - t0
    dt = run.steps["terrain_dt"]
    for _ in range(int(round(0.15 / dt))):
        run.interval(0, roll)
    backend.sync()
    n = int(round(seconds / dt))
    t0 = time.perf_counter()
    for _ in range(n):
        run.interval(0, roll)
    backend.sync()
    return {"cfg_optimization": info.cfg_optimization, "launch": run.launch, "setup_s": setup,
            "first_interval_s": first, "wall_per_sim": (time.perf_counter() - t0) / (n * dt)}


def measure(setting: str, threads: int, seconds: float) -> dict:
    """A cold process, then a cached one, for one setting."""
    with tempfile.TemporaryDirectory(prefix="terratire_compile_") as cache:
        cfg, launch = SETTINGS[setting]
        env = dict(os.environ, TI_CFG_OPTIMIZATION=cfg, TI_OFFLINE_CACHE_FILE_PATH=cache,
                   TI_LOG_LEVEL="error")
        env.pop("TERRATIRE_TI_CACHE_DIR", None)
        out = []
        for _ in ("cold", "cached"):
            proc = subprocess.run([sys.executable, "-m", "terratire.perf.bench_compile", "--child",
                                   "--threads", str(threads), "--seconds", str(seconds), "--launch", launch],
                                  env=env, capture_output=True, text=True, check=True)
            out.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    cold, cached = out
    return {"setting": setting, "threads": threads, "cfg_optimization": cold["cfg_optimization"],
            "launch": cold["launch"],
            "setup_cold_s": cold["setup_s"], "first_interval_cold_s": cold["first_interval_s"],
            "setup_cached_s": cached["setup_s"], "first_interval_cached_s": cached["first_interval_s"],
            "wall_per_sim": [cold["wall_per_sim"], cached["wall_per_sim"]]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--seconds", type=float, default=1.0, help="simulated seconds timed per process")
    ap.add_argument("--settings", nargs="+", choices=list(SETTINGS), default=list(SETTINGS))
    ap.add_argument("--out", default=str(Path(__file__).parent / "results"))
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--launch", default="auto", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(child(args.threads, args.seconds, args.launch)))
        return
    rows = [measure(s, args.threads, args.seconds) for s in args.settings]
    lines = [f"{r['setting']:>13} {r['launch']:>6} {r['threads']:>7} {r['setup_cold_s']:>9.1f} "
             f"{r['first_interval_cold_s']:>9.1f} "
             f"{r['setup_cached_s']:>11.1f} {r['first_interval_cached_s']:>11.1f} "
             f"{' / '.join(f'{w:.2f}' for w in r['wall_per_sim']):>13}" for r in rows]
    print_table(f"{'setting':>13} {'launch':>6} {'threads':>7} {'setup s':>9} {'first s':>9} {'setup (c) s':>11} "
                f"{'first (c) s':>11} {'wall/sim':>13}", lines)
    print("(c): from the kernel cache the cold process filled; wall/sim: the cold process / the cached one")
    write_results(args.out, "compile", rows, {"scenario": str(MAIN_JOB.name), "seconds": args.seconds})


if __name__ == "__main__":
    main()
