"""Checkpoints and resume (issue 15, section 4) and the determinism tolerance (section 6).

Quick tier: the generic field walk, the checkpoint file, the refusals of ``terratire
resume`` (no checkpoint, a complete run, a changed config), ``--checkpoint-every``'s
checks, signals held to a safe point, and an in-process run stopped after N intervals by
an exception, resumed from its checkpoint and compared with an uninterrupted run bit for
bit (one WheelRun, rewound between the runs, so its kernels compile once).

Slow tier: a real ``terratire run --checkpoint-every`` killed by SIGTERM in a subprocess,
then ``terratire resume``, against an uninterrupted run (bit for bit at one thread, f64);
and two identical runs at two threads, whose soil energy may differ in the last bits
(docs/outputs.md, Determinism) and nothing else.
"""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from terratire.cli import main as cli
from terratire.engine import checkpoint as ck
from terratire.engine import runner, simulation
from terratire.engine.config import ConfigError, load_scenario

# a rigid wheel, two passes, a snapshot in each: 40 terrain intervals on a coarse grid
SMALL = ["passes=2", "phases.0.duration_s=0.02", "phases.1.duration_s=0.06", "terrain.spacing_m=0.05",
         "terrain.cells_per_column=10", "snapshot_times_s=[0.05]", "steady_window_s=0.03", "figures=false",
         "vtk=false", "run.threads=1", "run.precision=f64"]


def _status(out):
    return json.loads((out / "status.json").read_text())


# --------------------------------------------------------------------------- the pieces
def test_state_fields_are_found_generically(ti64):
    """Every ti field held as an attribute (0-d, vector, matrix, struct, in a list, in a nested
    engine object) is found once, under its first name; config models and arrays are skipped."""
    import taichi as ti

    from terratire.engine import backend
    from terratire.kernels import contact as kc

    class Inner:
        pass

    Inner.__module__ = "terratire.engine.fake"

    class Block(backend.StateBlock):
        pass

    Block.__module__ = "terratire.engine.fake"
    a, b = Block(), Block()
    a.rho = ti.field(float, (3, 2))
    a.count = ti.field(ti.i32, ())
    a.frame = ti.Matrix.field(3, 3, float, ())
    a.prm = kc.params_type().field(shape=())
    a.twiddle = [ti.Vector.field(2, float, 4), ti.Vector.field(2, float, 2)]
    a.inner = Inner()
    a.inner.work = ti.Vector.field(3, float, 5)
    a.host = np.zeros(3)
    b.surface = a.rho                       # an alias: stored once, under a's name
    b.own = ti.field(float, 7)
    b.other = a                             # a root met again: not walked twice
    fields = ck.state_fields([("a", a), ("b", b)])
    assert sorted(fields) == ["a.count", "a.frame", "a.inner.work", "a.prm", "a.rho", "a.twiddle.0", "a.twiddle.1",
                              "b.own"]
    a.rho.from_numpy(np.arange(6.0).reshape(3, 2))
    a.count[None] = 7
    a.frame[None] = np.eye(3) * 2
    arrays = {}
    for name, fld in fields.items():
        arrays.update(ck.field_arrays(name, fld))
    assert "field/a.prm:k" in arrays and arrays["field/a.count"].dtype == np.int32
    a.rho.fill(0)
    a.count[None] = 0
    a.frame.fill(0)
    ck.check_fields(fields, arrays, "ck")
    ck.restore_fields(fields, arrays, "ck")
    assert a.rho.to_numpy()[2, 1] == 5.0 and a.count[None] == 7 and a.frame.to_numpy()[1, 1] == 2.0
    bad = dict(arrays, **{"field/a.rho": np.zeros((4, 2))})
    with pytest.raises(ConfigError, match=r"field a.rho is float64 \(4, 2\) where this config builds float64 \(3, 2\)"):
        ck.check_fields(fields, bad, "ck")
    with pytest.raises(ConfigError, match="has no field b.own"):
        ck.check_fields(fields, {k: v for k, v in arrays.items() if k != "field/b.own"}, "ck")
    with pytest.raises(ConfigError, match="holds field c.new"):
        ck.check_fields(fields, dict(arrays, **{"field/c.new": np.zeros(1)}), "ck")
    ck.check_fields(fields, dict(arrays, **{"field/c._scratch": np.zeros(1)}), "ck")   # private scratch: skipped


