"""Tire-soil contact and coupled wheel runs: closed forms, limits and trends (MODEL sections 1-3)."""
import json
import math

import numpy as np
import pytest

from terratire.cli import main as cli
from terratire.engine.runner import run_scenario
from terratire.engine.validate import bekker_rigid_wheel_sinkage

SHORT = ["phases.0.duration_s=0.3", "phases.1.duration_s=0.8", "steady_window_s=0.3", "figures=false",
         "run.precision=f64"]


def wheel(repo, tmp_path, scenario, extra, name="run"):
    return run_scenario(repo / "configs/scenarios" / scenario, SHORT + list(extra), tmp_path / name).summary


@pytest.mark.parametrize("n", [0.9, pytest.param(1.0, marks=pytest.mark.slow)])
def test_rigid_wheel_sinkage_and_resistance_match_bekker_closed_forms(repo, tmp_path, n):
    """Rigid wheel, zero slip, no shear, no rebound: z0 within 10 % and Wong's compaction
    resistance R_c = b k z^(n+1) / (n+1) at the simulated sinkage within 15 % (the closed
    forms replace the rim by a parabola and assume the whole front arc on virgin soil)."""
    s = wheel(repo, tmp_path, "bekker_rigid_wheel.yaml", [f"soil.bekker.n={n}"])
    k_c, k_phi, b, r = 52.53e3, 1127.97e3, 0.305, 0.686
    z0 = bekker_rigid_wheel_sinkage(4000.0, 2 * r, b, n, k_c, k_phi)
    assert s["fz_n"] == pytest.approx(4000.0, rel=0.02)
    assert s["sinkage_m"] == pytest.approx(z0, rel=0.10)
    r_c = b * (k_c / b + k_phi) * s["sinkage_m"] ** (n + 1) / (n + 1)
    assert -s["drawbar_pull_n"] == pytest.approx(r_c, rel=0.15)
    assert abs(s["torque_nm"]) < 5.0                    # no shear: no torque on the spin axis


@pytest.mark.slow
def test_shear_stays_in_envelope_and_bulldozing_needs_a_slip_angle(repo, tmp_path):
    common = ["tire=rigid_1372x305", "drivers.camber_deg=0", "coupling.terrain=false", "snapshot_times_s=[0.9]"]
    fy = {}
    for angle in (0.0, 10.0, 20.0):
        for dozing in (True, False):
            s = wheel(repo, tmp_path, "cornering_ltx.yaml",
                      common + [f"drivers.slip_angle_deg={angle}", f"contact.bulldozing={str(dozing).lower()}"],
                      name=f"a{angle:g}_{dozing}")
            fy[angle, dozing] = abs(s["fy_n"])
            assert s["slip_angle_deg"] == pytest.approx(angle, abs=1e-6)
    bulldozing = {a: fy[a, True] - fy[a, False] for a in (0.0, 10.0, 20.0)}
    assert abs(bulldozing[0.0]) < 1e-6
    assert 0.0 < bulldozing[10.0] < bulldozing[20.0]
    assert fy[20.0, False] > fy[10.0, False] > fy[0.0, False]
    with np.load(tmp_path / "a20_True" / "contact_snapshots.npz") as f:
        p, tau = f["pressure"], f["tau"]
    limit = 4830.0 + p * math.tan(math.radians(20.0))
    assert (p > 0).sum() > 10
    assert np.all(np.linalg.norm(tau, axis=-1) <= limit * (1 + 1e-9))


