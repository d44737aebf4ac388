"""Thread-scaling figure from the benchmarks' JSON: speedup and parallel efficiency against
threads, with the ideal line, for every case that was run with more than one thread count:
the stress and compaction kernels beside the rolling runs (the main job, its exact update,
the fast preset, the SCM case) of bench rolling.

    python -m terratire.perf.scaling_plot [--results perf/results]      # writes perf/results/scaling.png
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path


def series(results: Path):
    """(label, [(threads, rate)]) per benchmark case found in results/bench_*.json."""
    out = []
    f = results / "bench_stress.json"
    if f.is_file():
        rows = json.loads(f.read_text())["rows"]
        strong = [r for r in rows if r.get("scaling", "strong") == "strong"]
        for grid in sorted({r["grid"] for r in strong}):
            for prec in sorted({r["precision"] for r in strong}):
                pts = sorted((r["threads"], r["pairs_per_s"]) for r in strong
                             if r["grid"] == grid and r["precision"] == prec and r["nu"] == 4.0)
                out.append((f"stress {grid} {prec} nu 4 (strong)", pts))
        for prec in sorted({r["precision"] for r in rows if r.get("scaling") == "weak"}):
            pts = sorted((r["threads"], r["pairs_per_s"]) for r in rows
                         if r.get("scaling") == "weak" and r["precision"] == prec)
            out.append((f"stress 80 x 40 th x 20 {prec} nu 4 (weak)", pts))
    f = results / "bench_compaction.json"
    if f.is_file():
        rows = json.loads(f.read_text())["rows"]
        keys = {(r["scaling"], r["grid"] if r["scaling"] == "strong" else "", r["precision"]) for r in rows}
        for key in sorted(keys):
            pts = sorted((r["threads"], r["cells_per_s"]) for r in rows
                         if (r["scaling"], r["grid"] if r["scaling"] == "strong" else "", r["precision"]) == key)
            out.append((f"compaction {key[1] or '100 x 100 th x 20'} {key[2]} ({key[0]})", pts))
    f = results / "bench_rolling.json"
    if f.is_file():
        rows = json.loads(f.read_text())["rows"]
        names = {"reference": "main job (rolling_ltx)", "exact": "main job, exact update",
                 "fast": "fast preset (rolling_ltx_fast)", "scm": "SCM case (no subsoil)"}
        for case, prec in sorted({(r.get("case", "reference"), r["precision"]) for r in rows}):
            pts = sorted((r["threads"], 1.0 / r["wall_per_sim"]) for r in rows
                         if r["precision"] == prec and r.get("case", "reference") == case)
            update = next((r.get("update") for r in rows if r.get("case", "reference") == case), None)
            out.append((f"{names.get(case, case)}{', ' + update if update else ''} {prec}", pts))
    return [(label, pts) for label, pts in out if len(pts) > 1]


def main(results=Path("perf/results")):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    results = Path(results)
    data = series(results)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for a in ax:                      # up to 20 series: no colour repeats
        a.set_prop_cycle(color=plt.cm.tab20.colors)
    top = 2
    for label, pts in data:
        t0, r0 = pts[0]
        th = [t for t, _ in pts]
        speed = [r / r0 for _, r in pts]
        ax[0].plot(th, speed, "o-", label=label)
        ax[1].plot(th, [s / (t / t0) for s, t in zip(speed, th)], "o-", label=label)
        top = max(top, max(th))
    ax[0].plot([1, top], [1, top], "k--", lw=1, label="ideal")
    ax[1].axhline(1.0, color="k", ls="--", lw=1)
    ax[1].axhline(0.85, color="0.6", ls=":", lw=1, label="85 % target")
    ax[0].set_ylabel("speedup over 1 thread")
    ax[1].set_ylabel("parallel efficiency")
    ax[1].set_ylim(0, 1.2)
    for a in ax:
        a.set_xlabel("threads")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    ax[0].set_title("terratire thread scaling (strong unless marked)")
    path = results / "scaling.png"
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", type=Path, default=Path("perf/results"))
    main(ap.parse_args().results)
