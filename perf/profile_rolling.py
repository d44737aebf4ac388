"""Where a wheel run's terrain interval goes: Taichi's kernel profiler over the staged plan.

Why: ``bench rolling``'s stage columns split an interval into tire, loads, stress,
compaction and diagnostics, but a fast-update interval is a dozen parallel tasks (one per
depth band and stage), and the choice of what to change next needs each task's time.
This runs a scenario (the main job by default) with each stage launched apart
(WheelRun ``time_stages``), warms up, then records ``--intervals`` intervals with
Taichi's kernel profiler on, and prints the tasks by total time with the bands' layout
(cells, period, coarse spacing, columns of their last update).  Task names are Taichi's:
``kernel_fast_stress_..._kernel_<n>_range_for`` is the n-th task of that kernel, the
bands' loops in band order with a serial task between them.  The profiler times each
task on the device, not the Python launch around it (about 0.1 ms per launch on the
2-core VM), so the tasks add up to less than the staged wall time.

    python -m terratire.perf.profile_rolling [--threads 1] [--intervals 250] [--set KEY=VALUE] ...

(``--set`` repeats, as in ``terratire run``; the backend is the CPU in f32 on ``--threads``,
so ``run.*`` keys are refused.)

Prints a table and writes perf/results/bench_profile_rolling.json (or --out).
"""
import argparse
import contextlib
import io
import re
import time
from pathlib import Path

from .common import print_table, rolling_run, sets_run_keys, write_results

SCENARIO = "rolling_ltx"
RUN_KEYS_REFUSED = "--set run.* is not taken: the profile's backend is the CPU, f32, on --threads"


ROW = re.compile(r"\[\s*([\d.]+)%\s+([\d.]+) s\s+(\d+)x \|\s*([\d.]+)\s+([\d.]+)\s+([\d.]+) ms\] (\S+)")


def profile(threads: int, intervals: int, warmup: int, overrides, scenario: str = SCENARIO):
    import taichi as ti

    from ..engine import backend

    if sets_run_keys(overrides):
        raise ValueError(RUN_KEYS_REFUSED)
    backend.init("cpu", threads, "f32", profile=True)
    run, roll = rolling_run(scenario, overrides, warmup, time_stages=True)
    backend.sync()
    ti.profiler.clear_kernel_profiler_info()
    t0 = time.perf_counter()
    for _ in range(intervals):
        run.interval(0, roll)
    backend.sync()
    staged = (time.perf_counter() - t0) / (intervals * run.steps["terrain_dt"])
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        ti.profiler.print_kernel_profiler_info("count")
    # per interval: a task's total over the intervals (a task need not run once per interval)
    tasks = [{"task": m[7], "share": float(m[1]) / 100.0, "count": int(m[3]), "min_ms": float(m[4]),
              "mean_ms": float(m[5]), "max_ms": float(m[6]), "ms_per_interval": float(m[2]) * 1e3 / intervals}
             for m in ROW.finditer(text.getvalue())]
    bands = [{"cells": [b.k0, b.k1], "period": b.period, "coarse": b.c,
              "columns": [int(v) for v in b.region.to_numpy()[0]]} for b in run.terrain.bands]
    return {"scenario": scenario, "overrides": list(overrides), "threads": threads, "intervals": intervals,
            "terrain_dt_s": run.steps["terrain_dt"], "loads": int(run.terrain.load_count[None]),
            "staged_wall_per_sim": staged, "tasks": tasks, "bands": bands}


def main(threads=1, intervals=250, warmup=100, overrides=(), out_dir=Path("perf/results")):
    rec = profile(threads, intervals, warmup, overrides)
    dt_ms = rec["terrain_dt_s"] * 1e3
    print(f"{rec['scenario']} {' '.join(rec['overrides'])}: {threads} thread(s), {intervals} intervals, "
          f"{rec['loads']} loads, staged wall/sim {rec['staged_wall_per_sim']:.2f}")
    print_table(f"{'task':58s} {'ms/interval':>11s} {'max ms':>7s} {'wall/sim':>8s}",
                [f"{t['task'][:58]:58s} {t['ms_per_interval']:11.3f} {t['max_ms']:7.3f} "
                 f"{t['ms_per_interval'] / dt_ms:8.3f}" for t in rec["tasks"] if t["ms_per_interval"] >= 0.005])
    print_table(f"{'band cells':10s} {'period':>6s} {'coarse':>6s} {'columns (i0 i1 j0 j1)':>24s}",
                [f"{b['cells'][0]:3d}-{b['cells'][1]:<6d} {b['period']:6d} {b['coarse']:6d} "
                 f"{str(b['columns']):>24s}" for b in rec["bands"]])
    return write_results(out_dir, "profile_rolling", [rec])


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--intervals", type=int, default=250)
    ap.add_argument("--warmup", type=int, default=100, help="intervals before the profile (compiles the kernels)")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                    help="scenario override, as terratire run's --set")
    ap.add_argument("--out", type=Path, default=Path("perf/results"))
    a = ap.parse_args()
    if sets_run_keys(a.overrides):
        ap.error(RUN_KEYS_REFUSED)
    main(a.threads, a.intervals, a.warmup, a.overrides, a.out)