@pytest.mark.slow
def test_bulldozing_and_the_shear_envelope_at_a_slip_angle_quick(repo, tmp_path):
    """Quick tier of the test above: 20 deg only, with and without bulldozing, a shorter roll."""
    common = ["tire=rigid_1372x305", "drivers.camber_deg=0", "coupling.terrain=false", "drivers.slip_angle_deg=20",
              "phases.1.duration_s=0.4", "steady_window_s=0.2", "snapshot_times_s=[0.6]"]
    fy = {}
    for dozing in (True, False):
        s = wheel(repo, tmp_path, "cornering_ltx.yaml", common + [f"contact.bulldozing={str(dozing).lower()}"],
                  name=f"a20_{dozing}")
        fy[dozing] = abs(s["fy_n"])
        assert s["slip_angle_deg"] == pytest.approx(20.0, abs=1e-6)
    assert fy[True] > fy[False] > 0.0
    with np.load(tmp_path / "a20_True" / "contact_snapshots.npz") as f:
        p, tau = f["pressure"], f["tau"]
    limit = 4830.0 + p * math.tan(math.radians(20.0))
    assert (p > 0).sum() > 10
    assert np.all(np.linalg.norm(tau, axis=-1) <= limit * (1 + 1e-9))


@pytest.mark.slow
def test_later_passes_reload_the_rut_and_sink_less(repo, tmp_path):
    s = wheel(repo, tmp_path, "multipass_rigid.yaml", ["coupling.terrain=false"])
    p = s["passes"]
    assert len(p) == 3
    assert p[0]["rut_depth_m"] > 0.5 * p[0]["sinkage_m"]          # Wong rebound is a few mm
    assert p[1]["pass_sinkage_m"] < 0.6 * p[0]["pass_sinkage_m"]
    assert p[2]["pass_sinkage_m"] < p[0]["pass_sinkage_m"]
    assert p[2]["rut_depth_m"] > p[1]["rut_depth_m"] > p[0]["rut_depth_m"]


@pytest.mark.slow
def test_saved_terrain_continues_as_a_second_pass(repo, tmp_path):
    grid = ["terrain.spacing_m=0.04", "terrain.cells_per_column=8", "coupling.terrain_dt_s=0.004"]
    two = wheel(repo, tmp_path, "multipass_rigid.yaml", grid + ["passes=2"], name="two")
    wheel(repo, tmp_path, "multipass_rigid.yaml", grid + ["passes=1"], name="one")
    cont = wheel(repo, tmp_path, "multipass_rigid.yaml",
                 grid + ["passes=1", f"terrain_state={tmp_path / 'one' / 'fields.npz'}"], name="cont")
    assert cont["sinkage_m"] == pytest.approx(two["passes"][1]["sinkage_m"], rel=1e-6)
    assert cont["soil_energy_j"] == pytest.approx(two["passes"][1]["soil_energy_j"], rel=1e-4)


@pytest.mark.slow
def test_ltx_drawbar_pull_torque_and_sinkage_trends(repo, tmp_path):
    """Thesis Figs. 4-13, 4-17, 4-19 (Nm = 48 here for speed)."""
    res = {}
    for load in (2000.0, 6000.0):
        for slip in (0.0, 0.15):
            res[load, slip] = wheel(repo, tmp_path, "rolling_ltx.yaml",
                                    ["tire.masses_per_plane=48", "coupling.terrain=false", "snapshot_times_s=[]",
                                     f"drivers.vertical_load_n={load}", f"drivers.slip_ratio={slip}"],
                                    name=f"{load:g}_{slip:g}")
    for load in (2000.0, 6000.0):
        assert res[load, 0.0]["drawbar_pull_n"] < 0.0
        assert res[load, 0.15]["drawbar_pull_n"] > res[load, 0.0]["drawbar_pull_n"]
        assert res[load, 0.15]["torque_nm"] > res[load, 0.0]["torque_nm"]
        assert res[load, 0.15]["slip_ratio"] == pytest.approx(0.15, abs=1e-6)
    assert res[6000.0, 0.0]["sinkage_m"] > res[2000.0, 0.0]["sinkage_m"]


