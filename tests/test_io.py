"""Adams .tir / road import, ParaView export, plots and the summary screen."""
import math

import numpy as np
import pytest

from terratire.cli import main as cli
from terratire.engine.config import ConfigError, Soil, TireSpec, validate
from terratire.engine.tir import soil_from_road, tire_from_tir


def test_seed_001_tir_imports_in_si(repo):
    tire, unused = tire_from_tir(repo / "configs/tires/adams_soft_soil_example.tir")
    spec = validate(TireSpec, tire, "adams_soft_soil_example.tir")
    assert spec.unloaded_radius_m == pytest.approx(0.3099)
    assert spec.width_m == pytest.approx(0.235)
    target = spec.calibration["target"]
    assert target["vertical_stiffness_n_m"] == pytest.approx(310e3)
    pts = target["load_deflection_points"]
    assert pts[0] == pytest.approx([212.0, 0.001]) and pts[-1] == pytest.approx([8100.0, 0.030])
    assert "[PARAMETER] VERTICAL_DAMPING (line 42)" in unused and "[PARAMETER] BREFF (line 44)" in unused
    assert any(u.startswith("[SHAPE] table of 10 rows") for u in unused)


def test_seed_001_road_soil_imports_in_si(repo):
    soil, unused = soil_from_road(repo / "configs/soils/adams_soft_soil_road.rdf")
    soil = validate(Soil, soil, "adams_soft_soil_road.rdf")
    assert soil.bekker.n == 1.0
    assert soil.bekker.k_c == pytest.approx(1.37e-3 * 1e6)            # N/mm^2 -> N/m^2
    assert soil.bekker.k_phi == pytest.approx(8.14e-4 * 1e9)          # N/mm^3 -> N/m^3
    assert soil.shear.cohesion_pa == pytest.approx(800.0)
    assert soil.shear.friction_angle_deg == pytest.approx(37.2)
    assert soil.shear.janosi_kx_m == pytest.approx(0.043) and soil.shear.janosi_ky_m == pytest.approx(0.020)
    assert any("SOIL_STIFFNESS" in u for u in unused) and any("SOIL_DEFORM_MOD_KX1" in u for u in unused)


@pytest.mark.parametrize("edit,needle", [
    (lambda s: s.replace("'SOFT-SOIL'", "'PAC2002'"), "PROPERTY_FILE_FORMAT"),
    (lambda s: s.replace("UNLOADED_RADIUS = 309.9", "UNLOADED_RADIUS = 3o9.9"), "line 35"),
    (lambda s: s.replace("[DIMENSION]", "[DIMENSIONS]"), "[DIMENSION]"),
    (lambda s: s.replace("2.0 428.0", "2.0 4x8.0"), "DEFLECTION_LOAD_CURVE"),
])
def test_bad_tir_files_are_one_line_errors(repo, tmp_path, capsys, edit, needle):
    src = (repo / "configs/tires/adams_soft_soil_example.tir").read_text()
    bad = tmp_path / "bad.tir"
    bad.write_text(edit(src))
    with pytest.raises(ConfigError) as err:
        tire_from_tir(bad)
    assert needle in str(err.value) and "bad.tir" in str(err.value)
    rc = cli(["run", str(repo / "configs/scenarios/rolling_ltx.yaml"), "--set", f"tire={bad}",
              "--out", str(tmp_path / "never")])
    lines = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and "bad.tir" in lines[0]
    assert not (tmp_path / "never").exists()


