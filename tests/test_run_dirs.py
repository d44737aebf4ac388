"""Run directories that cannot mix or lie (issue 15, section 3): default names carry the
scenario, status.json says running / complete / failed / interrupted, an unfinished wheel
run keeps what it computed, SIGINT exits 130 and SIGTERM 143 after the same clean stop,
a SIGTERM during the VTK export leaves no temporary folder, plot refuses unfinished runs,
argparse and a closed stdout give no traceback; terrain_state resolves from the
scenario's folder; two identical runs at one thread are bit-identical.

The quick tests stub the simulation (no Taichi run); the ones marked slow run it.
"""
import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
import types

import numpy as np
import pytest

from terratire.cli import main as cli
from terratire.engine import backend, runner, simulation

PLATE = "plate_load"
SETTLE = "settle_ltx"


@pytest.fixture
def no_backend(monkeypatch):
    monkeypatch.setattr(backend, "init", lambda *a, **k: types.SimpleNamespace(arch="cpu", threads=1,
                                                                              precision="f64",
                                                                              cfg_optimization=True))


def _stub(monkeypatch, kind, simulate):
    monkeypatch.setitem(runner.KINDS, kind, dataclasses.replace(runner.KINDS[kind], simulate=simulate,
                                                                check=None))


class FakeWheelRun:
    """Stands in for simulation.WheelRun in keep_partial: what a run holds half way."""

    def __init__(self, rows):
        self.t = 0.002 * rows
        self.snapshots = [{"t_s": 0.01, "pass": 0, "pos": np.zeros((3, 3)), "pressure": np.ones(3),
                           "tau": np.zeros((3, 2))}]
        table = np.zeros((rows, len(simulation.WHEEL_COLUMNS)))
        table[:, 0] = 0.002 * (np.arange(rows) + 1)
        self.recorder = types.SimpleNamespace(table=lambda: table)

    def fields(self):
        return {"density": np.full((4, 3, 2), 1400.0), "rut_depth": np.zeros((4, 3)),
                "grid_origin": np.zeros(3), "grid_spacing": np.array([0.1, 0.1, 0.25])}

    def run(self, fault):
        raise fault


def _status(out):
    return json.loads((out / "status.json").read_text())


def test_default_run_names_carry_the_scenario(tmp_path, monkeypatch, capsys, no_backend):
    import datetime

    class Frozen(datetime.datetime):            # three runs within one second
        @classmethod
        def now(cls, tz=None):
            return datetime.datetime(2026, 12, 15, 18, 0, 0, tzinfo=tz)

    monkeypatch.setattr(runner, "_dt", types.SimpleNamespace(datetime=Frozen))
    monkeypatch.chdir(tmp_path)
    _stub(monkeypatch, "plate_load", lambda sc, source, quiet: runner.Simulated(
        ["t_s"], np.zeros((1, 1)), {"x": np.zeros(1)}, {}, 1.0, 0.1, 1))
    for _ in range(3):
        assert cli(["run", PLATE, "--set", "figures=false", "--quiet"]) == 0
    names = sorted(p.name for p in (tmp_path / "runs").iterdir())
    assert names == [f"plate_load_20261215-180000-{n}" for n in (1, 2, 3)]
    for n in names:
        rec = _status(tmp_path / "runs" / n)
        assert rec["state"] == "complete" and rec["started"] and rec["ended"] and rec["partial"] is False


