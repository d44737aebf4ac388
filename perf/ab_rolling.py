"""Wheel-run variants timed against each other in one process, in alternating blocks.

Why: the development VM's speed drifts by up to 2x within minutes (2026-12-23: the same
build of the main job read 0.66 and 1.3 wall/sim on one thread a quarter of an hour apart,
and two threads ran now 3x, now 1.0x faster than one), so two benchmark runs made one
after the other compare the VM's moods, not the variants.  Here every variant is built
once (one WheelRun each, side by side), warmed up, and then timed in short blocks, one
variant after the other, round after round: a drift lands on all of them alike, and the
ratio of medians holds where the absolute numbers do not.  A 10 % change of the users'
launch was visible this way and invisible in ``bench rolling``.

A variant is a name and ``--set`` overrides of the scenario (the main job by default).
Without ``--variant``: ``fast`` (the scenario as shipped), ``exact`` (``stress.update:
exact``) and ``no-soil`` (``coupling.terrain: false``: the tire, its contact and the row,
no terrain update: the part of an interval the soil does not cost).

    python -m terratire.perf.ab_rolling [--threads 2] [--rounds 12] [--block 40]
        [--variant NAME KEY=VALUE ...] ...

Each block runs ``--block`` intervals of the last phase's drivers.  Prints, per variant,
the fastest block and the median (wall/sim) and the median's ratio to the first
variant's; writes perf/results/bench_ab_rolling.json (or --out).
"""
import argparse
import time
from pathlib import Path
from typing import Dict, List, Sequence, Tuple

from .common import print_table, write_results

SCENARIO = "rolling_ltx"
DEFAULT_VARIANTS: Tuple[Tuple[str, Tuple[str, ...]], ...] = (
    ("fast", ()),
    ("exact", ("stress.update=exact",)),
    ("no-soil", ("coupling.terrain=false",)),
)


def measure(threads: int, variants: Sequence[Tuple[str, Sequence[str]]], rounds: int, block: int,
            warmup: int = 100, scenario: str = SCENARIO) -> List[Dict]:
    """Per variant: its overrides and the wall/sim of each of its ``rounds`` blocks."""
    from ..engine import backend
    from ..engine.config import load_scenario
    from ..engine.drivers import apply_drivers
    from ..engine.simulation import WheelRun

    backend.init("cpu", threads, "f32")
    built = []
    for name, overrides in variants:
        sc, _ = load_scenario(scenario, ["run.precision=f32"] + list(overrides))
        run = WheelRun(sc)
        drivers = sc.phases[-1].drivers
        run.place(drivers)
        apply_drivers(run.tire, drivers)
        for _ in range(warmup):                 # compiles the kernels; the rolling settles
            run.interval(0, drivers)
        built.append((name, list(overrides), run, drivers, []))
    backend.sync()
    for _ in range(rounds):
        for _, _, run, drivers, blocks in built:
            t0 = time.perf_counter()
            for _ in range(block):
                run.interval(0, drivers)
            backend.sync()
            blocks.append((time.perf_counter() - t0) / (block * run.steps["terrain_dt"]))
    return [{"variant": name, "overrides": overrides, "wall_per_sim": blocks}
            for name, overrides, _, _, blocks in built]


def summarise(rows: List[Dict]) -> List[Dict]:
    """Each row's fastest and median block, and its median's ratio to the first row's."""
    def median(v):
        s = sorted(v)
        n = len(s)
        return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])

    base = median(rows[0]["wall_per_sim"])
    return [{**r, "fastest": min(r["wall_per_sim"]), "median": median(r["wall_per_sim"]),
             "ratio_to_first": median(r["wall_per_sim"]) / base} for r in rows]


def main(threads=2, rounds=12, block=40, variants=DEFAULT_VARIANTS, out_dir=Path("perf/results")):
    rows = summarise(measure(threads, variants, rounds, block))
    print(f"{SCENARIO}: {threads} thread(s), {rounds} rounds of {block} intervals per variant, alternating")
    print_table(f"{'variant':12s} {'fastest':>8s} {'median':>8s} {'/ first':>8s}  overrides",
                [f"{r['variant']:12s} {r['fastest']:8.3f} {r['median']:8.3f} {r['ratio_to_first']:8.2f}  "
                 f"{' '.join(r['overrides'])}" for r in rows])
    return write_results(out_dir, "ab_rolling", rows, {"threads": threads, "rounds": rounds, "block": block})


def parse_variants(specs) -> Tuple[Tuple[str, Tuple[str, ...]], ...]:
    """``--variant NAME KEY=VALUE ...`` groups, or the default variants without any."""
    if not specs:
        return DEFAULT_VARIANTS
    out = []
    for spec in specs:
        name, *overrides = spec
        bad = [o for o in overrides if "=" not in o]
        if bad:
            raise SystemExit(f"ab_rolling: --variant {name}: {bad[0]!r} is not KEY=VALUE")
        out.append((name, tuple(overrides)))
    return tuple(out)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=12)
    ap.add_argument("--block", type=int, default=40, help="intervals per timed block")
    ap.add_argument("--variant", nargs="+", action="append", metavar="NAME KEY=VALUE",
                    help="a variant: its name, then its --set overrides (repeat the flag for more)")
    ap.add_argument("--out", type=Path, default=Path("perf/results"))
    a = ap.parse_args()
    main(a.threads, a.rounds, a.block, parse_variants(a.variant), a.out)
