"""The ``terratire`` command line: a thin face over terratire.engine.runner and terratire.perf.

Exit codes: 0 success, 1 run failure, 2 bad input (one line on stderr, no traceback).
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import os
import sys
from pathlib import Path

EXAMPLES = {
    "run": """examples:
  terratire run configs/scenarios/plate_load.yaml
  terratire run rolling_ltx                 # a shipped scenario by name, from any folder
  terratire run configs/scenarios/plate_load.yaml --precision f32 --threads 2 --out runs/plate
  terratire run configs/scenarios/plate_load.yaml --set load.peak_pressures_pa=[50e3,100e3] \\
      --set terrain.spacing_m=0.02 --set soil.layers.0.froehlich_nu=4
  terratire run rolling_ltx --checkpoint-every 60 --out runs/ltx   # then, after Ctrl-C: terratire resume runs/ltx""",
    "resume": """examples:
  terratire resume runs/ltx                 # continue an interrupted or failed run from its checkpoint.npz
  terratire resume runs/ltx --checkpoint-every 300 --quiet""",
    "plot": """examples:
  terratire plot runs/plate
  terratire plot runs/rolling --vtk       # also soil.vti, tire_NNNN.vtp and tire.pvd for ParaView""",
    "info": """examples:
  terratire info
  terratire info --json""",
    "bench": """examples:
  terratire bench stress --threads 1 2 --precision f32 f64
  terratire bench stress --quick --out perf/results
  terratire bench fft --threads 1 2          # FFT stress path vs direct, 4 m x 2 m x 0.5 m
  terratire bench tire --nm 72 100 200 --precision f32 f64
  terratire bench compaction --threads 1 2
  terratire bench rolling --threads 1 2 --seconds 2
  terratire bench rolling --threads 1 2 --repeats 5   # each row the median of 5 alternating rounds
  terratire bench all --quick              # every case, then perf/results/scaling.png""",
    "sweep": """examples:
  terratire sweep thesis_slip                  # a shipped study; runs/study_thesis_slip, rerun to resume
  terratire sweep my_study.yaml --workers 2 --threads 1 --out runs/my_study
  terratire sweep my_study.yaml --scheduler tcp://head-node:8786     # an existing Dask cluster
  terratire sweep configs/scenarios/multipass_rigid.yaml --vary drivers.slip_ratio=0,0.1,0.2,0.4 \
      --set passes=1 --out runs/sweep_slip
  terratire sweep rolling_ltx_fast --vary soil=sandy_loam_11,clay_loam --vary drivers.vertical_load_n=2000,4000""",
    "validate": """examples:
  terratire validate --out runs/validate
  terratire validate --quick --cases bekker_closed_form multipass""",
    "calibrate": """examples:
  terratire calibrate configs/tires/michelin_ltx_at2.yaml --line 215174 -192.64 --loads 5128 11022 \
      --out configs/tires/ltx_calibrated.yaml
  terratire calibrate my_tire.yaml --points 2000:0.0065 4000:0.0129 --out my_tire_calibrated.yaml
  terratire calibrate configs/tires/adams_soft_soil_example.tir --line 310000 0 --loads 2000 4000 6000 \
      --out adams_calibrated.yaml""",
}


class BadInput(Exception):
    """Raised for input errors that the CLI reports with exit code 2."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the interpreter is when it arrives so that it takes the same clean
    stop as Ctrl-C (the run directory marked interrupted, partial results kept, temporary
    folders removed by the finally blocks on the way out); exit 143 instead of 130."""


def _on_sigterm(signum, frame):
    raise Terminated()


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line, as every other bad input is (exit 2)."""

    def error(self, message):
        self.exit(2, f"terratire: error: {self.prog}: {' '.join(message.split())} "
                     f"(see '{self.prog} --help')\n")


def one_line(text) -> str:
    """``text`` as one printable line: every character that is not printable (a line break,
    a form feed or another control character echoed from a bad value) as its escape, so that
    an error stays the one line the exit codes promise."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))