@pytest.mark.slow
def test_wheel_run_writes_paraview_files_and_figures(repo, tmp_path, capsys):
    vtk = pytest.importorskip("vtk")
    out = tmp_path / "roll"
    rc = cli(["run", str(repo / "configs/scenarios/rolling_ltx.yaml"), "--out", str(out), "--quiet",
              "--set", "tire=rigid_1372x305", "--set", "phases.0.duration_s=0.2", "--set", "phases.1.duration_s=0.4",
              "--set", "snapshot_times_s=[0.3,0.6]", "--set", "terrain.length_m=2.0", "--set", "terrain.width_m=0.6",
              "--set", "terrain.origin_m=[-0.6,-0.3]", "--set", "terrain.cells_per_column=10"])
    assert rc == 0
    reader = vtk.vtkXMLImageDataReader()
    reader.SetFileName(str(out / "soil.vti"))
    reader.Update()
    img = reader.GetOutput()
    assert img.GetDimensions() == (101, 31, 11)                         # points = cells + 1
    names = {img.GetCellData().GetArrayName(i) for i in range(img.GetCellData().GetNumberOfArrays())}
    assert {"density", "density_change", "sigma_z_max", "energy", "energy_plastic", "power"} <= names
    with np.load(out / "fields.npz") as f:
        dens = f["density"]
    from vtk.util.numpy_support import vtk_to_numpy

    back = vtk_to_numpy(img.GetCellData().GetArray("density")).reshape(dens.shape[::-1]).T[:, :, ::-1]
    assert np.allclose(back, dens)
    poly = vtk.vtkXMLPolyDataReader()
    poly.SetFileName(str(out / "tire_0001.vtp"))
    poly.Update()
    assert poly.GetOutput().GetNumberOfPoints() == 5 * 180
    assert poly.GetOutput().GetPointData().GetArray("pressure") is not None
    assert "tire_0001.vtp" in (out / "tire.pvd").read_text()
    import matplotlib.image as mpimg

    expected = {"time_histories.png": (990, 880), "contact_patch.png": (495, 715),
                "map_compaction_risk.png": (1056, 990)}     # two depths (topsoil, subsoil) and a section
    for png in ("time_histories.png", "contact_patch.png", "map_rut_depth.png", "map_compaction_risk.png",
                "section_x.png", "section_y.png", "map_energy.png", "map_density_increase.png"):
        assert (out / png).stat().st_size > 10_000
        h, w = mpimg.imread(out / png).shape[:2]
        if png in expected:                      # figsize x dpi 110
            assert (h, w) == expected[png]
        assert h > 200 and w > 400
    # the plot command redraws them from the files
    (out / "map_rut_depth.png").unlink()
    assert cli(["plot", str(out), "--vtk"]) == 0
    assert (out / "map_rut_depth.png").stat().st_size > 10_000


@pytest.mark.slow
def test_summary_screen_names_the_headline_numbers(repo, tmp_path, capsys):
    rc = cli(["run", str(repo / "configs/scenarios/bekker_rigid_wheel.yaml"), "--out", str(tmp_path / "b"),
              "--set", "phases.1.duration_s=0.3", "--set", "figures=false", "--set", "vtk=false"])
    screen = capsys.readouterr().out
    assert rc == 0
    for needle in ("drawbar pull", "sinkage", "tire dt", "files in", "after the first interval"):
        assert needle in screen


def test_progress_rate_leaves_out_the_first_step(monkeypatch):
    """The live wall/sim counts from the end of the first step (the kernels' compilation)."""
    import terratire.engine.progress as progress

    now = [0.0]
    bar = progress.Progress(total_sim_s=10.0, every=5, clock=lambda: now[0])
    shown = []
    for step in range(10):                      # 1 s simulated each: the first takes 10 s, the rest 0.5 s
        now[0] += 10.0 if step == 0 else 0.5
        bar.advance(1.0)
        if step == 0:
            monkeypatch.setattr(bar.bar, "set_postfix_str", lambda text, refresh=False: shown.append(text))
    bar.close()
    assert shown and shown[-1] == "wall/sim 0.5"


def test_progress_shows_compilation_as_its_own_step(capsys):
    """No bar (and so no ETA) while the first step compiles; then the bar starts at the
    first step's simulated time, so its ETA counts simulation only."""
    import terratire.engine.progress as progress

    now = [0.0]
    bar = progress.Progress(total_sim_s=10.0, every=1, clock=lambda: now[0], label="wheel")
    assert bar.bar is None
    now[0] += 12.5
    bar.advance(1.0)
    assert bar.bar is not None and bar.bar.n == pytest.approx(1.0) and bar.bar.initial == pytest.approx(1.0)
    bar.close()
    err = capsys.readouterr().err
    assert "wheel: compiling kernels" in err and "done in 12.5 s" in err


def test_risk_classes_follow_terranimo_bounds():
    from terratire.engine.plots import RISK_BOUNDS, risk_ratio

    f = {"sigma_z_max": np.array([[[10e3, 30e3, 60e3]]]), "precompression_stress": np.array([50e3, 50e3, 50e3])}
    classes = np.digitize(risk_ratio(f), RISK_BOUNDS)
    assert classes.ravel().tolist() == [0, 1, 2]
    assert math.isclose(RISK_BOUNDS[0], 0.5) and math.isclose(RISK_BOUNDS[1], 1.1)


def assert_every_command_has_help_and_info(capsys):
    """Every command's --help exits 0 with examples, and info --json names taichi."""
    import json

    for cmd in ("run", "plot", "info", "bench", "validate", "calibrate", "sweep"):
        with pytest.raises(SystemExit) as ex:
            cli([cmd, "--help"])
        assert ex.value.code == 0
        assert "examples:" in capsys.readouterr().out
    assert cli(["info", "--json"]) == 0
    assert "taichi" in json.loads(capsys.readouterr().out)