def test_a_failed_run_says_so_and_keeps_its_config(tmp_path, capsys, monkeypatch, no_backend):
    def simulate(sc, source, quiet):
        raise RuntimeError("the run diverged at t = 0.1200 s (rim position [nan, nan, nan])")

    _stub(monkeypatch, "plate_load", simulate)
    out = tmp_path / "run"
    assert cli(["run", PLATE, "--out", str(out), "--quiet"]) == 1
    rec = _status(out)
    assert rec["state"] == "failed" and "diverged at t = 0.1200 s" in rec["message"] and rec["ended"]
    assert (out / "config.yaml").is_file()
    assert cli(["plot", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert "the run is failed" in err[-1] and "diverged" in err[-1]


@pytest.mark.parametrize("fault, rc, state", [(KeyboardInterrupt(), 130, "interrupted"),
                                              (RuntimeError("the run diverged at t = 0.0400 s"), 1, "failed")])
def test_an_unfinished_wheel_run_keeps_what_it_computed(tmp_path, capsys, monkeypatch, no_backend, fault, rc, state):
    monkeypatch.setattr(simulation, "WheelRun", FakeWheelRun)

    def simulate(sc, source, quiet):
        FakeWheelRun(20).run(fault)

    _stub(monkeypatch, "wheel", simulate)
    out = tmp_path / "run"
    assert cli(["run", SETTLE, "--out", str(out), "--quiet"]) == rc
    rec = _status(out)
    assert rec["state"] == state and rec["partial"] is True and rec["rows"] == 20
    assert rec["sim_time_s"] == pytest.approx(0.04)
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert rows[0].split(",") == list(simulation.WHEEL_COLUMNS) and len(rows) == 21
    with np.load(out / "fields.npz") as f:
        assert f["density"].shape == (4, 3, 2)
    assert (out / "contact_snapshots.npz").is_file()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["complete"] is False and summary["rows"] == 20
    assert not [p for p in out.iterdir() if p.name.startswith(".")]
    capsys.readouterr()
    assert cli(["plot", str(out)]) == 2                       # plot refuses it, one line
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"the run is {state} at t = 0.04 s" in err[0]


def test_sigterm_is_a_clean_stop_exit_143(tmp_path, capsys, monkeypatch, no_backend):
    monkeypatch.setattr(simulation, "WheelRun", FakeWheelRun)

    def simulate(sc, source, quiet):
        sim = FakeWheelRun(5)                                   # noqa: F841 (found in the traceback)
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)                                         # the handler raises before this ends
        raise AssertionError("SIGTERM did not stop the run")

    _stub(monkeypatch, "wheel", simulate)
    out = tmp_path / "run"
    before = signal.getsignal(signal.SIGTERM)
    assert cli(["run", SETTLE, "--out", str(out), "--quiet"]) == 143
    assert signal.getsignal(signal.SIGTERM) is before           # the CLI's handler is removed again
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "SIGTERM" in err[0]
    rec = _status(out)
    assert rec["state"] == "interrupted" and rec["partial"] is True and rec["rows"] == 5


def test_sigterm_during_the_vtk_export_leaves_no_hidden_folder(tmp_path, capsys, monkeypatch, no_backend):
    from terratire.engine import vtk_export

    nx, ny, nz = 4, 3, 2
    fields = {k: np.zeros((nx, ny, nz)) for k in vtk_export.SOIL_ARRAYS}
    fields.update(rut_depth=np.zeros((nx, ny)), surface_height=np.zeros((nx, ny)),
                  grid_origin=np.zeros(3), grid_spacing=np.array([0.1, 0.1, 0.25]))
    _stub(monkeypatch, "wheel", lambda sc, source, quiet: runner.Simulated(
        list(simulation.WHEEL_COLUMNS), np.zeros((2, len(simulation.WHEEL_COLUMNS))), fields, {}, 0.1, 0.1, 2))
    real = vtk_export.write_surface_vts

    def surface_then_sigterm(path, f):
        made = real(path, f)
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)
        return made

    monkeypatch.setattr(vtk_export, "write_surface_vts", surface_then_sigterm)
    out = tmp_path / "run"
    assert cli(["run", SETTLE, "--out", str(out), "--quiet", "--set", "figures=false"]) == 143
    assert not [p.name for p in out.iterdir() if p.name.startswith(".")]      # no .vtk-* left
    assert not (out / "soil.vti").exists()                                     # nothing half-exported
    rec = _status(out)
    assert rec["state"] == "interrupted" and "writing its files" in rec["message"]
    assert (out / "summary.json").is_file() and (out / "fields.npz").is_file()


def test_plot_of_a_complete_run_still_works(tmp_path, capsys, monkeypatch, no_backend):
    """status.json 'complete' (and no status.json: a run from before it existed) may be plotted."""
    from terratire.engine import plots

    _stub(monkeypatch, "plate_load", lambda sc, source, quiet: runner.Simulated(
        ["t_s"], np.zeros((1, 1)), {"x": np.zeros(1)}, {"plates": []}, 1.0, 0.1, 1))
    drawn = []
    monkeypatch.setattr(plots, "plot_plate_run", lambda *a: drawn.append(1))
    out = tmp_path / "run"
    assert cli(["run", PLATE, "--out", str(out), "--quiet", "--set", "figures=false"]) == 0
    assert cli(["plot", str(out)]) == 0
    (out / "status.json").unlink()
    assert cli(["plot", str(out)]) == 0 and len(drawn) == 2


