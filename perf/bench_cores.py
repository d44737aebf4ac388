"""Whether the CPU's threads run as cores of their own or share one core's arithmetic units.

Why: a second thread's gain on the main job can move from one run to the next for a reason
outside the kernels.  A host may run a VM's vCPUs on separate physical cores or on the
hardware threads (SMT siblings) of one, and switch between the two, while the guest's
``lscpu`` reads one thread per core either way (docs/performance.md, "Two threads that are
sometimes one core", for what the development VM does).  Work that waits on its own results
(a chain of dependent square roots, like the density law's logarithms and divisions or the
tire's recursions) leaves a core's units idle most of the time, so a sibling thread fills
them: 2x either way.  Work that keeps the units busy (independent multiply-adds, like the
stress kernel's vectorised sums over loads) gains 2x on two cores and little on two
siblings.

Each kernel runs 1024 x threads independent elements (taichi 1.7.4 splits a CPU range-for
statically, at least 512 iterations a thread: kernels.spread), so ideal scaling halves its
time per element-step on two threads: ``throughput``: six independent chains of 8-element
multiply-adds per element; ``latency``: one chain of dependent square roots.  Each round
starts the backend anew at each thread count and takes the best of ``--repeats`` launches;
the speed-up is over the same round's one-thread row.  A round near 1.0 for ``throughput``
at two threads while ``latency`` reads 2.0 ran on SMT siblings.

    python -m terratire.perf.bench_cores [--threads 1 2] [--rounds 6] [--repeats 20]

Prints a table and writes perf/results/bench_cores.json (or --out).
"""
# (no "from __future__ import annotations": Taichi reads the kernel's annotations as objects)
import argparse
from pathlib import Path

from .common import best_time, positive_int, print_table, write_results

ELEMENTS_PER_THREAD = 1024
THROUGHPUT_STEPS = 4000        # multiply-add steps per element (x 6 chains x 8 lanes)
LATENCY_STEPS = 4000           # dependent square roots per element


def measure(threads: int, repeats: int):
    """Both kernels on a backend started anew on ``threads`` CPU threads (f32)."""
    from ..engine import backend

    backend.init("cpu", threads, "f32")
    return probe(threads, repeats)


def probe(threads: int, repeats: int, kernels=("throughput", "latency")):
    """The named kernels timed on the CPU backend already started with ``threads`` threads
    (perf.bench_rolling times the throughput kernel after each of its rows this way)."""
    import taichi as ti

    from ..engine import backend

    n = ELEMENTS_PER_THREAD * max(threads, 1)
    out = ti.field(ti.f32, n)

    @ti.kernel
    def throughput(n: ti.i32, steps: ti.i32):
        for e in range(n):
            a0 = ti.Vector([0.001 * e + 0.0001 * lane for lane in ti.static(range(8))])
            a1, a2, a3, a4, a5 = a0 + 0.1, a0 + 0.2, a0 + 0.3, a0 + 0.4, a0 + 0.5
            for _ in range(steps):
                a0 = a0 * 0.9999 + 0.5
                a1 = a1 * 0.9999 + 0.5
                a2 = a2 * 0.9999 + 0.5
                a3 = a3 * 0.9999 + 0.5
                a4 = a4 * 0.9999 + 0.5
                a5 = a5 * 0.9999 + 0.5
            out[e] = (a0 + a1 + a2 + a3 + a4 + a5).sum()

    @ti.kernel
    def latency(n: ti.i32, steps: ti.i32):
        for e in range(n):
            s = 0.001 * e
            for _ in range(steps):
                s = s * 0.999 + ti.sqrt(s + 1.0)
            out[e] = s

    rows = []
    for name, kernel, steps in (("throughput", throughput, THROUGHPUT_STEPS), ("latency", latency, LATENCY_STEPS)):
        if name not in kernels:
            continue
        kernel(n, steps)                               # compile
        backend.sync()
        best = best_time(lambda: kernel(n, steps), repeats=repeats)
        # per element-step: the elements grow with the threads, so ideal scaling halves it on two
        rows.append({"kernel": name, "threads": threads, "elements": n, "steps": steps, "s": best,
                     "ns_per_element_step": best / (n * steps) * 1e9})
    return rows


def speedups(rows):
    """Each row's speed-up over its round's one-thread row of the same kernel."""
    base = {(r["round"], r["kernel"]): r for r in rows if r["threads"] == 1}
    for r in rows:
        b = base.get((r["round"], r["kernel"]))
        r["speedup"] = (b["ns_per_element_step"] / r["ns_per_element_step"]) if b else None
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=positive_int, nargs="+", default=[1, 2])
    ap.add_argument("--rounds", type=positive_int, default=6)
    ap.add_argument("--repeats", type=positive_int, default=20)
    ap.add_argument("--out", default=str(Path(__file__).parent / "results"))
    args = ap.parse_args(argv)
    rows = []
    for k in range(args.rounds):
        for t in args.threads:
            rows += [{"round": k, **r} for r in measure(t, args.repeats)]
    rows = speedups(rows)
    rec = write_results(args.out, "cores", rows, {"rounds": args.rounds, "repeats": args.repeats})
    print_table(f"{'round':>5s} {'kernel':11s} {'threads':>7s} {'ms':>8s} {'ns/step':>8s} {'speed-up':>8s}",
                [f"{r['round']:5d} {r['kernel']:11s} {r['threads']:7d} {r['s'] * 1e3:8.2f} "
                 f"{r['ns_per_element_step']:8.4f} {(r['speedup'] or float('nan')):8.2f}" for r in rows])
    for t in sorted(set(args.threads) - {1}):
        for name in ("throughput", "latency"):
            ups = sorted(r["speedup"] for r in rows if r["threads"] == t and r["kernel"] == name
                         and r["speedup"] is not None)
            if ups:
                print(f"{name} on {t} threads, speed-up by round: {' '.join(f'{u:.2f}' for u in ups)}")
    return rec


if __name__ == "__main__":
    main()
