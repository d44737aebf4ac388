"""The reference rolling case end to end: real-time factor (wall / sim) and time per stage.

``reference``: LTX tire (Nm = 100), sandy loam 11 %, 20 mm grid 0.5 m deep in 20 cells,
1 m/s, 10 % slip, terrain every 2 ms, f32 (configs/scenarios/rolling_ltx.yaml).
``fast``: the same with the soil in 10 cells, updated every 10 ms, cutoff 1e-2
(configs/scenarios/rolling_ltx_fast.yaml).
``scm``: the Chrono SCM comparison case, a rigid wheel (R 0.330 m, b 0.212 m, 3 kN, 1 m/s,
SCM slip 0.1) on SCM's demo soil over a 20 mm grid without the subsoil
(configs/scenarios/scm_rigid_wheel.yaml), to set beside SCM's own timers.
The rolling phase is timed after a warm-up that compiles every kernel, so the numbers are
the steady cost.  ``setup`` is the WheelRun's construction (fields, their set-up kernels),
``first`` the first interval of the run as users get it: both compile the kernels or load
them from Taichi's offline cache (a fresh backend per row, so after the first row of a
case they are cache loads when the cache is on).  ``wall/sim`` is the run as
users get it (the terrain update in one launch, nothing waited for); ``staged`` and the
stage columns come from the same intervals run again with the loads, stress and
compaction launched separately and each stage waited for (WheelRun time_stages).

    python -m terratire.perf.bench_rolling [--threads 1 2] [--seconds 2.0] [--precision f32]
                                           [--cases reference fast scm]
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

from .common import print_table, write_results

SCENARIOS = Path(__file__).resolve().parent.parent / "configs" / "scenarios"
CASES = {"reference": SCENARIOS / "rolling_ltx.yaml", "fast": SCENARIOS / "rolling_ltx_fast.yaml",
         "scm": SCENARIOS / "scm_rigid_wheel.yaml"}


def time_rolling(threads, precision, arch, seconds, overrides=(), case="reference"):
    from ..engine import backend
    from ..engine.config import load_scenario
    from ..engine.drivers import apply_drivers
    from ..engine.simulation import WheelRun

    backend.init(arch, threads, precision)
    sc, _ = load_scenario(CASES[case], [f"run.precision={precision}"] + list(overrides))
    t0 = time.perf_counter()
    run = WheelRun(sc)
    roll = sc.phases[-1].drivers
    run.place(roll)
    apply_drivers(run.tire, roll)
    backend.sync()
    setup = time.perf_counter() - t0
    n = int(round(seconds / run.steps["terrain_dt"]))
    first = None
    for staged in (False, True):                # warm-up: compile both launch plans, the users' one first
        run.time_stages = staged
        for _ in range(int(round(0.15 / run.steps["terrain_dt"]))):
            t0 = time.perf_counter()
            run.interval(0, roll)
            if first is None:
                backend.sync()
                first = time.perf_counter() - t0
    backend.sync()
    t0 = time.perf_counter()                    # the run as users get it: one terrain launch
    for _ in range(n):
        run.interval(0, roll)
    backend.sync()
    wall = time.perf_counter() - t0
    # the profile: the same intervals again with each stage launched and waited for
    run.time_stages = True
    stages0 = dict(run.stage_s)
    t0 = time.perf_counter()
    for _ in range(n):
        run.interval(0, roll)
    backend.sync()
    wall_staged = time.perf_counter() - t0
    sim = n * run.steps["terrain_dt"]
    stages = [k for k in run.stage_s if k != "terrain"]
    return {"case": case, "threads": threads, "precision": precision, "arch": arch, "sim_s": sim, "wall_s": wall,
            "wall_per_sim": wall / sim, "staged_wall_per_sim": wall_staged / sim, "tire_dt_s": run.steps["dt"],
            "substeps_per_update": run.steps["n_sub"], "setup_s": setup, "first_interval_s": first,
            "stage_wall_per_sim": {k: (run.stage_s[k] - stages0[k]) / sim for k in stages}}


def main(threads=(1, 2), precisions=("f32",), arch="cpu", seconds=2.0, out_dir=Path("perf/results"),
         cases=("reference", "fast", "scm")):
    rows = [time_rolling(th, p, arch, seconds, case=c) for c in cases for p in precisions for th in threads]
    stages = list(rows[0]["stage_wall_per_sim"])
    header = f"{'case':9s} {'prec':4s} {'thr':>3s} {'setup s':>7s} {'first s':>7s} {'wall/sim':>8s} {'staged':>8s} " \
        + " ".join(f"{s[:12]:>12s}" for s in stages)
    print_table(header, [f"{r['case']:9s} {r['precision']:4s} {r['threads']:3d} {r['setup_s']:7.2f} "
                         f"{r['first_interval_s']:7.2f} {r['wall_per_sim']:8.2f} "
                         f"{r['staged_wall_per_sim']:8.2f} "
                         + " ".join(f"{r['stage_wall_per_sim'][s]:12.3f}" for s in stages) for r in rows])
    return write_results(out_dir, "rolling", rows, {"scenarios": {c: CASES[c].name for c in cases}})


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--precision", nargs="+", default=["f32"])
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--out", type=Path, default=Path("perf/results"))
    ap.add_argument("--cases", nargs="+", choices=list(CASES), default=list(CASES))
    a = ap.parse_args()
    main(a.threads, a.precision, a.arch, a.seconds, a.out, a.cases)