def _common_run_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--arch", choices=["cpu", "cuda", "auto"], help="compute backend (default: config's run.arch)")
    p.add_argument("--threads", type=int, help="CPU threads (default: all cores)")
    p.add_argument("--precision", choices=["f32", "f64"], help="floating-point precision")
    p.add_argument("--out", type=Path, help="run directory (default runs/<kind>_<timestamp>)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="dotted.key=value",
                   help="override any config key, e.g. --set terrain.spacing_m=0.02 (repeatable)")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary screen")
    _quick_compile_flag(p)


def _quick_compile_flag(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick-compile", action="store_true",
                   help="compile the kernels about 5x faster (the main job's first interval about 30 s instead of "
                        "155 s on the 2-core development VM), for a steady step that is as fast on one thread and "
                        "may be slower on more: skips Taichi's control-flow optimisation (TI_CFG_OPTIMIZATION=0) "
                        "and launches a wheel run's interval as two smaller kernels; for short runs of new "
                        "scenarios (perf/bench_compile.py)")


def build_parser() -> argparse.ArgumentParser:
    from .perf.common import positive_int

    parser = Parser(
        prog="terratire",
        description="Taichi-accelerated terrain-and-tire engine for off-road vehicles on soft soil.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Run 'terratire COMMAND --help' for the options and examples of each command.")
    from ._version import __version__

    parser.add_argument("--version", action="version", version=f"terratire {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    fmt = argparse.RawDescriptionHelpFormatter

    p = sub.add_parser("run", help="run a scenario file and write its run directory",
                       description="Run a scenario (configs/scenarios/*.yaml) and write config.yaml, "
                                   "meta.json, summary.json, timeseries.csv, fields.npz and figures.",
                       epilog=EXAMPLES["run"], formatter_class=fmt)
    p.add_argument("scenario", type=Path, help="scenario YAML file, or a shipped scenario by name "
                                              "(e.g. rolling_ltx; see configs/scenarios)")
    _common_run_flags(p)
    p.add_argument("--overwrite", action="store_true",
                   help="clear an existing run directory given as --out (otherwise a non-empty --out is refused)")
    p.add_argument("--checkpoint-every", type=float, metavar="SECONDS",
                   help="wheel runs: write the whole run state to RUN_DIR/checkpoint.npz every SECONDS of wall "
                        "time and when the run stops early (Ctrl-C, SIGTERM, a failure), for terratire resume")

    p = sub.add_parser("resume", help="continue an interrupted or failed run from its checkpoint",
                       description="Continue a wheel run that was interrupted (Ctrl-C, SIGTERM, killed) or failed, "
                                   "from the checkpoint.npz that --checkpoint-every wrote, with the run directory's "
                                   "config.yaml, and finish writing its files as an uninterrupted run would. At one "
                                   "CPU thread the result equals an uninterrupted run bit for bit.",
                       epilog=EXAMPLES["resume"], formatter_class=fmt)
    p.add_argument("run_dir", type=Path, help="the run directory (holds config.yaml, status.json, checkpoint.npz)")
    p.add_argument("--checkpoint-every", type=float, metavar="SECONDS",
                   help="go on checkpointing this often (default: the interrupted run's period)")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary screen")
    _quick_compile_flag(p)

    p = sub.add_parser("plot", help="redraw the figures of a run directory",
                       description="Redraw every figure of a finished run from its files.",
                       epilog=EXAMPLES["plot"], formatter_class=fmt)
    p.add_argument("run_dir", type=Path)
    p.add_argument("--vtk", action="store_true", help="also write soil.vti and the tire frames (.vtp, .pvd)")

    p = sub.add_parser("info", help="versions, backends, threads, GPU",
                       description="Print terratire and Taichi versions, the backends available, "
                                   "CPU threads and whether a CUDA GPU is present.",
                       epilog=EXAMPLES["info"], formatter_class=fmt)
    p.add_argument("--json", action="store_true", help="machine-readable output")

    p = sub.add_parser("bench", help="benchmarks (tables + JSON); see perf/",
                       description="Benchmarks from perf/: print a table and write JSON.",
                       epilog=EXAMPLES["bench"], formatter_class=fmt)
    p.add_argument("case", choices=["stress", "fft", "tire", "compaction", "rolling", "all"],
                   help="which benchmark (fft: the FFT stress path against direct summation)")
    p.add_argument("--seconds", type=float, default=2.0, help="rolling: simulated seconds timed")
    p.add_argument("--nm", type=int, nargs="+", default=[72, 100, 200], help="tire: masses per plane")
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    p.add_argument("--precision", nargs="+", choices=["f32", "f64"], default=["f32", "f64"])
    p.add_argument("--arch", choices=["cpu", "cuda"], default="cpu")
    p.add_argument("--quick", action="store_true", help="smaller problems and fewer repeats")
    p.add_argument("--repeats", type=positive_int, default=1,
                   help="rolling: rounds of every row, alternating; each row reports its median round")
    p.add_argument("--out", type=Path, default=Path("perf/results"))

    p = sub.add_parser("sweep", help="run a study file, or a scenario over --vary lists, on Dask",
                       description="Run a study (configs/studies/*.yaml: a base scenario, axes of values, repeats, "
                                   "a filter; docs/studies.md), or a scenario once per combination of the --vary "
                                   "lists. Every point is validated first, then run on a Dask LocalCluster sized "
                                   "to the machine (or the cluster of --scheduler); each worker starts Taichi once "
                                   "and reuses its compiled kernels. Each point gets its own run directory; "
                                   "results.csv gains a row per finished point; rerunning the same command "
                                   "resumes; sweep_curves.png, sweep_map.png and sweep_risk.png are drawn at the "
                                   "end.",
                       epilog=EXAMPLES["sweep"], formatter_class=fmt)
    p.add_argument("target", type=Path, metavar="STUDY_OR_SCENARIO",
                   help="a study file or shipped study name (thesis_slip); a scenario with --vary")
    p.add_argument("--vary", action="append", default=[], metavar="dotted.key=v1,v2,...",
                   help="values of one config key of SCENARIO (repeatable: the sweep is the product)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="dotted.key=value",
                   help="fixed overrides for every point (after the study's own set)")
    p.add_argument("--workers", type=int, help="LocalCluster worker processes (default: CPU cores // --threads)")
    p.add_argument("--jobs", type=int, help="the same as --workers (its earlier name)")
    p.add_argument("--threads", type=int, help="Taichi CPU threads per point (default 1; with --serial all cores)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run on this running Dask cluster instead of a local one (dask scheduler / dask worker)")
    p.add_argument("--serial", action="store_true", help="run the points one by one in this process, no Dask")
    p.add_argument("--retry-failed", action="store_true", help="on resume, run the failed points again too")
    p.add_argument("--arch", choices=["cpu", "cuda", "auto"], help="compute backend of every point")
    p.add_argument("--precision", choices=["f32", "f64"], help="floating-point precision of every point")
    _quick_compile_flag(p)
    p.add_argument("--out", type=Path, default=None,
                   help="sweep folder (default: runs/study_<name> for a study, so a rerun resumes; a new "
                        "runs/sweep_<timestamp>-<n> for --vary)")

    p = sub.add_parser("validate", help="run the validation cases and write report.md",
                       description="Run the validation cases (Bekker closed form, slip and slip-angle sweeps, "
                                   "bulldozing, rigid-wheel rows x columns, multi-pass, energy) and write report.md, "
                                   "validation.json and figures into the output directory.",
                       epilog=EXAMPLES["validate"], formatter_class=fmt)
    p.add_argument("--out", type=Path, default=Path("runs/validate"))
    p.add_argument("--quick", action="store_true", help="coarser tire (Nm = 48) and fewer points")
    p.add_argument("--threads", type=int, help="CPU threads")
    p.add_argument("--cases", nargs="+", help="subset of cases (default all)")
    _quick_compile_flag(p)

    p = sub.add_parser("calibrate", help="fit a tire's element stiffness to a load-deflection curve",
                       description="Fit the per-element rim stiffness scale of a lumped 3-layer tire so that "
                                   "its static rigid-ground deflections match measured ones, and write the "
                                   "calibrated tire file.",
                       epilog=EXAMPLES["calibrate"], formatter_class=fmt)
    p.add_argument("tire", type=Path, help="tire file: YAML, or an Adams/Tire SOFT-SOIL .tir")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--points", nargs="+", metavar="LOAD_N:DEFLECTION_M", help="measured pairs")
    g.add_argument("--line", nargs=2, type=float, metavar=("SLOPE_N_M", "OFFSET_N"),
                   help="measured line F = slope d + offset (give --loads)")
    p.add_argument("--loads", nargs="+", type=float, help="loads (N) at which to use --line")
    p.add_argument("--out", type=Path, required=True, help="calibrated tire file to write")
    p.add_argument("--threads", type=int)

    # 'terratire calibrate soil SOIL.yaml ...' is rewritten to this command in main()
    p = sub.add_parser("calibrate-soil", help="make a soil's compression law and Bekker curve agree "
                                              "(also: terratire calibrate soil SOIL.yaml)",
                       description="Fit a soil's compression law so that the grid's own plate test reproduces "
                                   "its Bekker pressure-sinkage curve at two plate sizes (--fit compression), or "
                                   "fit Bekker n, k_c, k_phi to the grid's plate test (--fit bekker); write the "
                                   "soil file with its calibration block.",
                       epilog="""examples:
  terratire calibrate soil configs/soils/sandy_loam_11.yaml --out sandy_loam_11_calibrated.yaml
  terratire calibrate soil silt_loam --fit bekker --out silt_loam_bekker.yaml""", formatter_class=fmt)
    p.add_argument("soil", help="soil YAML file or shipped soil name")
    p.add_argument("--out", type=Path, required=True, help="calibrated soil file to write")
    p.add_argument("--fit", choices=["compression", "bekker"], default="compression",
                   help="the side to fit (default compression: the Bekker curve is the measured side)")
    p.add_argument("--sizes", nargs="+", type=float, default=[0.10, 0.20], help="plate sizes b, m (radius)")
    p.add_argument("--pressures", nargs="+", type=float, help="fit pressures, Pa (default 30-150 kPa)")
    p.add_argument("--iterations", type=int, default=30, help="largest number of fit iterations")
    p.add_argument("--max-density", type=float, default=2000.0, metavar="KG_M3",
                   help="no layer's virgin line may pass this density below the largest fit pressure")
    p.add_argument("--threads", type=int)
    return parser


# plausible ranges of a tire's measured load-deflection points (SI)
CALIBRATION_LOAD_N = (0.0, 1e6)
CALIBRATION_DEFLECTION_M = (0.0, 1.0)


def parse_points(items):
    pts = []
    for item in items:
        try:
            load, defl = (float(v) for v in item.split(":"))
        except ValueError:
            raise BadInput(f"--points {item!r}: expected LOAD_N:DEFLECTION_M, e.g. 5128:0.0247") from None
        if not (math.isfinite(load) and math.isfinite(defl)):
            raise BadInput(f"--points {item!r}: load and deflection must be finite numbers (got NaN or inf)")
        if load <= 0 or defl <= 0:
            raise BadInput(f"--points {item!r}: load and deflection must be > 0")
        if load > CALIBRATION_LOAD_N[1] or defl > CALIBRATION_DEFLECTION_M[1]:
            raise BadInput(f"--points {item!r}: expected a load <= {CALIBRATION_LOAD_N[1]:g} N and a deflection "
                           f"<= {CALIBRATION_DEFLECTION_M[1]:g} m (SI units: N and m)")
        pts.append((load, defl))
    return pts


def finite_positive(flag: str, values) -> None:
    """Refuse NaN, inf and values <= 0 among a float flag's values (argparse's float accepts them)."""
    for v in values or []:
        if not math.isfinite(v) or v <= 0:
            raise BadInput(f"{flag} {v:g}: expected a finite number > 0")


def cmd_calibrate(args) -> int:
    from .engine import backend
    from .engine.calibrate import calibrate_tire, points_from_line, write_tire_file
    from .engine.config import TireSpec, read_yaml, validate

    if args.tire.suffix.lower() == ".tir":          # an Adams/Tire SOFT-SOIL property file, as in a scenario
        from .engine.tir import tire_from_tir

        data, unused = tire_from_tir(args.tire)
        if unused:
            print(f"terratire: note: {args.tire}: not used by terratire: {', '.join(unused)}", file=sys.stderr)
    else:
        data = read_yaml(args.tire)
    spec = validate(TireSpec, data, args.tire)
    if spec.model != "lumped_3layer":
        raise BadInput(f"{args.tire}: model: calibration needs model lumped_3layer (got {spec.model!r})")
    if args.points:
        pts = parse_points(args.points)
        loads, defl = [p[0] for p in pts], [p[1] for p in pts]
    else:
        if not args.loads:
            raise BadInput("--line needs --loads LOAD_N [LOAD_N ...]")
        slope, offset = args.line
        if not (math.isfinite(slope) and math.isfinite(offset)) or slope <= 0:
            raise BadInput(f"--line {slope:g} {offset:g}: expected a finite slope > 0 (N/m) and a finite offset (N)")
        finite_positive("--loads", args.loads)
        if max(args.loads) > CALIBRATION_LOAD_N[1]:
            raise BadInput(f"--loads {max(args.loads):g}: expected loads <= {CALIBRATION_LOAD_N[1]:g} N")
        loads = list(args.loads)
        defl = points_from_line(args.line[0], args.line[1], loads)
        if any(d <= 0 for d in defl):
            raise BadInput(f"--line {args.line[0]:g} {args.line[1]:g}: gives a deflection <= 0 at one of --loads")
    backend.init("cpu", args.threads, "f64")
    res = calibrate_tire(spec, loads, defl)
    write_tire_file(args.out, res["spec"], source=args.tire)
    cal = res["spec"].calibration
    for f, m, d in zip(loads, defl, cal["model_deflection_m"]):
        print(f"load {f:9.1f} N: measured {m * 1e3:7.2f} mm, model {d * 1e3:7.2f} mm ({(d / m - 1) * 100:+.1f} %)")
    print(f"rim element scale {res['spec'].element_scale['rim']:.6g} after {cal['iterations']} static solves; "
          f"wrote {args.out}")
    return 0


def cmd_sweep(args) -> int:
    from .engine.runner import backend_overrides
    from .engine.study import load_study, plan_study, run_study
    from .engine.sweep import parse_vary, run_sweep

    if args.workers is not None and args.jobs is not None and args.workers != args.jobs:
        raise BadInput(f"--workers {args.workers} and --jobs {args.jobs}: give one of them (--jobs is --workers)")
    workers = args.workers if args.workers is not None else args.jobs
    if workers is not None and workers < 1:
        raise BadInput(f"--workers {workers}: expected an integer >= 1")
    if workers is not None and (args.scheduler or args.serial):
        raise BadInput("--workers sizes the local cluster: not with --scheduler or --serial")
    if args.scheduler and args.serial:
        raise BadInput("--scheduler and --serial: give one of them")
    extra = list(args.overrides) + backend_overrides(args.arch, None, args.precision)
    how = dict(workers=workers, threads=args.threads, scheduler=args.scheduler, serial=args.serial,
               retry_failed=args.retry_failed)
    if args.vary:
        res = run_sweep(args.target, parse_vary(args.vary), args.out, extra, **how)
    else:
        study, path = load_study(args.target)
        plan = plan_study(study, path, extra)
        res = run_study(plan, args.out if args.out is not None else Path("runs") / f"study_{plan.name}", **how)
    names = [n for _, n in res["plan"].keys]
    width = max([len(r["point"]) for r in res["rows"]] + [5])
    print(f"{'point':{width}s}  {'status':6s}  " + "  ".join(f"{h:>14s}" for h in ("drawbar_pull_n", "torque_nm",
                                                                                   "sinkage_m")))
    for r in res["rows"]:
        print(f"{r['point']:{width}s}  {r['status']:6s}  " + "  ".join(f"{r[h] or '-':>14s}" for h in (
            "drawbar_pull_n", "torque_nm", "sinkage_m")))
    print(f"{len(res['rows'])} points ({', '.join(names)}): results.csv and figures in {res['dir']}")
    if res["failed"]:
        print(f"terratire: {len(res['failed'])} points failed: {', '.join(res['failed'][:5])}"
              f"{' ...' if len(res['failed']) > 5 else ''} (their errors are in results.csv)", file=sys.stderr)
        return 1
    return 0


def cmd_validate(args) -> int:
    from .engine.validate import CASES, run_validation

    cases = args.cases or list(CASES)
    bad = [c for c in cases if c not in CASES]
    if bad:
        raise BadInput(f"--cases {' '.join(bad)}: unknown case (expected some of {', '.join(CASES)})")
    rec = run_validation(args.out, quick=args.quick, cases=cases, threads=args.threads)
    for c in rec["checks"]:
        mark = "pass" if c["pass"] else ("gap " if c["known_gap"] else "FAIL")
        print(f"{mark}  {c['case']}: {c['quantity']}")
    print(f"{rec['passed']} of {rec['total']} checks pass; report in {args.out / 'report.md'}")
    return 0 if rec["passed"] == rec["total"] else 1


def cmd_run(args) -> int:
    from .engine.runner import run_scenario

    if args.checkpoint_every is not None:
        finite_positive("--checkpoint-every", [args.checkpoint_every])
    res = run_scenario(args.scenario, args.overrides, args.out, quiet=args.quiet, arch=args.arch,
                       threads=args.threads, precision=args.precision, overwrite=args.overwrite,
                       checkpoint_every=args.checkpoint_every)
    if not args.quiet:
        print(summary_screen(res))
    return 0


def cmd_resume(args) -> int:
    from .engine.runner import resume_run

    if args.checkpoint_every is not None:
        finite_positive("--checkpoint-every", [args.checkpoint_every])
    res = resume_run(args.run_dir, quiet=args.quiet, checkpoint_every=args.checkpoint_every)
    if not args.quiet:
        print(summary_screen(res))
    return 0


def summary_screen(res) -> str:
    """The one-screen summary printed after a run (``res``: a runner.RunResult)."""
    from .engine.runner import KINDS

    s, m = res.summary, res.meta
    rate = f"{m['real_time_factor']:.3g}" if m.get("real_time_factor") is not None else "n/a"
    lines = [f"terratire {res.kind} on {s.get('soil', 'rigid ground')}: done",
             f"  sim time {m['sim_time_s']:.3g} s, wall {m['wall_time_s']:.3g} s, "
             f"wall/sim {rate} ({m['arch']}, {m['threads']} threads, {m['precision']})"]
    if m.get("steady_real_time_factor") is not None:
        lines.append(f"  after the first interval ({m['first_interval_wall_s']:.3g} s, mostly compiling or loading "
                     f"the kernels): wall/sim {m['steady_real_time_factor']:.3g}")
    lines += KINDS[res.kind].screen(s)
    lines.append(f"  files in {res.run_dir}: {', '.join(sorted(set(res.files)))}")
    return "\n".join(lines)


def cmd_plot(args) -> int:
    from .engine.outputs import RUN_FILES
    from .engine.runner import replot

    if (args.run_dir / "results.csv").is_file() and not (args.run_dir / "summary.json").is_file():
        from .engine.sweep import plot_study            # a sweep folder: its sweep figures

        for name in plot_study(args.run_dir):
            print(args.run_dir / name)
        return 0
    if not args.run_dir.is_dir() or not any((args.run_dir / n).is_file() for n in RUN_FILES + ("fields.npz",)):
        raise BadInput(f"{args.run_dir}: not a run directory (expected summary.json, config.yaml, fields.npz)")
    made = [args.run_dir / name for name in replot(args.run_dir)]    # a damaged or incomplete run: exit 2
    if args.vtk:
        from .engine.vtk_export import export_run

        made += export_run(args.run_dir)
    for path in made:          # printed after the work, so a reader that leaves early (| head -1) stops nothing
        print(path)
    return 0


def info_record() -> dict:
    import taichi as ti

    from ._version import __version__
    from .engine import backend

    return {"terratire": __version__, "taichi": ".".join(map(str, ti.__version__)),
            "python": sys.version.split()[0], "backends": ["cpu"] + (["cuda"] if backend.cuda_available() else []),
            "cpu_threads": os.cpu_count(), "gpu_present": backend.cuda_available()}


def cmd_info(args) -> int:
    rec = info_record()
    if args.json:
        print(json.dumps(rec, indent=2))
    else:
        for k, v in rec.items():
            print(f"{k:12s} {v if not isinstance(v, list) else ', '.join(v)}")
    return 0


def cmd_bench(args) -> int:
    from .perf import bench_compaction, bench_rolling, bench_stress, bench_stress_fft, bench_tire, scaling_plot

    cases = ["stress", "fft", "compaction", "tire", "rolling"] if args.case == "all" else [args.case]
    # the FFT and rolling cases are defined in f32 (the speed targets); f64 only if asked alone
    f32_cases = [p for p in args.precision if p == "f32"] or args.precision
    for case in cases:
        if case == "fft":
            bench_stress_fft.main(threads=args.threads, precisions=f32_cases, arch=args.arch, quick=args.quick,
                                  out_dir=args.out)
        elif case == "stress":
            bench_stress.main(threads=args.threads, precisions=args.precision, arch=args.arch, quick=args.quick,
                              out_dir=args.out)
        elif case == "compaction":
            bench_compaction.main(threads=args.threads, precisions=args.precision, arch=args.arch, quick=args.quick,
                                  out_dir=args.out)
        elif case == "tire":
            bench_tire.main(nms=args.nm, precisions=args.precision, steps=5000 if args.quick else 20000,
                            out_dir=args.out, arch=args.arch)
        else:
            bench_rolling.main(threads=args.threads, precisions=f32_cases, arch=args.arch,
                               seconds=0.5 if args.quick else args.seconds, out_dir=args.out, repeats=args.repeats)
    if len(args.threads) > 1:
        scaling_plot.main(args.out)
    return 0


def cmd_calibrate_soil(args) -> int:
    from .engine import backend
    from .engine import soil_calibration as scal
    from .engine.config import load_soil

    if args.iterations < 1:
        raise BadInput(f"--iterations {args.iterations}: expected an integer >= 1")
    finite_positive("--sizes", args.sizes)
    finite_positive("--pressures", args.pressures)
    finite_positive("--max-density", [args.max_density])
    load_soil(args.soil)                # a bad soil file is refused before Taichi starts
    backend.init("cpu", args.threads, "f64")
    res = scal.calibrate_soil(args.soil, fit=args.fit, sizes_m=args.sizes,
                              pressures_pa=args.pressures or scal.FIT_PRESSURES_PA, iterations=args.iterations,
                              max_density_kg_m3=args.max_density)
    scal.write_soil_file(args.out, res["soil"], res["header"], source=args.soil)
    print(scal.format_table(res["before"], res["after"]))
    print(f"{args.fit} fitted in {res['evaluations']} plate runs: largest error {res['max_error'] * 100:.1f} % "
          f"({'within' if res['ok'] else 'NOT within'} 5 %); wrote {args.out}")
    return 0


def check_threads(args) -> None:
    """``--threads`` of every command: integers >= 1 (0 would silently mean all cores)."""
    threads = getattr(args, "threads", None)
    for t in threads if isinstance(threads, list) else [threads]:
        if t is not None and t < 1:
            raise BadInput(f"--threads {t}: expected an integer >= 1 (leave it out to use all cores)")


COMMANDS = {"run": cmd_run, "resume": cmd_resume, "plot": cmd_plot, "info": cmd_info, "bench": cmd_bench,
            "validate": cmd_validate, "calibrate": cmd_calibrate, "calibrate-soil": cmd_calibrate_soil,
            "sweep": cmd_sweep}


def main(argv=None) -> int:
    """Exit codes: 0 success, 1 run failure, 2 bad input, 130 interrupted (SIGINT), 143
    terminated (SIGTERM), 141 stdout closed early (``terratire plot RUN | head -1``)."""
    import signal
    import threading

    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _on_sigterm) if main_thread else None
    try:
        rc = _main(argv)
        sys.stdout.flush()
        return rc
    except BrokenPipeError:                 # the reader went away: no traceback, no second error at exit
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError, io.UnsupportedOperation):
            pass
        return 141
    except KeyboardInterrupt as exc:      # before the command started (imports, argument parsing)
        print("terratire: " + ("terminated (SIGTERM)" if isinstance(exc, Terminated) else "interrupted (SIGINT)"),
              file=sys.stderr)
        return 143 if isinstance(exc, Terminated) else 130
    finally:
        if main_thread:
            signal.signal(signal.SIGTERM, previous)


