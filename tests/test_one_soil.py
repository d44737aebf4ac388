"""One soil: the rut, the contact and the Bekker memory describe the same ground.

Whole (short) wheel runs, so every test here is marked slow. Each checks a property the
contact must have whatever the discretisation: the rut a rigid wheel leaves equals its
sinkage when the soil does not rebound, and its sinkage minus Wong's rebound when it
does; the results do not depend on how many rows of nodes span the tread or on the
column size; a later pass never digs a rut deeper than the tread ever reached.
"""
import json
from pathlib import Path

import numpy as np
import pytest

from terratire.engine import reference as ref
from terratire.engine.config import load_scenario
from terratire.engine.runner import run_scenario

pytestmark = pytest.mark.slow

SCENARIOS = Path(__file__).resolve().parent.parent / "configs" / "scenarios"
# the rigid 1372 mm wheel on sandy loam 11 % at 4 kN, soil memory only (no subsoil grid):
# the contact's own answer, settled, then 0.6 m of rolling with a 0.3 m steady window
RIGID = ["passes=1", "coupling.terrain=false", "terrain.cells_per_column=2", "figures=false",
         "phases.0.duration_s=0.2", "phases.1.duration_s=0.9", "steady_window_s=0.3", "run.threads=1"]


def summary_of(tmp_path, scenario, overrides, name):
    out = tmp_path / name
    run_scenario(SCENARIOS / scenario, overrides, out=out)
    return json.loads((out / "summary.json").read_text())


def test_rut_equals_sinkage_without_rebound(tmp_path):
    """unloading: plastic, 5 rows on 20 mm columns: every column under the tread is
    written, so the rut is the sinkage (it was 40 mm against 60 mm when the rows' strips
    left every third column unwritten)."""
    s = summary_of(tmp_path, "bekker_rigid_wheel.yaml", RIGID[1:], "plastic")
    assert s["sinkage_m"] > 0.02
    assert s["rut_depth_m"] == pytest.approx(s["sinkage_m"], rel=0.02)


def test_rut_is_sinkage_minus_wong_rebound(tmp_path):
    """With Wong's unloading line the soil springs back by p_u / k_u after the wheel."""
    overrides = RIGID + ["contact.shear=false", "drivers.slip_ratio=0.0"]
    s = summary_of(tmp_path, "multipass_rigid.yaml", overrides, "wong")
    sc, _ = load_scenario(SCENARIOS / "multipass_rigid.yaml", overrides)
    bk = sc.soil.bekker
    z = s["sinkage_m"]
    rebound = ref.wong_rebound(z, ref.bekker_modulus(bk.k_c, bk.k_phi, sc.tire.width_m), bk.n, bk.k0_pa_m, bk.au_pa_m2)
    assert 0.0 < rebound < 0.5 * z
    assert s["rut_depth_m"] == pytest.approx(z - rebound, rel=0.03)


def test_later_passes_dig_no_start_pit(tmp_path):
    """Three passes over one track: each pass starts on the rut's floor (not 2 mm above the
    undisturbed surface, from where it dropped into its own track and dug a pit at the
    start: 51, 77, 98 mm), its new sinkage is never negative, and no column of the rut is
    deeper than the deepest point the tread reached."""
    out = tmp_path / "multipass"
    overrides = ["figures=false", "coupling.terrain=false", "terrain.cells_per_column=2",
                 "phases.1.duration_s=0.9", "steady_window_s=0.3", "run.threads=1"]
    run_scenario(SCENARIOS / "multipass_rigid.yaml", overrides, out=out)
    s = json.loads((out / "summary.json").read_text())
    ruts = [p["rut_depth_m"] for p in s["passes"]]
    assert all(p["pass_sinkage_m"] >= 0.0 for p in s["passes"]), s["passes"]
    assert ruts[0] < ruts[1] < ruts[2]
    assert all(p["rut_depth_m"] <= p["sinkage_m"] * 1.001 for p in s["passes"])
    table = np.genfromtxt(out / "timeseries.csv", delimiter=",", names=True)
    deepest = max(table[f"sinkage_{side}_m"].max() for side in ("left", "right", "belt"))
    rut_map = np.load(out / "fields.npz")["rut_depth"]
    assert rut_map.max() <= deepest + 1e-4