@pytest.mark.slow
def test_every_subcommand_runs_and_has_help(repo, tmp_path, capsys):
    import json

    assert_every_command_has_help_and_info(capsys)
    assert cli(["bench", "tire", "--nm", "24", "--precision", "f64", "--quick", "--out", str(tmp_path)]) == 0
    assert json.loads((tmp_path / "bench_tire.json").read_text())["rows"][0]["us_per_substep"] > 0
    assert cli(["validate", "--quick", "--cases", "bekker_closed_form", "--out", str(tmp_path / "val")]) == 0
    assert "| pass |" in (tmp_path / "val" / "report.md").read_text()
    rc = cli(["sweep", str(repo / "configs/scenarios/multipass_rigid.yaml"), "--vary", "drivers.slip_ratio=0,0.2",
              "--set", "passes=1", "--set", "coupling.terrain=false", "--set", "phases.1.duration_s=0.4",
              "--set", "steady_window_s=0.2", "--set", "vtk=false", "--out", str(tmp_path / "sweep")])
    assert rc == 0
    table = np.loadtxt(tmp_path / "sweep" / "sweep.csv", delimiter=",", skiprows=1)
    assert table.shape == (2, 1 + 7) and table[1, 1] > table[0, 1]      # more slip, more pull
    assert (tmp_path / "sweep" / "sweep_curves.png").stat().st_size > 10_000
    assert cli(["plot", str(tmp_path / "no_such_run")]) == 2
    assert cli(["sweep", str(repo / "configs/scenarios/multipass_rigid.yaml"), "--vary", "drivers.slipratio=0,1",
                "--out", str(tmp_path / "bad")]) == 2


def test_every_subcommand_has_help_and_sweep_and_validate_report_quick(repo, tmp_path, capsys, monkeypatch):
    """Quick tier of the test above: the help of every command, and sweep and validate with a
    stand-in for the runner (each point validated as a real run would be, sinkage and pull
    as stated), so that their tables, reports and exit codes are checked without wheel runs.
    The sweep runs its points through engine.study (--serial: in this process), whose
    simulation gets the same stand-in."""
    from pathlib import Path

    from terratire.engine import runner, study
    from terratire.engine.config import load_scenario
    from terratire.engine.sweep import HEADLINES
    from terratire.engine.validate import bekker_rigid_wheel_sinkage

    assert_every_command_has_help_and_info(capsys)
    sinkage_error = [1.05]

    def summary_of(sc):
        b, drv = sc.soil.bekker, sc.phases[-1].drivers
        z0 = bekker_rigid_wheel_sinkage(drv.vertical_load_n, 2 * sc.tire.unloaded_radius_m, sc.tire.width_m, b.n,
                                        b.k_c, b.k_phi)
        return {**{h: 0.0 for h in HEADLINES}, "sinkage_m": z0 * sinkage_error[0],
                "drawbar_pull_n": 1e3 * drv.slip_ratio}

    def stand_in(path, overrides, out, **kwargs):
        sc, _ = load_scenario(path, overrides)
        return runner.RunResult(Path(out), sc.kind, summary_of(sc), {}, [], np.zeros((0, 0)), [])

    def simulate_point(sc, source, resolved):
        return runner.Simulated([], np.zeros((0, 0)), {}, summary_of(sc), 0.0, 0.0, 0), {"start_s": 0.0,
                                                                                        "reused": False}

    monkeypatch.setattr(runner, "run_scenario", stand_in)
    monkeypatch.setattr(study, "simulate_point", simulate_point)
    assert cli(["validate", "--quick", "--cases", "bekker_closed_form", "--out", str(tmp_path / "val")]) == 0
    assert (tmp_path / "val" / "report.md").read_text().count("| pass |") == 2
    sinkage_error[0] = 1.2                                       # 20 % off the closed form: fails
    assert cli(["validate", "--quick", "--cases", "bekker_closed_form", "--out", str(tmp_path / "val2")]) == 1
    assert "**FAIL**" in (tmp_path / "val2" / "report.md").read_text()
    rc = cli(["sweep", str(repo / "configs/scenarios/multipass_rigid.yaml"), "--vary", "drivers.slip_ratio=0,0.2",
              "--vary", "drivers.vertical_load_n=2000,4000", "--serial", "--out", str(tmp_path / "sweep")])
    assert rc == 0
    table = np.loadtxt(tmp_path / "sweep" / "sweep.csv", delimiter=",", skiprows=1)
    assert table.shape == (4, 2 + 7)
    assert table[:, 2].tolist() == [0.0, 0.0, 200.0, 200.0]    # drawbar pull of each point, in order
    assert (tmp_path / "sweep" / "sweep_curves.png").stat().st_size > 10_000
    assert cli(["plot", str(tmp_path / "no_such_run")]) == 2
    assert cli(["sweep", str(repo / "configs/scenarios/multipass_rigid.yaml"), "--vary", "drivers.slipratio=0,1",
                "--out", str(tmp_path / "bad")]) == 2
