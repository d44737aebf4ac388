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
def test_a_wheel_run_on_a_reused_terrain_and_tire_is_a_new_runs_bit_for_bit(ti32, assert_same_state,
                                                                            run_short_main_job):
    """A WheelRun built after an earlier one of the same scenario was dropped takes its
    Terrain and Tire (engine.backend.taken_or_new) with the fast update's bands, the one-soil
    flow and the berms as the earlier run left them; renewed, they give the earlier run's
    soil, forces and contact memory bit for bit (shortened main job, one soil; one thread,
    so that the running totals add up in one order)."""
    import gc

    from terratire.engine import backend
    from terratire.engine.checkpoint import state_fields

    backend.init("cpu", 1, "f32")

    def run_once():
        run = run_short_main_job()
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


@pytest.mark.slow
def test_the_coarse_bands_nodes_are_the_point_load_sums_over_their_region(ti32, run_short_main_job):
    """After a flush (every band due at once: both coarse bands of the main job's layout
    share the one node task, kernels.terrain_update.func_fast_coarse_stress), each coarse
    band's nodes around its stress region hold sigma z^2 of its held point loads, written
    out in float64 NumPy (Froehlich with the horizontal terms of func_sum_loads, the cap),
    zero beyond the reach of their deepest level plus the node margin (on this short grid
    the regions reach its ends, so every node is summed)."""
    import math

    from terratire.engine import backend

    backend.init("cpu", 1, "f32")
    t = run_short_main_job().terrain
    t.flush()
    coarse = [b for b in t.bands if b.c > 1]
    assert len(coarse) >= 2
    ox, oy = t.origin
    for b in coarse:
        u = b.sregion[None]
        assert u[1] > u[0] and u[3] > u[2], "the flush updates every band"
        n = b.count[None]
        xy = b.xy.to_numpy()[:n].astype(np.float64)
        f = b.force.to_numpy()[:n].astype(np.float64)
        bb = np.array(b.bbox[None], dtype=np.float64)
        cap = float(b.cap[None])
        nu, _, cut = b.runs[-1][:3]            # a coarse band's cells share one nu (its last run writes)
        z = b.z_first + b.h_level * np.arange(b.n_levels)
        ic = np.arange(u[0] // b.c, (u[1] + b.c - 1) // b.c + 1)
        jc = np.arange(u[2] // b.c, (u[3] + b.c - 1) // b.c + 1)
        x = ox + (b.c * ic + 0.5) * t.dx
        y = oy + (b.c * jc + 0.5) * t.dx
        dx = x[:, None, None, None] - xy[None, None, None, :, 0]
        dy = y[None, :, None, None] - xy[None, None, None, :, 1]
        zz = z[None, None, :, None]
        r2 = dx * dx + dy * dy + zz * zz
        p = (zz * zz / r2) ** (0.5 * nu) / r2
        s = (-nu / (2 * math.pi)) * (p * f[:, 2]).sum(-1) + \
            (nu * (nu - 2.0) / (2 * math.pi)) * (p * (f[:, 0] * dx + f[:, 1] * dy)).sum(-1) / z
        if cap > 0.0:
            s = np.minimum(s, cap)
        off = np.hypot(np.maximum(0.0, np.maximum(bb[0] - x, x - bb[1]))[:, None],
                       np.maximum(0.0, np.maximum(bb[2] - y, y - bb[3]))[None, :])
        near = off <= cut * z[0] + 1.5 * b.c * t.dx          # every lane block summed
        far = off > cut * z[-1] + 1.5 * b.c * t.dx           # no lane block summed
        got = b.coarse.to_numpy()[ic[0]:ic[-1] + 1, jc[0]:jc[-1] + 1, :].astype(np.float64)
        want = s * z * z
        assert near.sum() > 10
        scale = np.abs(want[near]).max()
        np.testing.assert_allclose(got[near], want[near], rtol=0.0, atol=1e-5 * scale)
        assert np.all(got[far] == 0.0)
