"""The fast soil update's launch plans and reused objects give the same soil bit for bit.

The users' fused launch, the staged profile's band-by-band launches and the two-launch
interval (--quick-compile's) against each other, and a wheel run on a reused Terrain and
Tire against a new one.  A file of their own, apart from tests/test_fast_update.py: they
are the suite's two longest tests (3 and 2.5 min in a CI dry run), and pytest-xdist runs a
file in one process (--dist loadfile), so in one file with the contract tests they made
one worker's 9 minutes the suite's critical path.
"""
import numpy as np
import pytest

from terratire.engine import reference as ref
from terratire.engine.contact import contact_parameters


@pytest.mark.slow
def test_fused_columns_equal_the_bands_launched_apart(ti32):
    """The users' fast update does every due band's stress and compaction and the surface in
    one parallel task over columns (kernels.terrain_update.func_fast_columns), inside one
    launch per interval with the tire and the row (kernels.wheel_interval); the staged
    profile launches the tire, the loads and the same per-column work band by band
    apart, stress before compaction; the two-launch interval (--quick-compile's) launches
    the tire apart from the terrain and the row.  A column depends only on itself, so all
    three give the same soil bit for bit (main job's grid and bands, shortened; one thread,
    so that the running totals add up in one order).  One WheelRun, rewound between the
    plans (bit for bit a new run's start, tests/test_study.py), so that the kernels the
    three plans share (set-up, tire, contact) compile once."""
    from terratire.engine import backend
    from terratire.engine.config import load_scenario
    from terratire.engine.drivers import apply_drivers
    from terratire.engine.simulation import WheelRun

    backend.init("cpu", 1, "f32")
    sc, _ = load_scenario("rolling_ltx", ["tire.masses_per_plane=24", "terrain.length_m=2.0",
                                          "phases.0.duration_s=0.05", "phases.1.duration_s=0.15"])
    out = []
    run = WheelRun(sc)
    assert len(run.terrain.bands) >= 4 and any(b.c > 1 for b in run.terrain.bands)
    for staged, launch in ((False, "one"), (True, "one"), (False, "two")):
        run.rewind(sc)
        run.time_stages, run.launch = staged, launch
        run.place(sc.phases[0].drivers)
        for ph in sc.phases:
            apply_drivers(run.tire, ph.drivers)
            for _ in range(int(round(ph.duration_s / run.steps["terrain_dt"]))):
                run.interval(0, ph.drivers)
        rho_p_unflushed = run.terrain.rho_p.to_numpy()
        out.append((run.terrain.fields(), run.terrain.totals_host()))
    (fused, t_fused), (staged, t_staged), (two, t_two) = out
    for key in ("density", "sigma_z_max", "energy", "energy_plastic", "power", "surface_height", "cell_depth",
                "displaced", "berm", "displacement_work"):
        assert np.array_equal(fused[key], staged[key]), key
        assert np.array_equal(fused[key], two[key]), key
    assert fused["displaced"].max() > 0.0
    assert np.abs(fused["density_change"]).max() > 0.0
    assert t_fused["energy_j"] == t_staged["energy_j"] == t_two["energy_j"]
    # The fields are read between the deep bands' updates: Terrain.flush brings the bands
    # up to date, and their settlement lowers the displaced soil.  Every pressed column's
    # displaced soil is still the one-soil rule of its settlement (it was 80 um too deep
    # when the flush left the flow out; f32 round-off is 6e-8 m).
    f = run.fields()
    assert np.any(f["rho_plastic"] != rho_p_unflushed)
    law = contact_parameters(sc.soil, sc.contact, sc.tire, sc.terrain)
    z_u = np.maximum(0.0, f["berm"] - f["bekker_lowest"])
    settlement = np.sum(f["grid_spacing"][2] - f["mass_per_area"] / f["rho_plastic"], axis=-1)
    want = ref.displaced_depth(z_u, settlement, law["k"], law["n"], law["k0"], law["a_u"], bool(law["plastic"]))
    pressed = z_u > 0.0
    assert pressed.sum() > 100 and want[pressed].max() > 0.001
    np.testing.assert_allclose(f["displaced"][pressed], want[pressed], rtol=0.0, atol=1e-6)


@pytest.mark.slow
def test_a_wheel_run_on_a_reused_terrain_and_tire_is_a_new_runs_bit_for_bit(ti32, assert_same_state):
    """A WheelRun built after an earlier one of the same scenario was dropped takes its
    Terrain and Tire (engine.backend.taken_or_new) with the fast update's bands, the one-soil
    flow and the berms as the earlier run left them; renewed, they give the earlier run's
    soil, forces and contact memory bit for bit (shortened main job, one soil; one thread,
    so that the running totals add up in one order)."""
    import gc

    from terratire.engine import backend
    from terratire.engine.checkpoint import state_fields
    from terratire.engine.config import load_scenario
    from terratire.engine.drivers import apply_drivers
    from terratire.engine.simulation import WheelRun

    backend.init("cpu", 1, "f32")
    sc, _ = load_scenario("rolling_ltx", ["tire.masses_per_plane=24", "terrain.length_m=2.0",
                                          "phases.0.duration_s=0.05", "phases.1.duration_s=0.15"])

    def run_once():
        run = WheelRun(sc)
        run.place(sc.phases[0].drivers)
        for ph in sc.phases:
            apply_drivers(run.tire, ph.drivers)
            for _ in range(int(round(ph.duration_s / run.steps["terrain_dt"]))):
                run.interval(0, ph.drivers)
        fields = run.fields()
        ids = (id(run.terrain), id(run.tire))
        state = {name: f.to_numpy() for name, f in state_fields([("terrain", run.terrain), ("tire", run.tire),
                                                                 ("contact", run.contact)]).items()}
        return ids, fields, state

    ids_a, fields_a, state_a = run_once()
    gc.collect()
    ids_b, fields_b, state_b = run_once()
    assert ids_b == ids_a                                  # the same Terrain and Tire, renewed
    assert fields_a["displaced"].max() > 0.0 and fields_a["berm"].max() > 0.0
    for key, value in fields_a.items():
        assert np.array_equal(fields_b[key], value), key
    assert_same_state(state_a, state_b)
