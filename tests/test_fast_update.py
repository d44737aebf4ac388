"""The fast soil update (``stress.update: fast``) against the exact one on the same inputs.

The accuracy contract (issue 14; perf.bench_rolling.CONTRACT, docs/performance.md "Fast
soil update"): on a shortened reference case (the main job with 48 masses per plane, its
settling and 1 s of rolling) drawbar pull, torque, sinkage and rut within 1 %, the soil's
total energy within 2 %, and per cell density_change, sigma_z_max and energy within 2 % of
each field's largest value; the same on another shipped wheel scenario.  Mass per column
is exact (h = m / rho in both modes), and energy and power stay per cell.
"""
import numpy as np
import pytest

from terratire.engine import terrain as tt
from terratire.perf.bench_rolling import CONTRACT, contract_errors, run_shortened


def check_contract(errors):
    bad = {k: f"{errors[k]:.3g} > {v}" for k, v in CONTRACT.items() if not errors[k] <= v}
    assert not bad, f"fast update outside the contract: {bad} (all: {errors})"
    assert errors["mass_per_area"] == 0.0


def test_schedule_of_the_main_job():
    """Bands by depth: every interval near the surface, then periods growing as z^2 below
    0.15 m (every 8 from 0.25 m, every 16 from 0.35 m); the deepest cells on nodes 2
    columns apart; cells with footprint quadrature never coarse."""
    top = [(k + 0.5) * 0.025 for k in range(20)]
    quad = [(3, 10), (1, 4)] + [(1, 2)] * 3 + [(1, 1)] * 15
    nus = [5.0] * 10 + [4.0] * 10
    bands = tt.fast_schedule(top, quad, nus, 0.02, 0.002, 32, 8.0, 4)
    assert bands[0][0] == 0 and bands[0][2] == 1
    assert [b[2] for b in bands] == sorted(b[2] for b in bands)
    assert bands[-1][2] == 16 and bands[-1][3] == 2
    # the period of each cell, from the rule written out in NumPy: T = 0.04 z max(1, z / 0.15)
    z = np.array(top)
    expected = 2 ** np.floor(np.log2(np.clip(0.04 * z * np.maximum(1.0, z / 0.15) / 0.002, 1, 32) + 1e-9))
    got = np.concatenate([[p] * (k1 - k0) for k0, k1, p, _ in bands])
    assert np.array_equal(got, expected), (got, expected)
    assert all(c == 1 for k0, k1, _, c in bands if k0 < 5)
    assert sum(k1 - k0 for k0, k1, _, _ in bands) == 20


def test_the_bands_cut_off_at_fast_cutoff_and_the_exact_update_at_cutoff(ti32):
    """Every reach of the fast update (its bands' direct sums and coarse nodes, their
    reach, the interpolated cells' cutoff_by_k) is stress.fast_cutoff's, every reach of the
    exact update stress.cutoff's; the factor f from (1 + f^2)^(-(nu + 2) / 2) = eps written
    out here.  (The one-band test below holds the direct sums to it through the kernels;
    a coarse band's cutoff would only bring the fast update closer to exact, which the
    contract tests cannot see.)"""
    from terratire.engine.config import load_scenario
    from terratire.engine.terrain import Terrain

    def factor(nu, eps):
        return np.sqrt(eps ** (-2.0 / (nu + 2.0)) - 1.0)

    sc, _ = load_scenario("rolling_ltx", ["stress.cutoff=2e-3", "stress.fast_cutoff=3e-2"])
    t = Terrain(sc.terrain, sc.soil, sc.stress, max_loads=64, expected_loads=64)
    assert t.update_mode == "fast" and any(b.c > 1 for b in t.bands)
    for g in t.stress_groups:
        assert g[2] == pytest.approx(factor(g[0], 2e-3), rel=1e-12)
    assert t.reach == pytest.approx(max(factor(g[0], 2e-3) for g in t.stress_groups) * t.depth_total, rel=1e-12)
    grid = (t.shape[0] + t.shape[1]) * t.dx
    for b in t.bands:
        for r in b.runs:
            assert r[2] == pytest.approx(factor(r[0], 3e-2), rel=1e-12)
        assert b.reach == pytest.approx(min(grid, max(factor(r[0], 3e-2) for r in b.runs) * b.k1 * t.h0), rel=1e-12)
    np.testing.assert_allclose(t.cutoff_by_k.to_numpy(), factor(t.nu_by_k, 3e-2), rtol=1e-6)


