"""Wheel-run variants timed against each other in one process, in alternating blocks.

Why: the development VM's speed drifts by up to 2x within minutes (2026-12-23: the same
build of the main job read 0.66 and 1.3 wall/sim on one thread a quarter of an hour apart,
and two threads ran now 3x, now 1.0x faster than one), so two benchmark runs made one
after the other compare the VM's moods, not the variants.  Here every variant is built
once (one WheelRun each, side by side), warmed up (100 intervals: compiles its kernels,
and the rolling settles), and then timed in short blocks, one variant after the other,
round after round, the order rotated each round: a drift lands on all of them alike, and
the ratio of medians holds where the absolute numbers do not.  A 10 % change of the users'
launch was visible this way and invisible in ``bench rolling``.

A variant is a name and ``--set`` overrides of the scenario (the main job by default);
``run.*`` keys are refused, because every variant shares the one backend (CPU, f32,
``--threads``).
Without ``--variant``: ``fast`` (the scenario as shipped), ``plain`` (the same without
the pipelined interval, engine.simulation.WheelRun ``pipeline=False``: each interval's
tire, then its soil), ``exact`` (``stress.update: exact``) and ``no-soil``
(``coupling.terrain: false``: the tire, its contact and the row, no terrain update: the
part of an interval the soil does not cost).  A variant named ``plain`` is always built
without the pipelined interval.  Every variant steps as WheelRun.run does
(WheelRun.pipelined_interval).

    python -m terratire.perf.ab_rolling [--threads 2] [--rounds 12] [--block 48]
        [--variant NAME KEY=VALUE ...] ...

Each block runs ``--block`` intervals of the last phase's drivers (48 by default: a
multiple of the main job's longest band period, 16 intervals, so that every block holds
as many deep-band updates).  Prints, per variant, the fastest block and the median block
(wall/sim; the upper middle one of an even count, a block that was measured) and the
median's ratio to the first variant's; writes perf/results/bench_ab_rolling.json (or
--out).  The runs' health word is not checked: time scenarios that run.
"""
import argparse
import time
from pathlib import Path
from typing import Dict, List, Sequence, Tuple

from .common import positive_int, print_table, rolling_run, sets_run_keys, upper_middle, write_results

SCENARIO = "rolling_ltx"
PLAIN = "plain"            # the variant built without the pipelined interval
DEFAULT_VARIANTS: Tuple[Tuple[str, Tuple[str, ...]], ...] = (
    ("fast", ()),
    (PLAIN, ()),
    ("exact", ("stress.update=exact",)),
    ("no-soil", ("coupling.terrain=false",)),
)
WARMUP = 100


def measure(threads: int, variants: Sequence[Tuple[str, Sequence[str]]], rounds: int, block: int,
            warmup: int = WARMUP, scenario: str = SCENARIO) -> List[Dict]:
    """Per variant: its overrides and the wall/sim of each of its ``rounds`` blocks."""
    from ..engine import backend

    backend.init("cpu", threads, "f32")
    built = []
    for name, overrides in variants:
        run, drivers = rolling_run(scenario, overrides, warmup, pipeline=name != PLAIN)
        built.append((name, list(overrides), run, drivers, []))
    backend.sync()
    for k in range(rounds):
        for _, _, run, drivers, blocks in built[k % len(built):] + built[:k % len(built)]:
            t0 = time.perf_counter()
            for _ in range(block):
                run.pipelined_interval(0, drivers)
            backend.sync()
            blocks.append((time.perf_counter() - t0) / (block * run.steps["terrain_dt"]))
    return [{"variant": name, "overrides": overrides, "wall_per_sim": blocks}
            for name, overrides, _, _, blocks in built]


def summarise(rows: List[Dict]) -> List[Dict]:
    """Each row's fastest and median block (perf.common.upper_middle, as
    bench_rolling.median_rows takes its median round), and its median's ratio to the
    first row's."""
    medians = [upper_middle(r["wall_per_sim"]) for r in rows]
    return [{**r, "fastest": min(r["wall_per_sim"]), "median": m, "ratio_to_first": m / medians[0]}
            for r, m in zip(rows, medians)]


def main(threads=2, rounds=12, block=48, variants=DEFAULT_VARIANTS, out_dir=Path("perf/results")):
    rows = summarise(measure(threads, variants, rounds, block))
    print(f"{SCENARIO}: {threads} thread(s), {rounds} rounds of {block} intervals per variant, alternating")
    print_table(f"{'variant':12s} {'fastest':>8s} {'median':>8s} {'/ first':>8s}  overrides",
                [f"{r['variant']:12s} {r['fastest']:8.3f} {r['median']:8.3f} {r['ratio_to_first']:8.2f}  "
                 f"{' '.join(r['overrides'])}" for r in rows])
    return write_results(out_dir, "ab_rolling", rows, {"scenario": SCENARIO, "precision": "f32", "threads": threads,
                                                      "rounds": rounds, "block": block, "warmup": WARMUP})


def parse_variants(specs) -> Tuple[Tuple[str, Tuple[str, ...]], ...]:
    """``--variant NAME KEY=VALUE ...`` groups, or the default variants without any."""
    if not specs:
        return DEFAULT_VARIANTS
    out = []
    for spec in specs:
        name, *overrides = spec
        if "=" in name:
            raise SystemExit(f"ab_rolling: --variant {name!r}: the first word is the variant's name, then KEY=VALUE")
        bad = [o for o in overrides if "=" not in o]
        if bad:
            raise SystemExit(f"ab_rolling: --variant {name}: {bad[0]!r} is not KEY=VALUE")
        run_keys = [o for o in overrides if sets_run_keys([o])]
        if run_keys:
            raise SystemExit(f"ab_rolling: --variant {name}: {run_keys[0]!r}: run.* keys are not taken "
                             "(every variant shares the one backend: CPU, f32, --threads)")
        out.append((name, tuple(overrides)))
    return tuple(out)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=positive_int, default=12)
    ap.add_argument("--block", type=positive_int, default=48, help="intervals per timed block")
    ap.add_argument("--variant", nargs="+", action="append", metavar="NAME KEY=VALUE",
                    help="a variant: its name, then its --set overrides (repeat the flag for more)")
    ap.add_argument("--out", type=Path, default=Path("perf/results"))
    a = ap.parse_args()
    main(a.threads, a.rounds, a.block, parse_variants(a.variant), a.out)