def test_plot_into_a_closed_pipe_has_no_traceback(tmp_path):
    """``terratire plot RUN | head -1``: the reader leaves after one line."""
    out = tmp_path / "run"
    out.mkdir()
    (out / "config.yaml").write_text("kind: plate_load\n")
    code = ("import sys; from terratire import cli; from terratire.engine import runner; "
            "runner.replot = lambda d: ['figure_%04d.png' % k for k in range(20000)]; "
            "sys.exit(cli.main(['plot', sys.argv[1]]))")
    p = subprocess.Popen(f"{sys.executable} -c \"{code}\" {out} | head -1", shell=True, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    stdout, stderr = p.communicate(timeout=120)
    assert stdout.strip().endswith("figure_0000.png")
    assert "Traceback" not in stderr and "BrokenPipe" not in stderr, stderr


def test_argparse_errors_are_one_line(capsys):
    with pytest.raises(SystemExit) as exc:
        cli(["plot"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("terratire: error: terratire plot:") and "run_dir" in err[0]


def test_terrain_state_resolves_from_the_scenario_folder(tmp_path, monkeypatch):
    """A relative terrain_state is found beside the scenario, as soil and tire are, and checked whole."""
    from terratire.engine import checks
    from terratire.engine.config import load_scenario
    from terratire.engine.yaml_io import CONFIG_ROOT

    sys.path.insert(0, os.path.dirname(__file__))
    try:
        from test_bad_inputs import terrain_state_arrays
    finally:
        sys.path.pop(0)
    scen = tmp_path / "study"
    scen.mkdir()
    text = (CONFIG_ROOT / "scenarios" / "settle_ltx.yaml").read_text()
    (scen / "my.yaml").write_text(text + "\nterrain_state: state/fields.npz\n")
    (scen / "state").mkdir()
    np.savez(scen / "state" / "fields.npz", **terrain_state_arrays())
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    sc, resolved = load_scenario(scen / "my.yaml", ["terrain.spacing_m=0.1"])
    assert resolved["terrain_state"] == str((scen / "state" / "fields.npz").resolve())
    checks.check_wheel(sc, str(scen / "my.yaml"))          # passes: right shapes, finite
    arrays = checks.read_terrain_state(sc.terrain_state, sc.terrain, "my.yaml")
    assert arrays["density"].shape == (12, 8, 20)


def test_grid_memory_estimate_is_refused_with_the_number(monkeypatch):
    from terratire.engine import checks
    from terratire.engine.config import ConfigError, load_scenario

    sc, _ = load_scenario("rolling_ltx")
    need = checks.grid_memory_bytes(sc.terrain, "f64")
    assert 0 < need < 2 ** 30                       # the shipped grid needs well under 1 GiB
    monkeypatch.setattr(checks, "available_memory_bytes", lambda: need // 2)
    with pytest.raises(ConfigError, match="more than the .* GiB available"):
        checks.check_grid_memory(sc.terrain, "f64", "rolling_ltx.yaml")
    monkeypatch.setattr(checks, "available_memory_bytes", lambda: None)     # unknown: not refused
    checks.check_grid_memory(sc.terrain, "f64", "rolling_ltx.yaml")


# --------------------------------------------------------------------------- real runs (slow)
SHORT = ["--threads", "1", "--quiet", "--set", "terrain.spacing_m=0.05", "--set", "figures=false",
         "--set", "vtk=false", "--set", "phases.0.duration_s=0.04"]


@pytest.mark.slow
def test_two_identical_runs_at_one_thread_are_bit_identical(tmp_path, capsys):
    outs = [tmp_path / "a", tmp_path / "b"]
    for out in outs:
        assert cli(["run", SETTLE, *SHORT, "--out", str(out)]) == 0
    a, b = outs
    assert (a / "timeseries.csv").read_bytes() == (b / "timeseries.csv").read_bytes()
    with np.load(a / "fields.npz") as fa, np.load(b / "fields.npz") as fb:
        assert fa.files == fb.files
        for k in fa.files:
            assert np.array_equal(fa[k], fb[k], equal_nan=True), k
            assert fa[k].tobytes() == fb[k].tobytes(), k
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in outs)
    sa.pop("stage_time_s", None), sb.pop("stage_time_s", None)
    assert sa == sb


@pytest.mark.slow
@pytest.mark.parametrize("sig, rc", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_real_run_stopped_by_a_signal_keeps_its_rows(tmp_path, sig, rc):
    import threading

    out = tmp_path / "run"
    args = [sys.executable, "-m", "terratire", "run", SETTLE, "--threads", "1", "--set", "terrain.spacing_m=0.05",
            "--set", "phases.0.duration_s=60", "--out", str(out)]
    # SIGINT back to its default in the child: a shell's background job (a CI script run
    # with &) starts with SIGINT ignored, and Python then never raises KeyboardInterrupt
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    err = []
    reader = threading.Thread(target=lambda: err.extend(iter(lambda: p.stderr.read(1), "")), daemon=True)
    reader.start()
    try:
        deadline = time.time() + 300
        while " done in " not in "".join(err) and p.poll() is None and time.time() < deadline:
            time.sleep(0.2)                     # the progress line ends its compiling step after interval 1
        time.sleep(2.0)
        p.send_signal(sig)
        p.wait(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
    reader.join(timeout=10)
    err = "".join(err)
    assert p.returncode == rc, err
    assert "Traceback" not in err
    rec = _status(out)
    assert rec["state"] == "interrupted" and rec["partial"] is True and rec["rows"] >= 1, rec
    assert len((out / "timeseries.csv").read_text().splitlines()) == rec["rows"] + 1
    with np.load(out / "fields.npz") as f:
        assert np.all(np.isfinite(f["density"]))
    assert not [q.name for q in out.iterdir() if q.name.startswith(".")]