@pytest.mark.slow
def test_ltx_pulls_and_needs_more_torque_with_slip_quick(repo, tmp_path):
    """Quick tier of the trends test: the deformable LTX (Nm = 48) at 4 kN, towed and at 15 % slip."""
    res = {}
    for slip in (0.0, 0.15):
        res[slip] = wheel(repo, tmp_path, "rolling_ltx.yaml",
                          ["tire.masses_per_plane=48", "coupling.terrain=false", "snapshot_times_s=[]",
                           f"drivers.slip_ratio={slip}"], name=f"s{slip:g}")
    assert res[0.0]["drawbar_pull_n"] < 0.0
    assert res[0.15]["drawbar_pull_n"] > res[0.0]["drawbar_pull_n"]
    assert res[0.15]["torque_nm"] > res[0.0]["torque_nm"]
    assert res[0.15]["slip_ratio"] == pytest.approx(0.15, abs=1e-6)


@pytest.mark.slow
def test_soil_energy_is_bounded_by_the_work_of_the_contact_loads(repo, tmp_path):
    run = run_scenario(repo / "configs/scenarios/press_release_rigid.yaml",
                       ["phases.0.duration_s=1.0", "phases.1.duration_s=0.2", "figures=false", "terrain.spacing_m=0.04",
                        "terrain.cells_per_column=12"], tmp_path / "press")
    s = run.summary
    assert s["surface_work_j"] > 0
    assert 0.5 <= s["soil_energy_j"] / s["surface_work_j"] <= 1.0
    with np.load(tmp_path / "press" / "fields.npz") as f:
        assert np.all(f["density"] >= f["density_initial"] - 1e-6)
        assert f["rut_depth"].max() > 0.0
    # the wheel run's meta splits off the first interval (the kernels' compilation)
    m = run.meta
    assert 0.0 < m["first_interval_wall_s"] < m["wall_time_s"]
    rest_sim = m["sim_time_s"] - s["terrain_dt_s"]
    assert m["steady_real_time_factor"] == pytest.approx((m["wall_time_s"] - m["first_interval_wall_s"]) / rest_sim)


