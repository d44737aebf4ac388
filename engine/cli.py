"""The ``terratire`` command line: a thin face over engine.runner and perf.

Exit codes: 0 success, 1 run failure, 2 bad input (one line on stderr, no traceback).
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import sys
from pathlib import Path

EXAMPLES = {
    "run": """examples:
  terratire run configs/scenarios/plate_load.yaml
  terratire run configs/scenarios/plate_load.yaml --precision f32 --threads 2 --out runs/plate
  terratire run configs/scenarios/plate_load.yaml --set load.peak_pressures_pa=[50e3,100e3] \\
      --set terrain.spacing_m=0.02 --set soil.layers.0.froehlich_nu=4""",
    "plot": """examples:
  terratire plot runs/plate""",
    "info": """examples:
  terratire info
  terratire info --json""",
    "bench": """examples:
  terratire bench stress --threads 1 2 --precision f32 f64
  terratire bench stress --quick --out perf/results""",
}


class BadInput(Exception):
    """Raised for input errors that the CLI reports with exit code 2."""


def _common_run_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--arch", choices=["cpu", "cuda", "auto"], help="compute backend (default: config's run.arch)")
    p.add_argument("--threads", type=int, help="CPU threads (default: all cores)")
    p.add_argument("--precision", choices=["f32", "f64"], help="floating-point precision")
    p.add_argument("--out", type=Path, help="run directory (default runs/<kind>_<timestamp>)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="dotted.key=value",
                   help="override any config key, e.g. --set terrain.spacing_m=0.02 (repeatable)")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary screen")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="terratire",
        description="Taichi-accelerated terrain-and-tire engine for off-road vehicles on soft soil.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Run 'terratire COMMAND --help' for the options and examples of each command.")
    sub = parser.add_subparsers(dest="command", required=True)
    fmt = argparse.RawDescriptionHelpFormatter

    p = sub.add_parser("run", help="run a scenario file and write its run directory",
                       description="Run a scenario (configs/scenarios/*.yaml) and write config.yaml, "
                                   "meta.json, summary.json, timeseries.csv, fields.npz and figures.",
                       epilog=EXAMPLES["run"], formatter_class=fmt)
    p.add_argument("scenario", type=Path, help="scenario YAML file")
    _common_run_flags(p)

    p = sub.add_parser("plot", help="redraw the figures of a run directory",
                       description="Redraw every figure of a finished run from its files.",
                       epilog=EXAMPLES["plot"], formatter_class=fmt)
    p.add_argument("run_dir", type=Path)

    p = sub.add_parser("info", help="versions, backends, threads, GPU",
                       description="Print terratire and Taichi versions, the backends available, "
                                   "CPU threads and whether a CUDA GPU is present.",
                       epilog=EXAMPLES["info"], formatter_class=fmt)
    p.add_argument("--json", action="store_true", help="machine-readable output")

    p = sub.add_parser("bench", help="benchmarks (tables + JSON); see perf/",
                       description="Benchmarks from perf/: print a table and write JSON.",
                       epilog=EXAMPLES["bench"], formatter_class=fmt)
    p.add_argument("case", choices=["stress"], help="which benchmark")
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    p.add_argument("--precision", nargs="+", choices=["f32", "f64"], default=["f32", "f64"])
    p.add_argument("--arch", choices=["cpu", "cuda"], default="cpu")
    p.add_argument("--quick", action="store_true", help="smaller problems and fewer repeats")
    p.add_argument("--out", type=Path, default=Path("perf/results"))
    return parser


def cmd_run(args) -> int:
    from engine.runner import run_scenario

    res = run_scenario(args.scenario, args.overrides, args.out, quiet=args.quiet, arch=args.arch,
                       threads=args.threads, precision=args.precision)
    if not args.quiet:
        print(summary_screen(res))
    return 0


def summary_screen(res) -> str:
    """The one-screen summary printed after a run."""
    s, m = res["summary"], res["meta"]
    lines = [f"terratire {m['scenario']} on {s.get('soil', '?')}: done",
             f"  sim time {m['sim_time_s']:.3g} s, wall {m['wall_time_s']:.3g} s, "
             f"wall/sim {m['real_time_factor']:.3g} ({m['arch']}, {m['threads']} threads, {m['precision']})"]
    if m["scenario"] == "plate_load":
        for pl in s["plates"]:
            lines.append(f"  plate {pl['plate_size_m'] * 1e3:.0f} mm: max sinkage {pl['max_sinkage_m'] * 1e3:.2f} mm, "
                         f"soil energy {pl['soil_energy_j']:.3g} J over {len(pl['cycles'])} cycles")
        fit = s.get("bekker_fit")
        if fit:
            lines.append(f"  Bekker fit: n {fit['n']:.3f}, k_c {fit['k_c'] / 1e3:.4g} kN/m^(n+1), "
                         f"k_phi {fit['k_phi'] / 1e3:.5g} kN/m^(n+2) (R^2 {fit['r2_loglog']:.4f})")
    lines.append(f"  files in {res['run_dir']}: {', '.join(sorted(set(res['files'])))}")
    return "\n".join(lines)


def cmd_plot(args) -> int:
    from engine.runner import replot

    if not (args.run_dir / "summary.json").is_file():
        raise BadInput(f"{args.run_dir}: not a run directory (expected summary.json, config.yaml, fields.npz)")
    for name in replot(args.run_dir):
        print(args.run_dir / name)
    return 0


def info_record() -> dict:
    import taichi as ti

    from engine import __version__, backend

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
    from perf import bench_stress

    bench_stress.main(threads=args.threads, precisions=args.precision, arch=args.arch, quick=args.quick,
                      out_dir=args.out)
    return 0


COMMANDS = {"run": cmd_run, "plot": cmd_plot, "info": cmd_info, "bench": cmd_bench}


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    # Taichi prints a banner on stdout at import; keep stdout for results.
    os.environ.setdefault("TI_LOG_LEVEL", "error")
    with contextlib.redirect_stdout(io.StringIO()):
        import taichi  # noqa: F401
    from engine.backend import BackendError
    from engine.config import ConfigError

    try:
        return COMMANDS[args.command](args)
    except (ConfigError, BadInput, BackendError) as exc:
        print(f"terratire: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("terratire: interrupted", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
