"""The fixed cost of a launch and of a parallel task on the CPU backend, at each thread count.

Why: a wheel run's interval is one launch of a few parallel tasks (kernels.wheel_interval),
each over a few hundred to a few thousand columns, every 2 ms.  When a second thread does not
speed the main job up (``bench rolling``), the question is whether the tasks' work or their
fixed cost (waking the thread pool and joining it) sets the time.  This measures the fixed
cost apart from any physics: one launch of ``tasks`` top-level parallel loops, each over
``n`` elements of a tiny body (n = 0: empty loops), per launch in microseconds.

``--work W`` gives each element W sines (about 15 ns each) instead: a task of the size of
the main job's (924 elements of 0.3 us: ``--n 924 --work 20``) shows whether a second
thread takes part in it at all.  On the 2-vCPU VM it did not while the OS placed taichi's
woken workers, which queued the second behind the first on one vCPU; with the workers
bound one to each CPU (engine.backend.pin_workers, which backend.init does) the task ran
1.9x faster on two threads (docs/performance.md, "Taichi's workers bound to the CPUs").
``TERRATIRE_PIN_THREADS=0`` measures the unbound case.

    python -m terratire.perf.bench_launch [--threads 1 2] [--tasks 1 4 16] [--n 0 256 4096] [--work 0]

Prints a table and writes perf/results/bench_launch.json (or --out).
"""
# (no "from __future__ import annotations": Taichi reads the kernel's annotations as objects)
import argparse
from pathlib import Path

from .common import best_time, write_results

REPEATS = 2000


def measure(threads: int, tasks_list, n_list, work: int = 0):
    import taichi as ti

    from ..engine import backend

    backend.init("cpu", threads, "f32")
    size = max(max(n_list), 1)
    x = ti.field(ti.f32, size)

    @ti.kernel
    def k_tasks(n: ti.i32, tasks: ti.template(), work: ti.i32):
        for _ in ti.static(range(tasks)):
            for i in range(n):
                v = x[i]
                for _w in range(work):
                    v = ti.sin(v) + 0.1
                x[i] = v * 0.5 + 1.0

    rows = []
    for tasks in tasks_list:
        for n in n_list:
            k_tasks(n, tasks, work)                # compile
            backend.sync()
            repeats = REPEATS if work == 0 else max(20, REPEATS // (1 + work))

            def block(n=n, tasks=tasks, repeats=repeats):
                for _ in range(repeats):
                    k_tasks(n, tasks, work)

            best = best_time(block, repeats=5) / repeats     # best of 5 blocks of launches
            rows.append({"threads": threads, "tasks": tasks, "n": n, "work": work, "us_per_launch": best * 1e6,
                         "us_per_task": best * 1e6 / tasks})
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--tasks", type=int, nargs="+", default=[1, 4, 16])
    ap.add_argument("--n", type=int, nargs="+", default=[0, 256, 4096])
    ap.add_argument("--work", type=int, default=0, help="sines per element (0: a multiply-add)")
    ap.add_argument("--out", default=str(Path(__file__).parent / "results"))
    args = ap.parse_args(argv)
    rows = []
    for t in args.threads:
        rows += measure(t, args.tasks, args.n, args.work)
    print(f"{'threads':>7} {'tasks':>5} {'n':>6} {'work':>5} {'us/launch':>10} {'us/task':>8}")
    for r in rows:
        print(f"{r['threads']:>7} {r['tasks']:>5} {r['n']:>6} {r['work']:>5} {r['us_per_launch']:>10.1f} "
              f"{r['us_per_task']:>8.1f}")
    write_results(args.out, "launch", rows)


if __name__ == "__main__":
    main()