def test_a_dt_above_the_stability_limit_is_refused(repo, tmp_path, capsys):
    out = tmp_path / "never"
    rc = cli(["run", str(repo / "configs/scenarios/rolling_ltx.yaml"), "--set", "tire_dt_s=1e-3", "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1
    assert "tire_dt_s" in err[0] and "expected <=" in err[0] and "rolling_ltx.yaml" in err[0]
    assert not out.exists()


@pytest.mark.slow
def test_static_load_scenario_writes_its_report(repo, tmp_path):
    out = tmp_path / "static"
    rc = cli(["run", str(repo / "configs/scenarios/static_load_ltx.yaml"), "--quiet", "--out", str(out),
              "--set", "tire.masses_per_plane=36", "--set", "loads_n=[3000,6000]",
              "--set", "measured_deflection_m=[0.015,0.029]"])
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    for key in ("load_n", "deflection_m", "contact_length_m"):
        assert s[key] > 0
    assert s["loads"][1]["deflection_m"] > s["loads"][0]["deflection_m"]
    assert s["loads"][1]["ground_reaction_n"] == pytest.approx(6000.0, rel=1e-3)
    for png in ("static_nodes.png", "static_contact_forces.png", "static_load_deflection.png"):
        assert (out / png).stat().st_size > 10_000


@pytest.mark.slow
def test_calibrate_command_writes_a_tire_that_reproduces_the_curve(repo, tmp_path):
    import yaml

    from terratire.engine.config import TireSpec, validate
    from terratire.engine.tire import Tire, static_load

    src = yaml.safe_load((repo / "configs/tires/michelin_ltx_at2.yaml").read_text())
    src["masses_per_plane"] = 24
    src["element_scale"]["rim"] = 0.02
    base = tmp_path / "coarse.yaml"
    base.write_text(yaml.safe_dump(src))
    out = tmp_path / "coarse_cal.yaml"
    assert cli(["calibrate", str(base), "--line", "215174", "-192.64", "--loads", "5128", "11022",
                "--out", str(out)]) == 0
    spec = validate(TireSpec, yaml.safe_load(out.read_text()), out)
    assert spec.calibration["iterations"] >= 2
    tire = Tire(spec)
    d = static_load(tire, 5128.0)["deflection_m"]
    assert d == pytest.approx((5128.0 + 192.64) / 215174.0, rel=0.05)


@pytest.mark.slow
def test_spindle_api_returns_the_soil_load(repo):
    from terratire.engine import backend
    from terratire.engine.config import load_scenario
    from terratire.engine.simulation import Spindle

    backend.init("cpu", 1, "f64")
    sc, _ = load_scenario(repo / "configs/scenarios/bekker_rigid_wheel.yaml")
    spindle = Spindle(sc)
    forces = []
    for sink in (0.01, 0.02, 0.03):
        out = spindle.advance([0.0, 0.0, 0.686 - sink], np.eye(3), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.02)
        forces.append(out["force_n"][2])
        assert abs(out["force_n"][0]) < 1e-6 * out["force_n"][2] + 1e-9
        assert np.abs(out["moment_nm"]).max() < 1e-6 * out["force_n"][2] + 1e-9
        assert out["sinkage_m"] == pytest.approx(sink, rel=1e-6)
    assert 0 < forces[0] < forces[1] < forces[2]


@pytest.mark.slow
@pytest.mark.parametrize("where, words", [
    ("off_grid", ("left the grid", "terrain.length_m")),
    ("below_grid", ("below the grid's bottom", "terrain.depth_m")),
])
def test_the_error_word_stops_a_wheel_that_leaves_the_grid(repo, where, words):
    """A co-simulation moves the hub where it likes: past the grid's end (phantom soil, which
    gave 856 N of drawbar pull against 247 N on the grid) or through the grid's bottom. The
    diagnostics kernel flags it and the run stops with one line naming time and cause."""
    from terratire.engine import backend
    from terratire.engine.config import load_scenario
    from terratire.engine.simulation import RunStopped, Spindle

    backend.init("cpu", 1, "f64")
    sc, _ = load_scenario(repo / "configs/scenarios/bekker_rigid_wheel.yaml")
    spindle = Spindle(sc)
    spindle.advance([0.0, 0.0, 0.68], np.eye(3), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.01)      # fine
    x, z = (sc.terrain.origin_m[0] + sc.terrain.length_m + 0.1, 0.68) if where == "off_grid" else (0.0, -0.2)
    with pytest.raises(RunStopped) as err:
        spindle.advance([x, 0.0, z], np.eye(3), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.01)
    message = str(err.value)
    assert "\n" not in message and "t = 0.0" in message
    for w in words:
        assert w in message


def test_slip_ratio_definition_and_drive_frames():
    from terratire.engine.config import Drivers, TireSpec
    from terratire.engine.drivers import drive_frame, heading_frame, slip_ratio, spin_speed

    spec = TireSpec(name="w", model="rigid", unloaded_radius_m=0.5, width_m=0.2, rim_mass_kg=10.0)
    for s in (-0.5, -0.1, 0.0, 0.1, 0.5):
        drv = Drivers(forward_speed_m_s=2.0, slip_ratio=s)
        omega = spin_speed(drv, spec)
        assert slip_ratio(omega, 0.5, 2.0) == pytest.approx(s, abs=1e-12)
    assert spin_speed(Drivers(forward_speed_m_s=2.0, slip_ratio=0.2), spec) == pytest.approx(2.0 / (0.5 * 0.8))
    drv = Drivers(slip_angle_deg=10.0, camber_deg=3.0)
    q = drive_frame(drv)
    assert np.allclose(q.T @ q, np.eye(3), atol=1e-12)
    assert math.degrees(math.asin(q[2, 1])) == pytest.approx(3.0)       # spin axis tilted by the camber
    v_wheel = heading_frame(drv).T @ np.array([1.0, 0.0, 0.0])
    assert math.degrees(math.atan2(v_wheel[1], v_wheel[0])) == pytest.approx(10.0, abs=1e-9)


@pytest.mark.slow
def test_a_diverged_run_fails_with_one_line(repo, tmp_path, capsys, monkeypatch):
    """A blow-up in a phase far shorter than CHECK_EVERY intervals (the real setting, not
    patched): the error word is read at every phase's end too, so it is caught there, with
    its time, and the run keeps what it computed before, marked failed."""
    from terratire.engine import simulation

    original = simulation.WheelRun.interval

    def poisoned(self, pass_index, drv):        # a blow-up in the third interval of the roll
        original(self, pass_index, drv)
        if pass_index == 0 and abs(self.t - (self.sc.phases[0].duration_s + 3 * self.steps["terrain_dt"])) < 1e-9:
            self.tire.X[None] = [float("nan")] * 3

    monkeypatch.setattr(simulation.WheelRun, "interval", poisoned)
    out = tmp_path / "x"
    rc = cli(["run", str(repo / "configs/scenarios/bekker_rigid_wheel.yaml"), "--quiet", "--out", str(out),
              "--set", "phases.1.duration_s=0.02"])
    err = capsys.readouterr().err.strip().splitlines()
    assert simulation.CHECK_EVERY > 0.02 / 2e-3
    assert rc == 1 and len(err) == 1 and "diverged at t = " in err[0] and "tire_dt_s" in err[0], err
    status = json.loads((out / "status.json").read_text())
    assert status["state"] == "failed" and "the rim" in status["message"]


@pytest.mark.slow
def test_fast_preset_keeps_the_contact_and_the_soil_totals(repo, tmp_path):
    """rolling_ltx_fast.yaml coarsens only the soil update (10 cells, 10 ms):
    the contact results are the reference ones, the soil energy and the largest density
    increase stay within 10 % of the reference grid's."""
    runs = {}
    for name in ("rolling_ltx.yaml", "rolling_ltx_fast.yaml"):
        res = run_scenario(repo / "configs/scenarios" / name, SHORT, tmp_path / name)
        with np.load(res.run_dir / "fields.npz") as f:
            runs[name] = (res.summary, {"density_change": f["density_change"]})
    (ref, f_ref), (fast, f_fast) = runs["rolling_ltx.yaml"], runs["rolling_ltx_fast.yaml"]
    for key in ("drawbar_pull_n", "torque_nm", "sinkage_m", "fz_n"):
        assert fast[key] == pytest.approx(ref[key], rel=0.01, abs=1.0 if key == "drawbar_pull_n" else 0.0), key
    assert fast["soil_energy_j"] == pytest.approx(ref["soil_energy_j"], rel=0.10)
    assert f_fast["density_change"].max() == pytest.approx(f_ref["density_change"].max(), rel=0.10)


@pytest.mark.slow
def test_contact_results_do_not_depend_on_the_column_spacing(repo, tmp_path):
    """The Bekker memory samples the tread at column centres (kernels.contact
    func_remember_tread), so drawbar pull, torque, sinkage and rut converge with the grid:
    40 mm and 10 mm columns agree within 2 %.  With per-column node memory they differed by
    16 % (DP), 8 % (torque) and 26 % (sinkage) on the reference case."""
    res = {}
    for dx in (0.04, 0.01):
        res[dx] = wheel(repo, tmp_path, "rolling_ltx.yaml",
                        ["coupling.terrain=false", "snapshot_times_s=[]", "run.precision=f32",
                         f"terrain.spacing_m={dx}", "terrain.cells_per_column=2", "terrain.length_m=2.0"],
                        name=f"dx_{dx:g}")
    coarse, fine = res[0.04], res[0.01]
    assert fine["drawbar_pull_n"] > 100.0 and fine["sinkage_m"] > 0.03
    for key in ("drawbar_pull_n", "torque_nm", "sinkage_m"):
        assert coarse[key] == pytest.approx(fine[key], rel=0.02), key
    # the rut is read in one row of columns a fixed distance behind the axle: +-20 mm of
    # placement on the coarse grid (it was 60 against 39 mm with the per-column memory)
    assert coarse["rut_depth_m"] == pytest.approx(fine["rut_depth_m"], rel=0.05)