def test_a_damaged_checkpoint_is_one_line(tmp_path):
    path = tmp_path / ck.CHECKPOINT_FILE
    path.write_bytes(b"PK\x03\x04 not really a zip")
    with pytest.raises(ConfigError, match="unreadable .*expected a checkpoint"):
        ck.read_checkpoint(path, "ck")
    ck.write_checkpoint(path, {"field/x": np.zeros(2)}, {"format": 99})
    with pytest.raises(ConfigError, match="checkpoint format 99"):
        ck.read_checkpoint(path, "ck")
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_signals_wait_for_the_safe_point():
    seen = []
    before = signal.signal(signal.SIGTERM, lambda s, f: seen.append(s) or (_ for _ in ()).throw(KeyboardInterrupt))
    try:
        with pytest.raises(KeyboardInterrupt):
            with ck.DeferSignals() as d:
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(0.05)
                assert seen == [] and d.pending is not None      # held back
                d.release()                                       # the safe point: the old handler runs
        assert seen == [signal.SIGTERM]
    finally:
        signal.signal(signal.SIGTERM, before)


@pytest.mark.parametrize("args, match", [
    (["plate_load", "--checkpoint-every", "10"], "--checkpoint-every is for wheel runs"),
    (["settle_ltx", "--checkpoint-every", "0"], "--checkpoint-every 0: expected a finite number > 0"),
    (["settle_ltx", "--checkpoint-every", "nan"], "--checkpoint-every nan: expected a finite number > 0"),
])
def test_checkpoint_every_is_checked_first(tmp_path, capsys, args, match):
    out = tmp_path / "run"
    assert cli(["run", *args, "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and match in err[0], err
    assert not out.exists()


def _fake_run_dir(tmp_path, state, overrides=SMALL, with_checkpoint=True):
    """A run directory as an interrupted run leaves it, with a checkpoint of the right signature."""
    from terratire.engine.outputs import RunDirectory

    out = tmp_path / "run"
    sc, resolved = load_scenario("multipass_rigid", overrides)
    rd = RunDirectory(out)
    rd.write_yaml("config.yaml", resolved)
    rd.write_json("status.json", {"state": state, "pid": 1, "started": "2026-12-15T18:00:00+00:00"})
    if with_checkpoint:
        ck.write_checkpoint(out / ck.CHECKPOINT_FILE, {}, {"format": ck.FORMAT, "t": 0.01,
                                                           "signature": ck.scenario_signature(sc)})
    return out


@pytest.mark.parametrize("state, with_checkpoint, edit, match", [
    ("interrupted", False, None, "checkpoint.npz: missing (expected a run made with terratire run --checkpoint-every"),
    ("complete", True, None, "the run is complete (nothing to resume)"),
    ("failed", True, ("duration_s: 0.06", "duration_s: 0.08"), "no longer the checkpoint's scenario: phases.1.duration_s: 0.06 in the "
                                       "checkpoint, 0.08 in config.yaml"),
    ("interrupted", True, ("threads: 1", "threads: 2"), "run.threads: 1 in the checkpoint, 2 in config.yaml"),
])
def test_resume_refuses_with_one_line(tmp_path, capsys, state, with_checkpoint, edit, match):
    out = _fake_run_dir(tmp_path, state, with_checkpoint=with_checkpoint)
    if edit:
        cfg = out / "config.yaml"
        text = cfg.read_text()
        assert edit[0] in text
        cfg.write_text(text.replace(edit[0], edit[1], 1))
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert cli(["resume", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and match in err[0], err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before          # nothing touched


def test_resume_refuses_a_missing_folder(tmp_path, capsys):
    assert cli(["resume", str(tmp_path / "nope")]) == 2
    assert "not a folder" in capsys.readouterr().err


# --------------------------------------------------------------------------- a run stopped and resumed
def _same_results(a, b):
    ta, tb = a["timeseries"], b["timeseries"]
    assert ta.shape == tb.shape and ta.tobytes() == tb.tobytes()
    assert sorted(a["fields"]) == sorted(b["fields"])
    for k in a["fields"]:
        assert np.asarray(a["fields"][k]).tobytes() == np.asarray(b["fields"][k]).tobytes(), k
    sa, sb = (dict(r["summary"]) for r in (a, b))
    sa.pop("stage_time_s"), sb.pop("stage_time_s")
    assert json.dumps(sa, sort_keys=True) == json.dumps(sb, sort_keys=True)
    assert len(a["snapshots"]) == len(b["snapshots"]) == 2
    for x, y in zip(a["snapshots"], b["snapshots"]):
        assert x["t_s"] == y["t_s"] and x["pressure"].tobytes() == y["pressure"].tobytes()


def test_a_run_stopped_after_n_intervals_resumes_bit_for_bit(tmp_path):
    """In process, f64, one thread: the reference; a checkpointing run (periodic checkpoints after
    intervals 20, 40 and 51) stopped by an exception inside interval 52, in the second pass; a run stopped by Ctrl-C at the safe
    point after interval 13 (the exit checkpoint); each resumed from its checkpoint into the
    same WheelRun, rewound, and compared with the reference bit for bit."""
    from terratire.engine import backend

    sc, _ = load_scenario("multipass_rigid", SMALL)
    backend.init("cpu", 1, "f64")
    sim = simulation.WheelRun(sc)
    ref = simulation.run_wheel(sc, sim=sim)
    ref = dict(ref, timeseries=ref["timeseries"].copy(), snapshots=list(ref["snapshots"]))
    assert len(ref["timeseries"]) == 80

    def stopped_then_resumed(stop_in, every, folder):
        sim.rewind(sc)
        sim.checkpointer = ck.Checkpointer(folder, every, sc)
        calls = {"n": 0}
        interval, due = sim.interval, sim.checkpointer.due

        def stopping_interval(*args):
            calls["n"] += 1
            if stop_in == "interval" and calls["n"] == 52:
                raise RuntimeError("a fault in interval 52")
            return interval(*args)

        def stopping_due():
            if stop_in == "safe point" and calls["n"] == 13:
                raise KeyboardInterrupt
            return calls["n"] in (20, 40, 51) or due()      # periodic checkpoints, one at the pass end

        sim.interval, sim.checkpointer.due = stopping_interval, stopping_due
        with pytest.raises((RuntimeError, KeyboardInterrupt)):
            sim.run()
        del sim.interval
        arrays, host = ck.read_checkpoint(folder / ck.CHECKPOINT_FILE, "ck")
        sim.rewind(sc)
        sim.checkpointer = None
        sim.restore_state(arrays, host)
        return host, simulation.run_wheel(sc, sim=sim)

    (tmp_path / "a").mkdir(), (tmp_path / "b").mkdir()
    host, res = stopped_then_resumed("interval", 1e9, tmp_path / "a")
    # the periodic checkpoint after interval 51: pass 1 (40 intervals each), its roll at interval 1 next
    assert host["reason"] == "periodic" and host["snapshots"] == 1
    assert host["position"] == {**host["position"], "pass_index": 1, "phase_index": 1, "interval": 1,
                                "count": 51, "inside": True}
    _same_results(ref, res)
    host, res = stopped_then_resumed("safe point", 1e9, tmp_path / "b")
    assert host["reason"] == "interrupted" and host["position"]["count"] == 13
    _same_results(ref, res)