def rigid_wheel(tmp_path, rows, spacing, extra=()):
    overrides = RIGID + [f"tire.nodes_across={rows}", f"terrain.spacing_m={spacing}", "tire.width_m=0.236",
                         *extra]
    return summary_of(tmp_path, "multipass_rigid.yaml", overrides, f"rows{rows}_dx{spacing}_{len(extra)}")


def test_results_do_not_depend_on_the_rows_across_the_tread(tmp_path):
    """b = 0.236 m on 20 mm columns: 5, 11 and 25 rows give one drawbar pull (3 %) and one
    sinkage (1 %). With the rows on the tread's edges and a bilinear memory read, the edge
    rows of 11 rows and more read a column no row wrote and found virgin soil on the rear
    arc: +12 % drawbar pull, -5 % sinkage at 11 rows."""
    runs = {rows: rigid_wheel(tmp_path, rows, 0.02) for rows in (5, 11, 25)}
    base = runs[5]
    for rows, s in runs.items():
        assert s["drawbar_pull_n"] == pytest.approx(base["drawbar_pull_n"], rel=0.03), rows
        assert s["sinkage_m"] == pytest.approx(base["sinkage_m"], rel=0.01), rows


def test_results_do_not_depend_on_the_column_size(tmp_path):
    """11 rows at 10, 20 and 40 mm columns: drawbar pull within 3 %, sinkage within 1 %."""
    runs = {dx: rigid_wheel(tmp_path, 11, dx) for dx in (0.01, 0.02, 0.04)}
    base = runs[0.01]
    for dx, s in runs.items():
        assert s["drawbar_pull_n"] == pytest.approx(base["drawbar_pull_n"], rel=0.03), dx
        assert s["sinkage_m"] == pytest.approx(base["sinkage_m"], rel=0.01), dx


def test_torque_and_pull_on_coarse_columns_match_fine_ones(tmp_path):
    """unloading: plastic (no rebound: the rear arc bears nothing), 20 mm against 5 mm
    columns: torque and drawbar pull within 3 %."""
    coarse = rigid_wheel(tmp_path, 5, 0.02, ["contact.unloading=plastic"])
    fine = rigid_wheel(tmp_path, 5, 0.005, ["contact.unloading=plastic"])
    assert coarse["torque_nm"] == pytest.approx(fine["torque_nm"], rel=0.03)
    assert coarse["drawbar_pull_n"] == pytest.approx(fine["drawbar_pull_n"], rel=0.03)


# the reference case (LTX on sandy loam 11 %, 4 kN, 10 % slip) on the coarse Nm = 48 tire,
# 2 s of rolling: the grid is on and is the one surface of the run (coupling.surface)
LTX_ONE_SOIL = ["tire.masses_per_plane=48", "phases.1.duration_s=2.0", "steady_window_s=1.0", "snapshot_times_s=[]",
                "vtk=false", "figures=false", "run.precision=f64", "run.threads=1"]


@pytest.fixture(scope="module")
def ltx_one_soil(tmp_path_factory):
    root = tmp_path_factory.mktemp("ltx_one_soil")
    runs = {}
    for surface in ("one_soil", "separate"):
        run_scenario(SCENARIOS / "rolling_ltx.yaml", LTX_ONE_SOIL + [f"coupling.surface={surface}"], out=root / surface)
        with np.load(root / surface / "fields.npz") as f:
            runs[surface] = (json.loads((root / surface / "summary.json").read_text()), dict(f))
    return runs