def _main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:2] == ["calibrate", "soil"]:          # terratire calibrate soil SOIL.yaml ...
        argv = ["calibrate-soil"] + argv[2:]
    args = build_parser().parse_args(argv)
    # Taichi prints a banner on stdout at import; keep stdout for results.
    os.environ.setdefault("TI_LOG_LEVEL", "error")
    if getattr(args, "quick_compile", False):   # ti.init reads it; sweep and study workers inherit it
        os.environ["TI_CFG_OPTIMIZATION"] = "0"
    with contextlib.redirect_stdout(io.StringIO()):
        import taichi  # noqa: F401
    from .engine.backend import BackendError
    from .engine.config import ConfigError

    try:
        check_threads(args)
        return COMMANDS[args.command](args)
    except (ConfigError, BadInput, BackendError) as exc:
        print(f"terratire: error: {one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:      # Ctrl-C, or SIGTERM (Terminated): the run directory says so
        terminated = isinstance(exc, Terminated)
        print(f"terratire: {'terminated (SIGTERM)' if terminated else 'interrupted (SIGINT)'}; a run directory "
              f"made is marked interrupted in its status.json", file=sys.stderr)
        return 143 if terminated else 130
    except RuntimeError as exc:           # a run that failed (diverged, backend fault): exit 1
        print(f"terratire: run failed: {one_line(exc)}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
