"""The pipelined interval (engine.simulation.WheelRun.pipelined_interval,
kernels.wheel_interval.kernel_wheel_interval_pipelined): interval n's soil and row in one
launch beside interval n + 1's tire.

What it may change, and what not: the tire of n + 1 reads the berms as interval n - 1 left
them; everything else (the flow of n reads a copy of the contact memory taken before the
tire moved on, the row's tire half is taken before the tire moves on) is the plain
interval's.  On the shortened main job the tire never bears on a berm made in the interval
before, so the soil, the rows and the totals must come out as the plain run's, bit for bit.
"""
import numpy as np
import pytest

from conftest import SHORT_MAIN_JOB
from terratire.kernels.diagnostics import WHEEL_COLUMNS

FIELDS = ("density", "sigma_z_max", "energy", "energy_plastic", "power", "surface_height", "cell_depth",
          "displaced", "berm", "displacement_work")


def _pipelined_run(sc):
    """A WheelRun of ``sc`` in one launch an interval (the suite compiles two, as
    --quick-compile does, where a run is not pipelined) run through WheelRun.run."""
    from terratire.engine.simulation import WheelRun

    run = WheelRun(sc, launch="one", pipeline=True)
    res = run.run()
    return run, res


@pytest.mark.slow
def test_the_pipelined_run_gives_the_plain_intervals_soil_rows_and_totals(ti32, run_short_main_job):
    """WheelRun.run, pipelined, against the same scenario interval by interval through the
    plain WheelRun.interval (tire, then soil and row, in one launch): every field, the
    totals and every row of the time series bit for bit (one thread, f32; the moments to
    their last bits)."""
    from terratire.engine.config import load_scenario

    sc, _ = load_scenario("rolling_ltx", SHORT_MAIN_JOB)
    piped, res = _pipelined_run(sc)
    assert piped.pipelined and piped._pending_t is None          # the last phase drained
    assert not piped.tire_after_soil                             # no node came near a fresh berm
    plain = run_short_main_job(launch="one")                    # the plain launch, tire then soil
    assert len(plain.recorder.table()) == len(res["timeseries"]) == 100
    A, B = plain.recorder.table(), res["timeseries"]
    # the moments about the axle, summed over the nodes in the row's tire half, which the
    # compiler contracts into multiply-adds differently in its own task: to the last bits
    moments = [WHEEL_COLUMNS.index(c) for c in ("mx_nm", "my_nm", "mz_nm")]
    rest = [c for c in range(len(WHEEL_COLUMNS)) if c not in moments]
    assert np.array_equal(A[:, rest], B[:, rest])
    np.testing.assert_allclose(B[:, moments], A[:, moments], rtol=0.0, atol=1e-6 * np.abs(A[:, moments]).max())
    a, b = plain.terrain.fields(), piped.terrain.fields()
    for key in FIELDS:
        assert np.array_equal(a[key], b[key]), key
    assert a["displaced"].max() > 0.0 and np.abs(a["density_change"]).max() > 0.0
    assert plain.terrain.totals_host() == piped.terrain.totals_host()
    assert np.array_equal(plain.contact.lowest.to_numpy(), piped.contact.lowest.to_numpy())
    # the first (compiling) part of the run is the tire's first interval and the first
    # pipelined launch: two intervals
    assert res["first_interval"][1] == pytest.approx(2 * piped.steps["terrain_dt"])


@pytest.mark.slow
def test_the_pipelined_run_on_two_threads_is_the_one_threads_bit_for_bit():
    """Worker 0 runs the tire's sub-steps while the others take rows of columns through an
    atomic counter, and the rows' work is summed in row order afterwards: which worker did
    which row changes nothing, in the fields or in the totals."""
    from terratire.engine import backend
    from terratire.engine.config import load_scenario

    out = []
    for threads in (1, 2):
        backend.init("cpu", threads, "f32")
        sc, _ = load_scenario("rolling_ltx", SHORT_MAIN_JOB)
        run, res = _pipelined_run(sc)
        assert run.pipelined
        out.append((run.terrain.fields(), run.terrain.totals_host(), res["timeseries"]))
    (one, t_one, ts_one), (two, t_two, ts_two) = out
    for key in FIELDS:
        assert np.array_equal(one[key], two[key]), key
    assert t_one == t_two
    assert np.array_equal(ts_one, ts_two)


@pytest.mark.parametrize("overrides, pipeline, expected", [
    ([], True, True),                                            # Bekker, one soil: on the berms
    (["coupling.surface=separate"], True, False),                # the row's rut: the contact memory
    ([], False, False),                                          # asked not to
    (["stress.update=exact"], True, False),                      # the exact update: several tasks
    (["contact.normal_law=penalty"], True, False),               # one soil, on the grid's surface
])
def test_the_pipelined_interval_only_where_the_tire_reads_nothing_the_columns_write(ti32, overrides, pipeline,
                                                                                    expected):
    """The tire of n + 1 runs beside the columns of n: only where it reads nothing the
    column task writes (the penalty law on one soil presses into the grid's surface) and
    the row of n nothing the tire of n + 1 writes (on the contact's own surface the row's
    rut is the contact memory), and only for the fast update in one launch."""
    from terratire.engine.config import load_scenario
    from terratire.engine.simulation import WheelRun

    sc, _ = load_scenario("rolling_ltx", SHORT_MAIN_JOB + overrides)
    assert WheelRun(sc, pipeline=pipeline, launch="one").pipelined is expected
    assert not WheelRun(sc, pipeline=pipeline, launch="two").pipelined      # --quick-compile's two launches


@pytest.mark.slow
def test_a_pipelined_run_stopped_with_an_interval_pending_resumes_bit_for_bit(ti32, tmp_path):
    """A checkpoint at a safe point holds a pending interval (the tire one interval ahead of
    the soil and the rows: WheelRun._pending_t, a host cache the checkpoint keeps): a run
    with a periodic checkpoint after interval 30 of the rolling phase, stopped by a fault in
    interval 37, resumed from that checkpoint into the same WheelRun (rewound), gives the
    uninterrupted run's time series and soil bit for bit."""
    from terratire.engine import checkpoint as ck
    from terratire.engine import simulation
    from terratire.engine.config import load_scenario

    sc, _ = load_scenario("rolling_ltx", SHORT_MAIN_JOB)
    sim = simulation.WheelRun(sc, launch="one", pipeline=True)
    assert sim.pipelined
    ref = simulation.run_wheel(sc, sim=sim)
    ref_ts, ref_fields = ref["timeseries"].copy(), sim.terrain.fields()
    sim.rewind(sc)
    sim.checkpointer = ck.Checkpointer(tmp_path, 1e9, sc)
    calls = {"n": 0}
    step = sim.pipelined_interval

    def stopping_interval(*args):
        calls["n"] += 1
        if calls["n"] == 37:
            raise RuntimeError("a fault in interval 37")
        return step(*args)

    sim.pipelined_interval = stopping_interval
    sim.checkpointer.due = lambda: calls["n"] == 30
    with pytest.raises(RuntimeError):
        sim.run()
    del sim.pipelined_interval
    arrays, host = ck.read_checkpoint(tmp_path / ck.CHECKPOINT_FILE, "ck")
    assert host["caches"]["run._pending_t"] is not None          # the checkpoint holds a pending interval
    sim.rewind(sc)
    sim.checkpointer = None
    sim.restore_state(arrays, host)
    res = simulation.run_wheel(sc, sim=sim)
    assert np.array_equal(ref_ts, res["timeseries"])
    fields = sim.terrain.fields()
    for key in FIELDS:
        assert np.array_equal(ref_fields[key], fields[key]), key