@pytest.mark.slow
def test_fast_update_holds_the_contract_on_the_reference_case(ti32):
    exact = run_shortened("rolling_ltx.yaml", 1.0, ["tire.masses_per_plane=48"], "exact")
    fast = run_shortened("rolling_ltx.yaml", 1.0, ["tire.masses_per_plane=48"], "fast", launch="one", pipeline=True)
    assert fast[4] and not fast[5] and not exact[4]     # the users' fast update: pipelined throughout
    check_contract(contract_errors(exact, fast))
    # energy and power per cell: the fields add up to the totals
    assert fast[2]["energy"].sum() == pytest.approx(fast[1], rel=1e-3)
    assert np.abs(fast[2]["power"]).max() > 0.0


@pytest.mark.slow
def test_fast_update_holds_the_contract_when_cornering(ti32):
    """cornering_ltx (10 deg slip angle, 2 deg camber, bulldozing) shortened the same way.
    (multipass_rigid and lugged_rigid take the FFT path, which is always exact.)"""
    exact = run_shortened("cornering_ltx.yaml", 1.0, ["tire.masses_per_plane=48"], "exact")
    fast = run_shortened("cornering_ltx.yaml", 1.0, ["tire.masses_per_plane=48"], "fast", launch="one",
                         pipeline=True)
    # the wheel rides onto its own berm: the pipelined interval put its tire after the soil
    # (kernels.wheel_interval.func_flag_fresh_berms); with the tire beside the soil all the
    # way, the top cells under the berm read 12 % (density change) and 17 % (sigma_z_max)
    # of their largest values away from the exact update's
    assert fast[4] and fast[5]
    check_contract(contract_errors(exact, fast))


@pytest.mark.slow
def test_one_band_every_interval_is_the_exact_update(ti32, monkeypatch):
    """With every cell in one band updated every interval on every column, the fast
    update's kernels reproduce the exact update bit for bit (the surface and depths to
    the rounding of summing the cell heights band by band), the bands cutting off at
    stress.fast_cutoff where the exact update cuts off at stress.cutoff (here the exact
    update takes the fast one's 5e-3; a band that read stress.cutoff, 1e-3, would reach
    further and differ)."""
    monkeypatch.setattr(tt, "FAST_MAX_PERIOD", 1)
    monkeypatch.setattr(tt, "FAST_MAX_COARSE", 1)
    case = ["tire.masses_per_plane=24", "terrain.length_m=1.5", "terrain.cells_per_column=8",
            "phases.0.duration_s=0.06"]
    exact = run_shortened("rolling_ltx.yaml", 0.06, case + ["stress.cutoff=5e-3"], "exact")
    fast = run_shortened("rolling_ltx.yaml", 0.06, case + ["stress.cutoff=1e-3", "stress.fast_cutoff=5e-3"], "fast")
    for key in ("density", "sigma_z_max", "energy", "energy_plastic", "power"):
        assert np.array_equal(exact[2][key], fast[2][key]), key
    for key in ("surface_height", "cell_depth"):
        assert np.allclose(exact[2][key], fast[2][key], rtol=0.0, atol=1e-6), key
    # the soil's energy total: the exact update adds its columns one by one, the fast one
    # each row's sum (Terrain.band_work, func_fast_band_sums): equal to the f32 rounding of
    # a sum of thousands of terms (2e-6), not bit for bit
    assert fast[1] == pytest.approx(exact[1], rel=1e-5)