def test_one_soil_grid_rut_is_the_contacts_rut(ltx_one_soil):
    """The rut of fields.npz is the grid's surface, and along the track centre it is the
    contact's sinkage minus Wong's rebound within 10 % (it was 3.4 mm against 46 mm)."""
    s, f = ltx_one_soil["one_soil"]
    np.testing.assert_array_equal(f["rut_depth"], -f["surface_height"])
    x0, x1 = s["soil_balance"]["x_range_m"]
    xc = f["grid_origin"][0] + (np.arange(f["rut_depth"].shape[0]) + 0.5) * f["grid_spacing"][0]
    yc = f["grid_origin"][1] + (np.arange(f["rut_depth"].shape[1]) + 0.5) * f["grid_spacing"][1]
    strip, centre = (xc >= x0) & (xc <= x1), int(np.argmin(np.abs(yc)))
    contact = f["bekker_rut"][strip, centre].mean()
    assert contact > 0.03
    assert f["rut_depth"][strip, centre].mean() == pytest.approx(contact, rel=0.10)
    assert s["rut_depth_m"] > 0.03


def test_one_soil_keeps_the_soil_and_puts_the_berms_beside_the_tread(ltx_one_soil):
    """Soil volume: what the ruts lost is in the berms (none left the grid here), the stored
    parts add up to the surface's drop, and no berm lies under the tread."""
    s, f = ltx_one_soil["one_soil"]
    flow = s["soil_flow_m3"]
    area = f["grid_spacing"][0] * f["grid_spacing"][1]
    assert flow["displaced_m3"] > 0.0
    assert flow["berm_m3"] + flow["off_grid_m3"] == pytest.approx(flow["displaced_m3"], rel=1e-9)
    assert f["berm"].sum() * area == pytest.approx(flow["berm_m3"], rel=1e-9)
    assert f["displaced"].sum() * area == pytest.approx(flow["displaced_m3"], rel=1e-9)
    assert abs(s["soil_balance"]["surface_closure"]) < 1e-6
    yc = f["grid_origin"][1] + (np.arange(f["berm"].shape[1]) + 0.5) * f["grid_spacing"][1]
    under = np.abs(yc) < 0.5 * 0.235 - f["grid_spacing"][1]
    assert np.all(f["berm"][:, under] == 0.0)
    assert f["berm"].max() > 0.005


def test_one_soil_energy_parts_add_up_to_the_contacts_work(ltx_one_soil):
    """Grid energy (sigma dh), displacement work (p dV) and the rebound the nodes get back,
    each computed on its own, add up to the nodes' normal work on the soil within 2 %; the
    rebound the nodes see agrees with Wong's line on the columns within 20 % (5 % on the
    Nm = 100 tire of the main job; the coarse tire's nodes bounce on the unloading line)."""
    bal = ltx_one_soil["one_soil"][0]["soil_balance"]
    assert bal["contact_work_source"] == "tire nodes"
    assert min(bal["grid_energy_j_per_m"], bal["displacement_work_j_per_m"], bal["rebound_energy_j_per_m"]) > 0.0
    assert abs(bal["closure"]) <= 0.02
    assert bal["rebound_energy_j_per_m"] == pytest.approx(bal["wong_rebound_j_per_m"], rel=0.20)


def test_one_soil_leaves_a_single_pass_contact_alone(ltx_one_soil):
    """The berms lie beside the tread: drawbar pull, torque and sinkage of one soil and of
    separate (classic Bekker beside an independent grid) agree within 1 %."""
    one, sep = ltx_one_soil["one_soil"][0], ltx_one_soil["separate"][0]
    for key in ("drawbar_pull_n", "torque_nm", "sinkage_m"):
        assert one[key] == pytest.approx(sep[key], rel=0.01), key
    assert sep["surface"] == "separate" and "soil_flow_m3" not in sep
    # separate: the grid's surface is its compaction alone, far above the contact's rut
    assert -sep["soil_balance"]["net_surface_drop_m3_per_m"] < sep["soil_balance"]["rut_m3_per_m"] + 1e-12
