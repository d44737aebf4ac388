"""The plate scenario end to end, the Bekker fit, the run directory and bad input via the CLI."""
import json
import os

import numpy as np
import pytest

from terratire.cli import main
from terratire.engine.plate import fit_bekker, pressure_history

SMALL = ["terrain.length_m=0.8", "terrain.width_m=0.8", "terrain.spacing_m=0.04", "terrain.depth_m=0.4",
         "terrain.cells_per_column=10", "dt_s=0.05", "load.ramp_s=0.5", "load.hold_s=0.1", "load.rest_s=0.1",
         "plate.sizes_m=[0.08,0.16]"]


def test_fit_bekker_recovers_exact_parameters():
    n, k_c, k_phi = 0.85, 40e3, 900e3
    curves = []
    for b in (0.05, 0.1, 0.2):
        z = np.linspace(1e-3, 0.05, 40)
        curves.append((b, z, (k_c / b + k_phi) * z ** n))
    fit = fit_bekker(curves)
    assert fit["n"] == pytest.approx(n, rel=1e-9)
    assert fit["k_c"] == pytest.approx(k_c, rel=1e-6)
    assert fit["k_phi"] == pytest.approx(k_phi, rel=1e-6)


def test_pressure_history_cycles():
    from terratire.engine.config import PlateLoad

    t, p, c = pressure_history(PlateLoad(peak_pressures_pa=[10e3, 20e3], unload_fraction=0.1, ramp_s=1.0,
                                         hold_s=0.5, rest_s=0.5), 0.1)
    assert t[-1] == pytest.approx(6.0) and p.max() == pytest.approx(20e3)
    assert p[c == 0].max() == pytest.approx(10e3) and p[-1] == pytest.approx(2e3)
    assert set(c) == {0, 1}


@pytest.fixture(scope="module")
def plate_run(tmp_path_factory, repo):
    out = tmp_path_factory.mktemp("plate")
    rc = main(["run", str(repo / "configs/scenarios/plate_load.yaml"), "--out", str(out), "--quiet",
               "--threads", "2", *sum((["--set", s] for s in SMALL), [])])
    assert rc == 0
    return out


@pytest.mark.slow
def test_plate_run_directory(plate_run):
    names = {p.name for p in plate_run.iterdir()}
    for f in ("config.yaml", "meta.json", "summary.json", "timeseries.csv", "fields.npz",
              "pressure_sinkage.png", "energy_per_cycle.png", "section_x.png"):
        assert f in names
    meta = json.loads((plate_run / "meta.json").read_text())
    for key in ("terratire_version", "git_commit", "arch", "threads", "precision", "sim_time_s",
                "wall_time_s", "real_time_factor"):
        assert key in meta
    assert meta["cfg_optimization"] is False          # the suite compiles as --quick-compile does (conftest)
    # the workers' CPUs: distinct, within this process's, and bound only when as many as those
    allowed = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
    assert isinstance(meta["pinned_cpus"], list) and len(set(meta["pinned_cpus"])) == len(meta["pinned_cpus"])
    assert meta["pinned_cpus"] in ([], allowed)
    assert meta["real_time_factor"] == pytest.approx(meta["wall_time_s"] / meta["sim_time_s"])
    import yaml

    cfg = yaml.safe_load((plate_run / "config.yaml").read_text())
    assert cfg["terrain"]["spacing_m"] == 0.04 and cfg["soil"]["name"] == "sandy_loam_11"  # overrides reached
    assert cfg["run"]["threads"] == 2
    with np.load(plate_run / "fields.npz") as f:
        for key in ("density", "sigma_z_max", "energy", "energy_plastic", "power", "surface_height",
                    "grid_origin", "grid_spacing"):
            assert key in f.files
        assert f["density"].shape == (20, 20, 10)
        assert np.all(f["density"] >= f["density_initial"] - 1e-9)


def test_quick_compile_flag_turns_off_taichis_control_flow_optimisation(monkeypatch, tmp_path, capsys):
    """--quick-compile sets TI_CFG_OPTIMIZATION=0 before Taichi starts (so sweep and study
    workers inherit it), and the backend reports the setting Taichi compiled with: off under
    it, on without it (Taichi's default)."""
    import os

    from terratire.engine import backend

    monkeypatch.delenv("TI_CFG_OPTIMIZATION", raising=False)
    assert main(["run", str(tmp_path / "missing.yaml"), "--quick-compile", "--quiet"]) == 2   # no file: exit 2
    assert os.environ["TI_CFG_OPTIMIZATION"] == "0"
    assert backend.init("cpu", 1, "f32").cfg_optimization is False
    monkeypatch.delenv("TI_CFG_OPTIMIZATION")
    assert backend.init("cpu", 1, "f32").cfg_optimization is True
    capsys.readouterr()


