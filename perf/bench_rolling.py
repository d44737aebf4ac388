"""The reference rolling case end to end: real-time factor (wall / sim) and time per stage.

``reference``: LTX tire (Nm = 100), sandy loam 11 %, 20 mm grid 0.5 m deep in 20 cells,
1 m/s, 10 % slip, terrain every 2 ms, f32 (configs/scenarios/rolling_ltx.yaml).
``fast``: the same with the soil in 10 cells, updated every 10 ms, cutoff 1e-2
(configs/scenarios/rolling_ltx_fast.yaml).
``scm``: the Chrono SCM comparison case, a rigid wheel (R 0.330 m, b 0.212 m, 3 kN, 1 m/s,
SCM slip 0.1) on SCM's demo soil over a 20 mm grid without the subsoil
(configs/scenarios/scm_rigid_wheel.yaml), to set beside SCM's own timers.
``reference`` and ``fast`` run with the scenario's ``stress.update`` (fast by default);
``exact`` is the reference case with ``stress.update: exact`` (today's every-cell update).

The accuracy contract of the fast update (after the timings; --no-contract leaves it
out): the shortened reference case (tire.masses_per_plane=48, settle, 1 s of rolling) in
exact and in fast mode on the same inputs, drawbar pull, torque, sinkage and rut (steady
means) within 1 %, the total soil energy within 2 %, and per cell density_change,
sigma_z_max and energy within 2 % of each field's largest value (CONTRACT;
tests/test_fast_update.py holds the same numbers).
The rolling phase is timed after a warm-up that compiles every kernel, so the numbers are
the steady cost.  ``setup`` is the WheelRun's construction (fields, their set-up kernels),
``first`` the first interval of the run as users get it: both compile the kernels or load
them from Taichi's offline cache (a fresh backend per row, so after the first row of a
case they are cache loads when the cache is on).  ``wall/sim`` is the run as users get
it (an interval in one launch, two under --quick-compile: kernels.wheel_interval; nothing
waited for); ``staged`` and the stage columns come from the same intervals run again with
the loads, stress and compaction launched separately and each stage waited for (WheelRun
time_stages).

    python -m terratire.perf.bench_rolling [--threads 1 2] [--seconds 2.0] [--precision f32]
                                           [--cases reference exact fast scm] [--no-contract]
                                           [--repeats 1]

After each row on the CPU the throughput kernel of perf.bench_cores is timed at the row's
thread count (``cores_probe_ns_per_element_step``); its speed-up over the one-thread row's,
printed beside the rows' and kept in the JSON (``cores_probe_speedup``), says whether the
threads then ran as cores of their own (about 2x) or as one core's two hardware threads
(about 1x), which on the development VM changes within seconds.

``--repeats R`` measures every row R times, round after round, and reports each row's
median round (median_rows): the development VM drifts by up to 2x within minutes, so a
thread ratio from single rows minutes apart can read the drift (perf/ab_rolling times
variants of one thread count in alternating blocks).
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

from .bench_cores import probe
from .common import positive_int, print_table, upper_middle, write_results

SCENARIOS = Path(__file__).resolve().parent.parent / "configs" / "scenarios"
CASES = {"reference": SCENARIOS / "rolling_ltx.yaml", "exact": SCENARIOS / "rolling_ltx.yaml",
         "fast": SCENARIOS / "rolling_ltx_fast.yaml", "scm": SCENARIOS / "scm_rigid_wheel.yaml"}
CASE_OVERRIDES = {"exact": ["stress.update=exact"]}
# the fast update against the exact one (docs/performance.md, Fast soil update): the steady means'
# relative difference, the total soil energy's, and the per-cell fields' largest difference
# over the field's largest value
CONTRACT = {"fx_n": 0.01, "my_nm": 0.01, "sinkage_m": 0.01, "rut_depth_m": 0.01, "energy_j": 0.02,
            "density_change": 0.02, "sigma_z_max": 0.02, "energy": 0.02}
CONTRACT_CASE = ("rolling_ltx.yaml", 1.0, ["tire.masses_per_plane=48"])
# measured and printed with the contract, no limit: the one-soil displacement work's total
OUTSIDE_CONTRACT = ("displacement_work_j",)


def run_shortened(scenario, roll_s, overrides, update, launch="auto", pipeline=True):
    """One wheel run of ``scenario`` (a path or a shipped name) on the current backend with
    ``stress.update=update`` and its last phase cut to ``roll_s``, stepped as WheelRun.run
    steps (pipelined where the run is; ``launch``, ``pipeline``: WheelRun's): (steady
    means of the last half of that phase, the soil's total energy, the terrain's fields,
    wall s, whether it was pipelined, whether its pipelined interval fell back to the
    plain order)."""
    from ..engine.config import load_scenario
    from ..engine.drivers import apply_drivers
    from ..engine.simulation import WHEEL_COLUMNS, WheelRun

    path = SCENARIOS / scenario if not Path(scenario).exists() else Path(scenario)
    sc, _ = load_scenario(path, list(overrides) + [f"stress.update={update}"])
    run = WheelRun(sc, launch=launch, pipeline=pipeline)
    t0 = time.perf_counter()
    for p in range(sc.passes):
        run.place(sc.phases[0].drivers)
        for ph in sc.phases:
            apply_drivers(run.tire, ph.drivers)
            duration = roll_s if ph is sc.phases[-1] else ph.duration_s
            for _ in range(max(1, int(round(duration / run.steps["terrain_dt"])))):
                run.pipelined_interval(p, ph.drivers)
            run.drain(p, ph.drivers)
    fields = run.terrain.fields()
    energy = run.terrain.totals_host()["energy_j"]
    wall = time.perf_counter() - t0
    table = run.recorder.table()
    c = {name: i for i, name in enumerate(WHEEL_COLUMNS)}
    rows = table[table[:, c["t_s"]] > run.t - 0.5 * roll_s + 1e-9]
    means = {k: float(rows[:, c[k]].mean()) for k in ("fx_n", "my_nm", "rut_depth_m")}
    means["sinkage_m"] = float(rows[:, [c["sinkage_left_m"], c["sinkage_right_m"], c["sinkage_belt_m"]]].mean())
    return means, float(energy), fields, wall, run.pipelined, run.pipelined and run.tire_after_soil


def contract_errors(exact, fast):
    """The contract's measures (CONTRACT's keys) of ``fast`` against ``exact`` (run_shortened)."""
    import numpy as np

    out = {k: abs(fast[0][k] - exact[0][k]) / max(abs(exact[0][k]), 1e-12) for k in exact[0]}
    out["energy_j"] = abs(fast[1] - exact[1]) / max(abs(exact[1]), 1e-12)
    for key in ("density_change", "sigma_z_max", "energy"):
        a, b = exact[2][key], fast[2][key]
        out[key] = float(np.abs(b - a).max() / max(np.abs(a).max(), 1e-30))
    out["mass_per_area"] = float(np.abs(fast[2]["mass_per_area"] - exact[2]["mass_per_area"]).max())
    # reported beside the contract, not part of it (OUTSIDE_CONTRACT): the one-soil
    # displacement work depends on when the bands' settlement catches up (docs/model.md)
    if "displacement_work" in exact[2]:
        a, b = (float(np.sum(x[2]["displacement_work"], dtype=np.float64)) for x in (exact, fast))
        out["displacement_work_j"] = abs(b - a) / max(abs(a), 1e-30)
    return out


def contract(threads, precision, arch, scenario=CONTRACT_CASE[0], roll_s=CONTRACT_CASE[1],
             overrides=CONTRACT_CASE[2]):
    """The fast update against the exact one on a shortened case: a row of errors and limits."""
    from ..engine import backend

    backend.init(arch, threads, precision)
    exact = run_shortened(scenario, roll_s, overrides, "exact")
    fast = run_shortened(scenario, roll_s, overrides, "fast")
    errors = contract_errors(exact, fast)
    return {"scenario": scenario, "roll_s": roll_s, "overrides": list(overrides), "errors": errors,
            "limits": CONTRACT, "holds": all(errors[k] <= v for k, v in CONTRACT.items()),
            "wall_exact_s": exact[3], "wall_fast_s": fast[3],
            "exact": exact[0] | {"energy_j": exact[1]}, "fast": fast[0] | {"energy_j": fast[1]}}


def time_rolling(threads, precision, arch, seconds, overrides=(), case="reference"):
    from ..engine import backend
    from ..engine.config import load_scenario
    from ..engine.drivers import apply_drivers
    from ..engine.simulation import WheelRun

    backend.init(arch, threads, precision)
    sc, _ = load_scenario(CASES[case], [f"run.precision={precision}"] + CASE_OVERRIDES.get(case, [])
                          + list(overrides))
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
        t_first = time.perf_counter()
        for _ in range(int(round(0.15 / run.steps["terrain_dt"]))):
            run.pipelined_interval(0, roll)
            # the first interval compiles (pipelined: the first two, the tire's alone first)
            if first is None and run.launched_every_kernel:
                backend.sync()
                first = time.perf_counter() - t_first
        run.drain(0, roll)
    backend.sync()
    run.time_stages = False                     # the run as users get it (WheelRun.run's intervals)
    t0 = time.perf_counter()
    for _ in range(n):
        run.pipelined_interval(0, roll)
    run.drain(0, roll)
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
    stages = [k for k in run.stage_s if k not in ("terrain", "interval")]
    # right after the row, whether the threads ran as cores of their own (perf.bench_cores):
    # on the 2-vCPU VM the host switches between two cores and one core's two hardware threads
    probe_ns = probe(threads, 5, ("throughput",))[0]["ns_per_element_step"] if arch == "cpu" else None
    return {"case": case, "threads": threads, "precision": precision, "arch": arch,
            "cores_probe_ns_per_element_step": probe_ns,
            "update": run.terrain.update_mode if sc.coupling.terrain else None, "sim_s": sim, "wall_s": wall,
            "wall_per_sim": wall / sim, "staged_wall_per_sim": wall_staged / sim, "tire_dt_s": run.steps["dt"],
            "substeps_per_update": run.steps["n_sub"], "setup_s": setup, "first_interval_s": first,
            "stage_wall_per_sim": {k: (run.stage_s[k] - stages0[k]) / sim for k in stages}}


def median_rows(samples):
    """One row per (case, precision, threads): its median round by wall/sim (the upper
    middle one of an even count: a round that was measured, so that the row's staged,
    stage, setup and first-interval columns all come from one round), with every round's
    wall/sim beside it.  With more than one round the median round's setup and first
    interval are usually loads from Taichi's offline cache, not the first round's compile."""
    groups = {}
    for r in samples:
        groups.setdefault((r["case"], r["precision"], r["threads"]), []).append(r)
    return [upper_middle(group, key=lambda r: r["wall_per_sim"])
            | {"wall_per_sim_samples": [r["wall_per_sim"] for r in group]} for group in groups.values()]


def thread_ratios(rows, cases, precision):
    """Per case with a one-thread row: each other thread count's speed-up over it, of the
    rows' wall/sim and of their throughput probes (perf.bench_cores; a row without a probe,
    off the CPU, has none)."""
    speedups, probes = {}, {}
    for c in cases:
        mine = [r for r in rows if r["case"] == c and r["precision"] == precision]
        by = {r["threads"]: r["wall_per_sim"] for r in mine}
        if 1 in by and len(by) > 1:
            speedups[c] = {th: by[1] / w for th, w in by.items() if th != 1}
            probe_by = {r["threads"]: r.get("cores_probe_ns_per_element_step") for r in mine}
            probes[c] = {th: probe_by[1] / v for th, v in probe_by.items() if th != 1 and v and probe_by[1]}
    return speedups, probes


def main(threads=(1, 2), precisions=("f32",), arch="cpu", seconds=2.0, out_dir=Path("perf/results"),
         cases=("reference", "exact", "fast", "scm"), with_contract=True, repeats=1):
    # repeats: the rows round after round (every case and thread count once a round), each
    # row's median kept: the VM drifts by up to 2x within minutes, and a ratio of two rows
    # measured once each, minutes apart, reads the drift (perf/ab_rolling)
    samples = [time_rolling(th, p, arch, seconds, case=c) | {"round": k} for k in range(repeats)
               for c in cases for p in precisions for th in threads]
    rows = median_rows(samples)
    stages = list(rows[0]["stage_wall_per_sim"])
    header = f"{'case':9s} {'update':6s} {'prec':4s} {'thr':>3s} {'setup s':>7s} {'first s':>7s} {'wall/sim':>8s} " \
        f"{'staged':>8s} " + " ".join(f"{s[:12]:>12s}" for s in stages)
    print_table(header, [f"{r['case']:9s} {str(r['update']):6s} {r['precision']:4s} {r['threads']:3d} "
                         f"{r['setup_s']:7.2f} {r['first_interval_s']:7.2f} {r['wall_per_sim']:8.2f} "
                         f"{r['staged_wall_per_sim']:8.2f} "
                         + " ".join(f"{r['stage_wall_per_sim'][s]:12.3f}" for s in stages) for r in rows])
    speedups, probes = thread_ratios(rows, cases, precisions[0])
    for c, by in speedups.items():
        print(f"{c}: " + ", ".join(f"{th} threads {s:.2f}x one" + (
            f" (throughput probe after the row: {probes[c][th]:.2f}x; ~1x: one core's two hardware threads)"
            if th in probes[c] else "") for th, s in by.items()))
    if repeats > 1:
        print(f"(each row its median round of {repeats}; wall/sim of every round in the JSON)")
    meta = {"scenarios": {c: CASES[c].name for c in cases}, "speedup_over_one_thread": speedups,
            "cores_probe_speedup": probes, "repeats": repeats}
    if with_contract:
        row = contract(max(threads), precisions[0], arch)
        meta["contract"] = row
        print(f"\nfast against exact, {row['scenario']} {' '.join(row['overrides'])}, {row['roll_s']} s rolling "
              f"({'holds' if row['holds'] else 'FAILS'}):")
        print_table(f"{'measure':16s} {'error':>9s} {'limit':>7s}",
                    [f"{k:16s} {row['errors'][k]:9.2e} {v:7.2f}" for k, v in CONTRACT.items()]
                    + [f"{k:16s} {row['errors'][k]:9.2e} {'(none)':>7s}" for k in OUTSIDE_CONTRACT
                       if k in row["errors"]])
    return write_results(out_dir, "rolling", rows, meta)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--precision", nargs="+", default=["f32"])
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--out", type=Path, default=Path("perf/results"))
    ap.add_argument("--cases", nargs="+", choices=list(CASES), default=list(CASES))
    ap.add_argument("--no-contract", action="store_true", help="leave out the fast-against-exact comparison")
    ap.add_argument("--repeats", type=positive_int, default=1,
                    help="rounds of every row, alternating; each row reports its median round")
    a = ap.parse_args()
    main(a.threads, a.precision, a.arch, a.seconds, a.out, a.cases, not a.no_contract, a.repeats)
