"""A wheel run's checkpoint (engine.checkpoint): its size, the time to write it and to resume from it.

The main job (configs/scenarios/rolling_ltx.yaml, its own precision f32, 2 threads by
default) runs ``--intervals`` terrain intervals in WheelRun.run (the second half timed:
the steady interval), which stops at a safe point and writes its exit checkpoint (the
first write of a run: every field's first copy to the host).  Then it writes the
checkpoint ``--repeats`` times into a temporary run directory as
``terratire run --checkpoint-every`` does (the fields read from the device, the npz written
to a temporary file, flushed to disk with fsync and renamed), reads it back and restores it
into a new WheelRun.  Rows: the checkpoint's bytes (total, the fields, the recorder,
the largest fields), the best and median write time, the read + restore time, and the
overhead of a checkpoint every 60 s of wall time against the run's steady interval rate.

    python -m terratire.perf.bench_checkpoint [--scenario rolling_ltx] [--threads 2]
                                              [--precision f32] [--intervals 50] [--repeats 5]
                                              [--out perf/results]
"""
from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from .common import print_table, write_results


class _Stop(Exception):
    pass


def measure(scenario: str, threads, precision, intervals: int, repeats: int) -> dict:
    from ..engine import backend, checkpoint as ck
    from ..engine.config import load_scenario, scenario_path
    from ..engine.simulation import WheelRun

    source = str(scenario_path(scenario))
    overrides = [f"run.threads={threads}"] if threads else []
    if precision:
        overrides.append(f"run.precision={precision}")
    sc, _ = load_scenario(source, overrides)
    info = backend.init(sc.run.arch, sc.run.threads, sc.run.precision)
    with tempfile.TemporaryDirectory(prefix="bench_checkpoint_") as tmp:
        sim = WheelRun(sc, source, quiet=True)
        sim.checkpointer = ckp = ck.Checkpointer(Path(tmp), 1e9, sc)
        count = {"n": 0}
        due, write = ckp.due, ckp.write
        warm = max(2, intervals // 2)
        first_write = []

        def timed_write(*a, **k):    # the first write copies every field for the first time
            t1 = time.perf_counter()
            done = write(*a, **k)
            first_write.append(time.perf_counter() - t1)
            return done

        ckp.write = timed_write

        def stop_after():             # WheelRun.run calls it at every safe point
            count["n"] += 1
            if count["n"] == warm:    # the first intervals compile (and read the error word)
                stop_after.t0 = time.perf_counter()
            if count["n"] > intervals:
                raise _Stop
            return due()

        ckp.due = stop_after
        t0 = time.perf_counter()
        try:
            sim.run()                 # a _Stop at a safe point also writes the exit checkpoint
        except _Stop:
            pass
        backend.sync()
        ckp.write = write
        steady_interval_s = (time.perf_counter() - stop_after.t0) / (intervals + 1 - warm)
        first_s = time.perf_counter() - t0
        times = []
        for _ in range(repeats):
            t1 = time.perf_counter()
            ckp.write(sim)
            times.append(time.perf_counter() - t1)
        path = ckp.path
        size = path.stat().st_size
        t1 = time.perf_counter()
        arrays, host = ck.read_checkpoint(path, "bench")
        read_s = time.perf_counter() - t1
        fields = {k: v.nbytes for k, v in arrays.items() if k.startswith(ck.FIELD)}
        largest = sorted(fields.items(), key=lambda kv: -kv[1])[:5]
        other = WheelRun(sc, source, quiet=True)
        t1 = time.perf_counter()
        other.restore_state(arrays, host)
        backend.sync()
        restore_s = time.perf_counter() - t1
        def device(run):
            out = {}
            for name, fld in run.state_fields().items():
                out.update(ck.field_arrays(name, fld))
            return out

        before, after = device(sim), device(other)
        same = all(before[k].tobytes() == after[k].tobytes() for k in after)
    return {"scenario": Path(source).stem, "arch": info.arch, "threads": info.threads, "precision": info.precision,
            "grid": list(sc.terrain.shape), "stress_method": sim.terrain.stress_method,
            "intervals_run": intervals, "first_intervals_wall_s": first_s, "steady_interval_s": steady_interval_s,
            "checkpoint_bytes": size, "field_bytes": int(sum(fields.values())), "fields": len(fields),
            "recorder_rows_bytes": int(arrays[ck.ROWS].nbytes), "largest_fields": largest,
            "first_write_s": first_write[0] if first_write else None, "write_s_best": min(times),
            "write_s_median": statistics.median(times), "write_s_all": times,
            "read_s": read_s, "restore_s": restore_s, "restored_equal": bool(same),
            "overhead_every_60s": statistics.median(times) / 60.0}


def main(scenario: str = "rolling_ltx", threads=2, precision=None, intervals: int = 50, repeats: int = 5,
         out_dir=Path("perf/results")) -> dict:
    row = measure(scenario, threads, precision, intervals, repeats)
    mib = 1024 * 1024
    lines = [f"{row['scenario']:12s} {row['arch']:4s} {row['threads']!s:>3s} {row['precision']:4s} "
             f"{'x'.join(map(str, row['grid'])):>10s} {row['checkpoint_bytes'] / mib:9.1f} "
             f"{row['write_s_best'] * 1e3:9.0f} {row['write_s_median'] * 1e3:9.0f} "
             f"{(row['read_s'] + row['restore_s']) * 1e3:9.0f} {row['steady_interval_s'] * 1e3:9.2f} "
             f"{row['overhead_every_60s'] * 100:8.3f}"]
    print_table(f"{'scenario':12s} {'arch':4s} {'thr':>3s} {'prec':4s} {'grid':>10s} {'size MiB':>9s} "
                f"{'write ms':>9s} {'median':>9s} {'resume ms':>9s} {'interval':>9s} {'% at 60s':>8s}", lines)
    print(f"the run's first checkpoint: {row['first_write_s']:.2f} s (its first copy of every field); "
          f"read {row['read_s']:.2f} s, restore {row['restore_s']:.2f} s")
    print("largest fields: " + ", ".join(f"{k[len('field/'):]} {v / mib:.1f} MiB" for k, v in row["largest_fields"]))
    write_results(out_dir, "checkpoint", [row])
    return row


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default="rolling_ltx")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--precision", choices=["f32", "f64"], help="default: the scenario's own")
    ap.add_argument("--intervals", type=int, default=50)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", type=Path, default=Path("perf/results"))
    a = ap.parse_args()
    main(a.scenario, a.threads, a.precision, a.intervals, a.repeats, a.out)