def test_quick_compile_launches_an_interval_as_two_kernels():
    """Without the control-flow optimisation the fused interval kernel compiles 2-3x slower
    than the tire's and the terrain's apart, so --quick-compile's runs take two launches;
    optimised runs keep one, and either can be asked for (tests/test_fast_update_plans.py shows
    all three give the same soil bit for bit)."""
    from terratire.engine.simulation import interval_launch

    assert interval_launch("auto", True) == "one"
    assert interval_launch("auto", False) == "two"
    assert interval_launch("one", False) == "one" and interval_launch("two", True) == "two"
    with pytest.raises(ValueError, match="launch must be one of"):
        interval_launch("three", True)


@pytest.mark.slow
def test_plate_physics(plate_run):
    s = json.loads((plate_run / "summary.json").read_text())
    ts = np.loadtxt(plate_run / "timeseries.csv", delimiter=",", skiprows=1)
    small, large = s["plates"]
    # the bigger plate stresses deeper soil: more sinkage at the same pressures (Bekker's size effect)
    assert large["max_sinkage_m"] > small["max_sinkage_m"] > 0
    # each cycle of rising peak pressure sinks further, and unloading rebounds (hysteresis)
    for pl in (small, large):
        peaks = [c["max_sinkage_m"] for c in pl["cycles"]]
        assert all(b > a for a, b in zip(peaks, peaks[1:]))
        assert pl["final_sinkage_m"] < pl["max_sinkage_m"]
        assert all(c["soil_energy_j"] > 0 for c in pl["cycles"])
    fit = s["bekker_fit"]
    assert 0.3 < fit["n"] < 2.0 and fit["k_c"] > 0 and fit["k_phi"] > 0 and fit["r2_loglog"] > 0.95
    plate0 = ts[ts[:, 0] == 0]
    # the soil's deformation work and the plate's work agree in magnitude: the plate work
    # counts the drop under the plate only, the soil energy also cells compressed beside it
    work = np.sum(0.5 * (plate0[1:, 5] + plate0[:-1, 5]) * np.diff(plate0[:, 6]))
    assert 0.5 < plate0[-1, 8] / work < 2.0


@pytest.mark.slow
def test_plot_redraws(plate_run):
    before = (plate_run / "pressure_sinkage.png").stat().st_size
    assert main(["plot", str(plate_run)]) == 0
    assert (plate_run / "pressure_sinkage.png").stat().st_size > 1000 and before > 1000


@pytest.mark.parametrize("override,needle", [
    ("terrain.spacing_m=-0.02", "terrain.spacing_m"),
    ("terrain.spacng_m=0.02", "terrain.spacng_m: unknown key"),
    ("soil=loamy_moon", "unknown soil 'loamy_moon'"),
    ("soil.layers.0.froehlich_nu=0.5", "soil.layers.0.froehlich_nu"),
    ("plate.sizes_m=[0.1,-0.1]", "plate.sizes_m"),
])
def test_bad_input_is_one_line_exit_2(repo, tmp_path, capsys, override, needle):
    out = tmp_path / "run"
    rc = main(["run", str(repo / "configs/scenarios/plate_load.yaml"), "--set", override, "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1 and "plate_load.yaml" in err and needle in err
    assert "Traceback" not in err and not out.exists()


def test_missing_key_and_missing_file(repo, tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    text = (repo / "configs/scenarios/plate_load.yaml").read_text().replace("  depth_m: 0.6\n", "")
    bad.write_text(text)
    assert main(["run", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "terrain.depth_m: missing required key" in err and str(bad) in err
    assert main(["run", str(tmp_path / "nope.yaml")]) == 2
    assert main(["plot", str(tmp_path / "no_run")]) == 2


def test_info_and_help(capsys):
    assert main(["info", "--json"]) == 0
    rec = json.loads(capsys.readouterr().out)
    assert rec["taichi"] == "1.7.4" and "cpu" in rec["backends"]
    for cmd in ("run", "plot", "info", "bench"):
        with pytest.raises(SystemExit) as ex:
            main([cmd, "--help"])
        assert ex.value.code == 0
        assert "examples:" in capsys.readouterr().out
