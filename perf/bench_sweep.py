"""A slip sweep of short runs three ways: the study runner on a Dask LocalCluster against the
sweep path before it (a process pool whose every point restarts Taichi and builds new fields,
so it compiles or loads its kernels again) and against one ``terratire run`` process per point.

    python -m terratire.perf.bench_sweep                        # 20 points, 2 workers x 1 thread
    python -m terratire.perf.bench_sweep --points 8 --modes study jobs --seconds 0.3
    python -m terratire.perf.bench_sweep --study thesis_slip --modes study jobs    # a shipped study's points

Every mode runs the same points (``rolling_ltx_fast`` rolled ``--seconds``, slip 0 to 0.8, or
the points of ``--study``) at one Taichi thread each, ``--workers`` at a time.  Before the
timings one point runs once so that Taichi's offline cache holds the kernels for every mode
alike (the modes that start fresh objects then load instead of compile).  Per point the time splits into start-up
(everything but the steady simulation: process start and imports where a mode has them,
Taichi, building or rewinding the run, the first interval, which compiles or loads the
kernels) and simulation (the rest of the run).  Prints a table and writes
``perf/results/bench_sweep.json``.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path
from typing import Dict, List

import numpy as np

from .common import print_table, write_results

SCENARIO = "rolling_ltx_fast"


def overrides(seconds: float, slip: float) -> List[str]:
    return [f"phases.1.duration_s={seconds}", f"steady_window_s={seconds / 2}", "snapshot_times_s=[]",
            "figures=false", "vtk=false", "run.threads=1", f"drivers.slip_ratio={slip}"]


def _old_point(args) -> Dict:
    """The sweep path before the study runner: run_scenario in a pool worker (a new ti.init
    and new fields every point)."""
    out, source, point_overrides = args
    from ..engine.runner import run_scenario

    t0 = time.perf_counter()
    res = run_scenario(source, point_overrides, Path(out), quiet=True, threads=1)
    return {"wall_s": time.perf_counter() - t0, "meta": res.meta}


def _split(wall: float, meta: Dict) -> Dict:
    sim = meta["wall_time_s"] - (meta.get("first_interval_wall_s") or 0.0)
    return {"wall_s": wall, "startup_s": wall - sim, "simulation_s": sim}


def run_jobs(tmp: Path, plan, workers: int) -> List[Dict]:
    import multiprocessing

    tasks = [(str(tmp / f"jobs_{i}"), p.source, p.overrides + ["run.threads=1"]) for i, p in enumerate(plan.points)]
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        res = list(pool.map(_old_point, tasks))
    return [_split(r["wall_s"], r["meta"]) for r in res]


def run_processes(tmp: Path, plan, workers: int) -> List[Dict]:
    def one(i_p):
        i, p = i_p
        out = tmp / f"proc_{i}"
        cmd = [sys.executable, "-m", "terratire", "run", p.source, "--quiet", "--threads", "1", "--out", str(out)]
        cmd += sum([["--set", o] for o in p.overrides], [])
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        return _split(time.perf_counter() - t0, json.loads((out / "meta.json").read_text()))

    with ThreadPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(one, enumerate(plan.points)))


def run_study_mode(tmp: Path, plan, workers: int) -> List[Dict]:
    from ..engine.study import run_study

    res = run_study(plan, tmp / "study", workers=workers, threads=1, figures=False, progress=lambda line: None)
    rows = []
    for r in res["rows"]:
        wall, sim, first = float(r["wall_s"]), float(r["sim_s"]), float(r["first_interval_s"] or 0.0)
        rows.append({"wall_s": wall, "startup_s": wall - (sim - first), "simulation_s": sim - first,
                     "of_which_output_s": float(r["write_s"]), "kernels_compiled": int(r["kernels_compiled"]),
                     "worker": r["worker"]})
    return rows


MODES = {"study": run_study_mode, "jobs": run_jobs, "process": run_processes}
LABELS = {"study": "study runner, Dask LocalCluster", "jobs": "before: --jobs pool, new Taichi per point",
          "process": "one terratire run process per point"}


def make_plan(points: int, seconds: float, study: str = None):
    from ..engine.study import load_study, plan_study, plan_vary

    if study:
        s, path = load_study(study)
        return plan_study(s, path, ["run.threads=1"])
    slips = [float(f"{v:.6g}") for v in np.linspace(0.0, 0.8, points)]
    return plan_vary(SCENARIO, [("drivers.slip_ratio", slips)], overrides(seconds, 0.0)[:-1])


def main(points: int = 20, workers: int = 2, seconds: float = 0.5, modes=("study", "jobs", "process"),
         out_dir: Path = Path("perf/results"), study: str = None) -> Dict:
    plan = make_plan(points, seconds, study)
    n = len(plan.points)
    rows = []
    with tempfile.TemporaryDirectory(prefix="terratire-bench-sweep-") as tmp:
        tmp = Path(tmp)
        first = plan.points[0]
        subprocess.run([sys.executable, "-m", "terratire", "run", first.source, "--quiet", "--threads", "1", "--out",
                        str(tmp / "warm")] + sum([["--set", o] for o in first.overrides], []),
                       check=True, capture_output=True)          # the offline cache holds the kernels
        for mode in modes:
            t0 = time.perf_counter()
            per_point = MODES[mode](tmp, plan, workers)
            total = time.perf_counter() - t0
            rec = {"mode": mode, "label": LABELS[mode], "points": n, "workers": workers,
                   "total_wall_s": total, "wall_per_point_s": total / n,
                   "mean_point_wall_s": float(np.mean([p["wall_s"] for p in per_point])),
                   "mean_startup_s": float(np.mean([p["startup_s"] for p in per_point])),
                   "median_startup_s": float(np.median([p["startup_s"] for p in per_point])),
                   "mean_simulation_s": float(np.mean([p["simulation_s"] for p in per_point])),
                   "per_point": per_point}
            rows.append(rec)
            print(f"{mode}: {total:.1f} s", file=sys.stderr, flush=True)
    base = {r["mode"]: r["total_wall_s"] for r in rows}
    lines = [f"{r['label']:42s} {r['total_wall_s']:8.1f} {r['wall_per_point_s']:8.2f} {r['mean_point_wall_s']:8.2f} "
             f"{r['mean_startup_s']:8.2f} {r['median_startup_s']:8.2f} {r['mean_simulation_s']:8.2f}" for r in rows]
    what = study or f"{n}-point slip sweep"
    print_table(f"{what + ', ' + str(workers) + ' at a time, 1 thread each':42s} {'total s':>8s} {'s/point':>8s} "
                f"{'point s':>8s} {'start s':>8s} {'median':>8s} {'sim s':>8s}", lines)
    ratios = {m: base[m] / base["study"] for m in base if "study" in base and m != "study"}
    for m, ratio in ratios.items():
        print(f"study runner {ratio:.2f}x faster than '{LABELS[m]}'")
    name = "sweep" if not study else f"sweep_{study}"
    return write_results(out_dir, name, rows, {"ratios_vs_study": ratios, "scenario": plan.source,
                                               "study": study, "points": n})


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=20)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seconds", type=float, default=0.5, help="rolling phase per point, s (after 0.3 s settling)")
    ap.add_argument("--modes", nargs="+", choices=list(MODES), default=list(MODES))
    ap.add_argument("--study", help="the points of this study file or shipped study instead (thesis_slip)")
    ap.add_argument("--out", type=Path, default=Path("perf/results"))
    a = ap.parse_args()
    main(a.points, a.workers, a.seconds, a.modes, a.out, a.study)
