"""The Chrono SCM comparison case (configs/scenarios/scm_rigid_wheel.yaml, issue 14 item 5):
the scenario holds the case's numbers, its slip is SCM's (omega R - V) / V = 0.1 in
terratire's SAE definition, and a shortened run rolls at that load and slip."""
import json
import math
from pathlib import Path

import pytest

from terratire.engine import reference
from terratire.engine.config import load_scenario

SCENARIO = Path(__file__).resolve().parent.parent / "configs" / "scenarios" / "scm_rigid_wheel.yaml"


def test_scenario_holds_the_scm_case():
    sc, _ = load_scenario(SCENARIO)
    assert sc.tire.model == "rigid"
    assert (sc.tire.unloaded_radius_m, sc.tire.width_m) == (0.33, 0.212)
    b, s = sc.soil.bekker, sc.soil.shear
    assert (b.k_phi, b.k_c, b.n) == (2e6, 0.0, 1.1)
    assert (s.cohesion_pa, s.friction_angle_deg, s.janosi_kx_m, s.janosi_ky_m) == (0.0, 30.0, 0.01, 0.01)
    assert sc.terrain.spacing_m == 0.02
    assert not sc.coupling.terrain            # no subsoil
    roll = sc.phases[-1].drivers
    assert (roll.vertical, roll.vertical_load_n, roll.forward_speed_m_s) == ("load", 3000.0, 1.0)
    # SCM's slip (omega R - V) / V = 0.1 is SAE's 1/11: the spin the driver holds gives omega R = 1.1 V
    omega = float(reference.spin_from_slip(roll.slip_ratio, sc.tire.unloaded_radius_m, roll.forward_speed_m_s))
    assert (omega * sc.tire.unloaded_radius_m - 1.0) / 1.0 == pytest.approx(0.1, abs=1e-6)
    assert float(reference.slip_ratio(omega, sc.tire.unloaded_radius_m, 1.0)) == pytest.approx(1 / 11, abs=1e-7)


@pytest.mark.slow
def test_scm_case_rolls(tmp_path):
    """0.1 s of settling and 0.3 s of rolling: the wheel carries 3 kN at the slip it was given,
    sinks and pulls."""
    from terratire.engine.runner import run_scenario

    out = tmp_path / "scm"
    run_scenario(SCENARIO, ["phases.0.duration_s=0.1", "phases.1.duration_s=0.3", "steady_window_s=0.1",
                            "figures=false", "run.threads=1"], out=out)
    s = json.loads((out / "summary.json").read_text())
    assert s["terrain"] is False and s["soil_energy_j"] == 0.0
    assert s["fz_n"] == pytest.approx(3000.0, rel=0.02)
    assert s["slip_ratio"] == pytest.approx(1 / 11, abs=1e-5)
    assert 0.02 < s["sinkage_m"] < 0.12
    assert math.isfinite(s["drawbar_pull_n"]) and s["torque_nm"] > 0.0
