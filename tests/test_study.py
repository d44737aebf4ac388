"""Studies (engine.study): study files, point names, rewound wheel runs, results.csv, resume,
failures, and the Dask runner (a real LocalCluster, and a scheduler and worker started as
processes of their own: slow-marked)."""
import csv
import importlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from terratire.cli import main as cli
from terratire.engine import study as st
from terratire.engine.config import ConfigError

# a tiny wheel case: the rigid wheel on a 40 mm grid, 0.25 s; f64 at one thread compares bit for bit
TINY_SET = {
    "passes": 1,
    "terrain": {"length_m": 1.6, "width_m": 0.4, "spacing_m": 0.04, "depth_m": 0.3, "cells_per_column": 6,
                "origin_m": [-0.5, -0.2]},
    "tire.masses_per_plane": 24,
    "phases.0.duration_s": 0.05,
    "phases.1.duration_s": 0.2,
    "steady_window_s": 0.1,
    "run.precision": "f64",
    "run.threads": 1,
}
TINY_OVERRIDES = [f"{k}={st.yaml_text(v)}" for k, v in TINY_SET.items()]


def write_study(path: Path, repo: Path, axes, **extra) -> Path:
    data = {"name": path.stem, "scenario": str(repo / "configs/scenarios/multipass_rigid.yaml"),
            "set": dict(TINY_SET), "axes": axes, **extra}
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def without_timers(summary):
    """A summary less its wall-clock stage timers, as JSON text (bit for bit: floats in full)."""
    return json.dumps({k: v for k, v in summary.items() if k != "stage_time_s"}, sort_keys=True, default=str)


def rows_of(out: Path):
    with open(out / "results.csv", newline="") as fh:
        return list(csv.DictReader(fh))


# --------------------------------------------------------------------------- study files, quick
@pytest.mark.parametrize("edit,needle", [
    (lambda d: d["axes"][0].update(valus=[1]), "axes.0.valus: unknown key"),
    (lambda d: d["axes"][0].update(range={"start": 0, "stop": 1, "num": 3}), "exactly one of values or range"),
    (lambda d: d["axes"].__setitem__(0, {"key": "drivers.slip_ratio", "range": {"start": 0, "stop": 1, "num": 0}}),
     "axes.0.range.num"),
    (lambda d: d["axes"].__setitem__(0, {"zip": [{"key": "drivers.slip_ratio", "values": [0, 1]},
                                                 {"key": "drivers.slip_angle_deg", "values": [0]}]}),
     "equal lengths"),
    (lambda d: d.update(filter="__import__('os').system('true')"), "filter: Call not allowed"),
    (lambda d: d.update(filter="slip < 0.1"), "filter: unknown name 'slip'"),
    (lambda d: d.update(filter="slip_ratio > 5"), "keeps no point"),
    (lambda d: d["axes"].append({"key": "phases.1.drivers.slip_ratio", "values": [0.1]}), "the name 'slip_ratio'"),
    (lambda d: d["axes"].append({"key": "drivers.slip_ratio", "name": "status", "values": [0.1]}), "name 'status'"),
    (lambda d: d.update(repeats=0), "repeats"),
    (lambda d: d.update(scenario="no_such_scenario.yaml"), "no_such_scenario"),
    (lambda d: d["axes"][0].update(values=[0.1, 1.5]), "study point slip_ratio1.5"),
    (lambda d: d["axes"].append({"key": "tire", "values": ["/../../x.yaml"]}), "unknown tire '/../../x.yaml'"),
    (lambda d: d.update(scenario="rolling_ltx_fast", set={"tire_dt_s": 1e-3}), "stability limit of tire michelin"),
    (lambda d: d["set"].update({"terrain_state": "/nonexistent/fields.npz"}), "terrain_state"),
    (lambda d: d["set"].update({"phases.1.duration_s": 30.0}), "study point slip_ratio0"),      # off the grid
])
def test_bad_study_files_are_one_line_errors(repo, tmp_path, capsys, edit, needle):
    data = {"scenario": str(repo / "configs/scenarios/multipass_rigid.yaml"), "set": dict(TINY_SET),
            "axes": [{"key": "drivers.slip_ratio", "values": [0.0, 0.2]}]}
    edit(data)
    path = tmp_path / "bad_study.yaml"
    path.write_text(yaml.safe_dump(data))
    capsys.readouterr()
    assert cli(["sweep", str(path), "--serial", "--out", str(tmp_path / "never")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    assert needle in lines[0], lines[0]
    assert not (tmp_path / "never").exists()


def test_a_scenario_without_vary_and_a_missing_study_are_one_line_errors(repo, tmp_path, capsys):
    assert cli(["sweep", str(repo / "configs/scenarios/multipass_rigid.yaml"), "--out", str(tmp_path / "x")]) == 2
    assert "give --vary" in capsys.readouterr().err
    assert cli(["sweep", "no_such_study", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "study file not found" in err and "thesis_slip" in err and len(err.strip().splitlines()) == 1
    assert cli(["sweep", "thesis_slip", "--workers", "2", "--serial"]) == 2
    assert not (tmp_path / "x").exists()


def test_plan_expands_lists_ranges_zips_repeats_and_filter(repo, tmp_path):
    path = write_study(tmp_path / "plan.yaml", repo, [
        {"key": "drivers.vertical_load_n", "values": [2000, 4000]},
        {"key": "drivers.slip_ratio", "range": {"start": 0.0, "stop": 0.3, "num": 4}},
        {"zip": [{"key": "drivers.slip_angle_deg", "values": [0, 5]},
                 {"key": "drivers.camber_deg", "name": "camber", "values": [0, 1]}]},
    ], repeats=2, filter="not (vertical_load_n == 4000 and slip_ratio > 0.15) and repeat == 0 or slip_ratio == 0")
    plan = st.plan_study(*(st.load_study(path)))
    assert [n for _, n in plan.keys] == ["vertical_load_n", "slip_ratio", "slip_angle_deg", "camber"]
    assert plan.names[-1] == "repeat"
    kept = {(p.values["vertical_load_n"], p.values["slip_ratio"], p.values["slip_angle_deg"], p.values["repeat"])
            for p in plan.points}
    assert (2000, 0.3, 5, 0) in kept and (4000, 0.3, 5, 0) not in kept and (4000, 0.0, 0, 1) in kept
    assert len(plan.points) == 12 + 4        # repeat 0: 16 less 4 at 4000 N above 0.15; repeat 1: slip 0 only
    one = next(p for p in plan.points if p.values["slip_ratio"] == 0.1 and p.values["camber"] == 1)
    assert one.name.startswith("vertical_load_n2000_slip_ratio0.1_slip_angle_deg5_camber1_r")
    drv = one.resolved["phases"][1]["drivers"]
    assert drv["slip_ratio"] == 0.1 and drv["slip_angle_deg"] == 5 and drv["camber_deg"] == 1      # 0.1, not 0.1000..2
    assert len({p.name for p in plan.points}) == len(plan.points)


@pytest.mark.parametrize("value", ["/../../x.yaml", "..", "../..", "a/b c", ".hidden", "x" * 300, "", [1, "/"]])
def test_point_names_stay_one_folder_below_the_study(value):
    name = st.point_names([["tire" + st._name_part(value)], ["tire" + st._name_part(value) + "x"]])[0]
    assert "/" not in name and ".." not in name and not name.startswith(".") and len(name) <= 100
    assert (Path("/study") / name).resolve().parent == Path("/study")


def test_point_names_that_collide_get_a_hash():
    names = st.point_names([["tirea-b"], ["tirea-b"], ["tirec"]], ['"a b"', '"a-b"', '"c"'])
    assert len(set(names)) == 3 and names[2] == "tirec" and names[0].startswith("tirea-b-")
    same = st.point_names([["s0.1"], ["s0.1"]], ["0.1", "0.1"])          # a value given twice
    assert len(set(same)) == 2


# --------------------------------------------------------------------------- results, resume, failures, quick
def stand_in_factory(calls, fail_at=(), interrupt_at=None):
    """A stand-in for engine.study.simulate_point: no Taichi; drawbar pull = 1000 x slip."""
    from terratire.engine import runner

    def simulate(sc, source, resolved):
        drv = sc.phases[-1].drivers
        calls.append(drv.slip_ratio)
        if interrupt_at is not None and len(calls) == interrupt_at:
            raise KeyboardInterrupt
        if drv.slip_ratio in fail_at:
            raise RuntimeError(f"the run diverged at t = 0.1230 s (stand-in, slip {drv.slip_ratio})\nsecond line")
        summary = {"drawbar_pull_n": 1000.0 * drv.slip_ratio, "torque_nm": 1.0, "sinkage_m": 0.01,
                   "soil": sc.soil.name}
        return (runner.Simulated(["t_s"], np.zeros((1, 1)), {}, summary, 0.1, 0.01, 1),
                {"start_s": 0.0, "reused": False})
    return simulate


def test_results_come_as_points_finish_failures_are_recorded_and_reruns_resume(repo, tmp_path, monkeypatch, capsys):
    calls = []
    monkeypatch.setattr(st, "simulate_point", stand_in_factory(calls, fail_at=(0.2,)))
    path = write_study(tmp_path / "slip.yaml", repo, [{"key": "drivers.slip_ratio", "values": [0.0, 0.1, 0.2, 0.3]}])
    out = tmp_path / "out"
    assert cli(["sweep", str(path), "--serial", "--out", str(out)]) == 1       # one point failed
    err = capsys.readouterr().err
    assert "FAILED: RuntimeError: the run diverged at t = 0.1230 s" in err and "1 points failed" in err
    rows = rows_of(out)
    assert [r["status"] for r in rows] == ["ok", "ok", "failed", "ok"] and calls == [0.0, 0.1, 0.2, 0.3]
    assert [r["drawbar_pull_n"] for r in rows] == ["0", "100", "", "300"]
    assert rows[2]["error"] == "RuntimeError: the run diverged at t = 0.1230 s (stand-in, slip 0.2)"
    assert (out / "slip_ratio0.1" / "summary.json").is_file() and not (out / "slip_ratio0.2").exists()
    assert json.loads((out / "slip_ratio0.3" / "meta.json").read_text())["study_point"] == "slip_ratio0.3"
    assert (out / "slip_ratio0.3" / "fields.npz").is_file()
    status = json.loads((out / "slip_ratio0.3" / "status.json").read_text())
    assert status["state"] == "complete" and status["study_point"] == "slip_ratio0.3"
    assert (out / "sweep_curves.png").stat().st_size > 10_000
    # the same study again: nothing runs; --retry-failed runs the failed point alone
    calls.clear()
    assert cli(["sweep", str(path), "--serial", "--out", str(out)]) == 1
    assert calls == [] and "4 of 4 points already finished" in capsys.readouterr().err
    assert cli(["sweep", str(path), "--serial", "--out", str(out), "--retry-failed"]) == 1
    assert calls == [0.2]
    # a point whose run directory was lost runs again; a longer axis runs only its new points
    shutil.rmtree(out / "slip_ratio0.1")
    write_study(path, repo, [{"key": "drivers.slip_ratio", "values": [0.0, 0.1, 0.2, 0.3, 0.4]}])
    calls.clear()
    assert cli(["sweep", str(path), "--serial", "--out", str(out)]) == 1
    assert calls == [0.1, 0.4] and len(rows_of(out)) == 5
    # another study's folder is refused, before anything runs
    other = write_study(tmp_path / "other.yaml", repo, [{"key": "drivers.vertical_load_n", "values": [2000]}])
    assert cli(["sweep", str(other), "--serial", "--out", str(out)]) == 2
    assert "written by another study" in capsys.readouterr().err


def test_point_fields_false_leaves_fields_npz_out(repo, tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(st, "simulate_point", stand_in_factory(calls))
    path = write_study(tmp_path / "nofields.yaml", repo, [{"key": "drivers.slip_ratio", "values": [0.0, 0.1]}],
                       point_fields=False)
    assert cli(["sweep", str(path), "--serial", "--out", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "slip_ratio0.1" / "summary.json").is_file()
    assert not (tmp_path / "out" / "slip_ratio0.1" / "fields.npz").exists()


def test_an_interrupted_study_leaves_a_whole_results_csv_and_resumes(repo, tmp_path, monkeypatch, capsys):
    calls = []
    monkeypatch.setattr(st, "simulate_point", stand_in_factory(calls, interrupt_at=3))
    path = write_study(tmp_path / "slip.yaml", repo, [{"key": "drivers.slip_ratio", "values": [0.0, 0.1, 0.2, 0.3]}])
    out = tmp_path / "out"
    assert cli(["sweep", str(path), "--serial", "--out", str(out)]) in (1, 130)     # the CLI's interrupted code
    assert "interrupted after 2 of 4 points" in capsys.readouterr().err
    assert [r["point"] for r in rows_of(out)] == ["slip_ratio0", "slip_ratio0.1"]
    assert not list(out.glob(".*.tmp"))
    calls.clear()
    monkeypatch.setattr(st, "simulate_point", stand_in_factory(calls))
    assert cli(["sweep", str(path), "--serial", "--out", str(out)]) == 0
    assert calls == [0.2, 0.3] and [r["status"] for r in rows_of(out)] == ["ok"] * 4


def test_string_valued_keys_sweep_and_write_both_csvs(repo, tmp_path, monkeypatch, capsys):
    """Issue 15 section 5: --vary soil=sandy_loam_11,clay_loam ran every point, then crashed."""
    calls = []
    monkeypatch.setattr(st, "simulate_point", stand_in_factory(calls))
    out = tmp_path / "soils"
    rc = cli(["sweep", str(repo / "configs/scenarios/multipass_rigid.yaml"), "--vary", "soil=sandy_loam_11,clay_loam",
              "--vary", "drivers.slip_ratio=0,0.2"] + sum([["--set", o] for o in TINY_OVERRIDES], [])
             + ["--serial", "--out", str(out)])
    assert rc == 0
    rows = rows_of(out)
    assert [(r["soil"], r["slip_ratio"]) for r in rows] == [("sandy_loam_11", "0"), ("sandy_loam_11", "0.2"),
                                                             ("clay_loam", "0"), ("clay_loam", "0.2")]
    with open(out / "sweep.csv", newline="") as fh:
        sweep = list(csv.reader(fh))
    assert sweep[0][:3] == ["soil", "drivers.slip_ratio", "drawbar_pull_n"] and sweep[3][:3] == ["clay_loam", "0", "0"]
    cfg = yaml.safe_load((out / "soilclay_loam_slip_ratio0.2" / "config.yaml").read_text())
    assert cfg["soil"]["name"] == "clay_loam" and cfg["phases"][1]["drivers"]["slip_ratio"] == 0.2
    assert cli(["plot", str(out)]) == 0
    assert "sweep_curves.png" in capsys.readouterr().out


def test_shipped_studies_plan_and_validate(repo):
    names = sorted(p.stem for p in (repo / "configs/studies").glob("*.yaml"))
    assert {"thesis_slip", "thesis_lateral", "thesis_combined", "load_soil_compaction"} <= set(names)
    for name in names:
        plan = st.plan_study(*(st.load_study(name)))
        assert len(plan.points) >= 4
    slip = st.plan_study(*(st.load_study("thesis_slip")))
    loads = sorted({p.values["vertical_load_n"] for p in slip.points})
    slips = sorted({p.values["slip_ratio"] for p in slip.points})
    assert loads == [2000, 4000, 6000] and slips[0] == 0.0 and slips[-1] == 0.8
    assert slip.points[0].resolved["tire"]["name"] == "michelin_ltx_at2"
    assert slip.points[0].resolved["soil"]["name"] == "sandy_loam_11"


# --------------------------------------------------------------------------- rewind, compile once
def _tiny(slip: float):
    from terratire.engine.config import load_scenario

    return load_scenario(str(REPO_SCENARIO), TINY_OVERRIDES + [f"drivers.slip_ratio={slip}"])[0]


REPO_SCENARIO = Path(__file__).resolve().parent.parent / "configs/scenarios/multipass_rigid.yaml"


def _state(sim):
    """Every Taichi field of a wheel run and its state blocks, as host arrays."""
    field_type = importlib.import_module("taichi.lang.field").Field
    blocks = {"run": sim, "tire": sim.tire, "terrain": sim.terrain, "contact": sim.contact,
              "recorder": sim.recorder}
    if getattr(sim.terrain, "fft", None) is not None:
        blocks["fft"] = sim.terrain.fft
    out = {}
    for label, obj in blocks.items():
        for name, value in vars(obj).items():
            if isinstance(value, field_type):
                arr = value.to_numpy()
                for k, v in (arr.items() if isinstance(arr, dict) else [("", arr)]):
                    out[f"{label}.{name}{'.' + k if k else ''}"] = np.asarray(v)
    return out


@pytest.mark.slow
def test_a_rewound_run_equals_a_fresh_one_bit_for_bit_and_compiles_nothing(arch):
    from terratire.engine import backend
    from terratire.engine.simulation import WheelRun, run_wheel

    backend.init(arch, 1, "f64")
    sc0, sc = _tiny(0.0), _tiny(0.2)
    assert st.static_signature(sc0.model_dump(mode="json")) == st.static_signature(sc.model_dump(mode="json"))
    fresh = WheelRun(sc)
    before = _state(fresh)
    ref = run_wheel(sc, sim=fresh)
    sim = WheelRun(sc0)
    run_wheel(sc0, sim=sim)
    sim.rewind(sc)
    after = _state(sim)
    # the state right after rewind is the state right after construction, field by field
    assert set(before) <= set(after)
    assert all(k.split(".")[1].startswith("_") for k in set(after) - set(before))   # scratch made on first use
    differ = [k for k in before if not np.array_equal(before[k], after[k])]
    assert not differ, f"rewind leaves these fields as the last run left them: {differ}"
    n0 = st.kernels_compiled()
    res = run_wheel(sc, sim=sim)
    assert st.kernels_compiled() == n0                     # no kernel compiled or loaded again
    assert res["first_interval"][0] < 0.2 * ref["first_interval"][0]
    assert np.array_equal(res["timeseries"], ref["timeseries"])
    for k in ref["fields"]:
        assert np.array_equal(res["fields"][k], ref["fields"][k]), k
    assert without_timers(res["summary"]) == without_timers(ref["summary"])
    with pytest.raises(ValueError, match="rewind"):
        run_wheel(_tiny(0.1), sim=sim)


def test_static_signature_ignores_drivers_and_outputs_only():
    base = _tiny(0.0).model_dump(mode="json")
    sig = st.static_signature(base)
    same = json.loads(json.dumps(base))
    same["phases"][1]["duration_s"] = 0.4
    same["passes"], same["figures"], same["start_x_m"] = 2, True, 0.1
    assert st.static_signature(same) == sig
    for path, value in [(("soil", "bekker", "n"), 0.777), (("terrain", "spacing_m"), 0.02), (("tire_dt_s",), 1e-4),
                        (("run", "precision"), "f32"), (("coupling", "terrain_dt_s"), 0.004),
                        (("contact", "shear"), False), (("stress", "cutoff"), 0.01)]:
        other = json.loads(json.dumps(base))
        node = other
        for p in path[:-1]:
            node = node[p]
        node[path[-1]] = value
        assert st.static_signature(other) != sig, path


# --------------------------------------------------------------------------- Dask, slow
def _serial_point(out: Path, slip: float, load: float) -> Path:
    from terratire.engine.runner import run_scenario

    run_scenario(str(REPO_SCENARIO), TINY_OVERRIDES + [f"drivers.slip_ratio={slip}", f"drivers.vertical_load_n={load}",
                                                       "figures=false", "vtk=false"], out)
    return out


def assert_same_run(a: Path, b: Path) -> None:
    assert (a / "timeseries.csv").read_text() == (b / "timeseries.csv").read_text()
    assert without_timers(json.loads((a / "summary.json").read_text())) == without_timers(
        json.loads((b / "summary.json").read_text()))
    with np.load(a / "fields.npz") as fa, np.load(b / "fields.npz") as fb:
        assert sorted(fa.files) == sorted(fb.files)
        for k in fa.files:
            assert np.array_equal(fa[k], fb[k]), k


@pytest.mark.slow
def test_local_cluster_equals_serial_runs_compiles_once_per_worker_records_failures_and_resumes(repo, tmp_path):
    """A LocalCluster of 2 processes x 1 thread; f64 at one thread: bit for bit."""
    ref = _serial_point(tmp_path / "ref_a", 0.2, 2000.0)
    _serial_point(tmp_path / "ref_b", 0.0, 4000.0)
    state = tmp_path / "gone_fields.npz"
    shutil.copy(ref / "fields.npz", state)
    path = write_study(tmp_path / "dask.yaml", repo, [
        {"key": "drivers.slip_ratio", "values": [0.0, 0.2]},
        {"key": "drivers.vertical_load_n", "values": [2000.0, 4000.0]},
        {"key": "terrain_state", "name": "state", "values": [None, str(state)]}],
        filter="state == None or (slip_ratio == 0.2 and vertical_load_n == 2000)")
    plan = st.plan_study(*(st.load_study(path)))
    assert len(plan.points) == 5
    state.unlink()                  # valid when planned, gone when its point runs: that point fails
    out = tmp_path / "out"
    res = st.run_study(plan, out, workers=2, threads=1)
    rows = {r["point"]: r for r in rows_of(out)}
    assert len(rows) == 5 and res["ran"] == 5
    bad = [r for r in rows.values() if r["status"] != "ok"]
    assert len(bad) == 1 and "terrain_state" in bad[0]["error"] and "gone_fields.npz" in bad[0]["error"]
    assert_same_run(out / "slip_ratio0.2_vertical_load_n2000_statenull", tmp_path / "ref_a")
    assert_same_run(out / "slip_ratio0_vertical_load_n4000_statenull", tmp_path / "ref_b")
    ok = [r for r in rows.values() if r["status"] == "ok"]
    workers = {r["worker"] for r in ok}
    assert 1 <= len(workers) <= 2
    # each worker compiles the shape once: every other point of a worker compiles nothing
    # (counted, not timed: with Taichi's offline cache warm the first point is quick too)
    for w in workers:
        compiled = sorted(int(r["kernels_compiled"]) > 0 for r in ok if r["worker"] == w)
        assert compiled == [False] * (len(compiled) - 1) + [True]
    assert (out / "sweep_curves.png").is_file() and (out / "sweep_map.png").is_file()
    assert (out / "sweep_risk.png").is_file()
    with np.load(out / "steady_series.npz") as f:
        cols = list(f["columns"])
        assert len(f["points"]) == 4 and "t_s" in cols
        series = f["p_slip_ratio0.2_vertical_load_n2000_statenull"]
        ts = np.loadtxt(out / "slip_ratio0.2_vertical_load_n2000_statenull" / "timeseries.csv", delimiter=",",
                        skiprows=1)
        assert 0 < len(series) < len(ts) and np.array_equal(series, ts[-len(series):])     # the steady window
    again = st.run_study(plan, out, workers=2, threads=1)
    assert again["ran"] == 0 and again["skipped"] == 5


@pytest.mark.slow
def test_ctrl_c_on_a_local_cluster_study_leaves_consistent_results_and_the_rerun_resumes(repo, tmp_path):
    path = write_study(tmp_path / "long.yaml", repo, [{"key": "drivers.slip_ratio", "range": {
        "start": 0.0, "stop": 0.7, "num": 8}}])
    data = yaml.safe_load(path.read_text())
    data["set"].update({"phases.1.duration_s": 1.0, "phases.1.drivers.forward_speed_m_s": 0.3})
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "terratire", "sweep", str(path), "--workers", "2", "--threads", "1", "--out", str(out)]
    # SIGINT back to its default in the child: a shell's background job (a CI script run
    # with &) starts with SIGINT ignored, and Python then never raises KeyboardInterrupt
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        # generous: two worker processes start, compile and run two points while the other
        # test process loads the second core (240 s was too short on a slower CI machine)
        deadline = time.time() + 600
        while time.time() < deadline and not ((out / "results.csv").is_file() and len(rows_of(out)) >= 2):
            time.sleep(0.2)
        assert (out / "results.csv").is_file(), proc.stderr.read() if proc.poll() is not None else "no results"
        os.killpg(proc.pid, signal.SIGINT)                  # as a terminal's Ctrl-C: the whole group
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode != 0 and "interrupted after" in err, err
    rows = rows_of(out)
    assert 2 <= len(rows) < 8 and all(r["status"] == "ok" for r in rows)
    assert all((out / r["point"] / "summary.json").is_file() for r in rows)
    done = len(rows)
    rerun = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{done} of 8 points already finished" in rerun.stderr
    assert len(rows_of(out)) == 8


@pytest.mark.slow
def test_scheduler_flag_runs_on_a_scheduler_and_worker_started_apart(repo, tmp_path):
    dask = shutil.which("dask", path=str(Path(sys.executable).parent)) or shutil.which("dask")
    assert dask, "the dask command-line tools come with dask[distributed]"
    sfile = tmp_path / "scheduler.json"
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(sfile)], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, start_new_session=True)]
    try:
        deadline = time.time() + 60
        while not sfile.is_file() and time.time() < deadline:
            time.sleep(0.2)
        address = json.loads(sfile.read_text())["address"]
        procs.append(subprocess.Popen([dask, "worker", address, "--nthreads", "1", "--nworkers", "1",
                                       "--no-dashboard"], env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, start_new_session=True))
        from distributed import Client

        with Client(address, timeout="30s") as c:
            c.wait_for_workers(1, timeout=60)
        path = write_study(tmp_path / "remote.yaml", repo, [{"key": "drivers.slip_ratio", "values": [0.0, 0.1, 0.2]}])
        out = tmp_path / "out"
        assert cli(["sweep", str(path), "--scheduler", address, "--threads", "1", "--out", str(out)]) == 0
        rows = rows_of(out)
        assert [r["status"] for r in rows] == ["ok"] * 3 and len({r["worker"] for r in rows}) == 1
        assert sorted(int(r["kernels_compiled"]) > 0 for r in rows) == [False, False, True]
        assert cli(["sweep", str(path), "--scheduler", "tcp://127.0.0.1:1", "--out", str(tmp_path / "x")]) == 2
    finally:
        for p in reversed(procs):
            os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)


def test_docs_studies_md_key_tables_match_the_models(repo):
    """docs/studies.md's key tables come from the study models (python -m terratire.engine.study).
    Read from the checkout: an installed package carries no docs/."""
    text = (repo / "docs" / "studies.md").read_text(encoding="utf-8")
    assert st.docs_text(text) == text, "run python -m terratire.engine.study"
    for model in (st.Study, st.Axis, st.Range):
        assert all(f.description for f in model.model_fields.values())


def test_an_inline_base_scenario_resolves_names_beside_the_study_file(repo, tmp_path):
    scenario = yaml.safe_load((repo / "configs/scenarios/multipass_rigid.yaml").read_text())
    shutil.copy(repo / "configs/tires/rigid_1372x305.yaml", tmp_path / "my_wheel.yaml")
    scenario["tire"] = "my_wheel.yaml"                      # beside the study file, not the cwd
    path = tmp_path / "inline.yaml"
    path.write_text(yaml.safe_dump({"scenario": scenario, "set": TINY_SET,
                                    "axes": [{"key": "soil", "values": ["sandy_loam_11", "clay_loam"]}]}))
    plan = st.plan_study(*st.load_study(path))
    assert [p.name for p in plan.points] == ["soilsandy_loam_11", "soilclay_loam"]
    assert plan.points[1].resolved["soil"]["name"] == "clay_loam"
    assert plan.points[0].resolved["tire"]["name"] == "rigid_1372x305"
    scenario["terrain"]["spacing_m"] = -1.0
    path.write_text(yaml.safe_dump({"scenario": scenario, "axes": [{"key": "passes", "values": [1]}]}))
    with pytest.raises(ConfigError, match=r"inline.yaml: scenario: terrain.spacing_m"):
        st.plan_study(*st.load_study(path))


def test_steady_series_keeps_a_point_without_rows_as_an_empty_table_and_warns_nothing(tmp_path):
    """A point too short for one recorded row has only its time series' header: its table in
    steady_series.npz is empty with the header's columns (NumPy's loadtxt used to warn "input
    contained no data" for it), and a point with rows keeps those in its steady window."""
    import warnings

    from terratire.engine.study import write_steady_series

    for name, rows in (("short", ""), ("long", "0.1,1.0\n0.2,2.0\n0.3,3.0\n")):
        d = tmp_path / name
        d.mkdir()
        (d / "summary.json").write_text(json.dumps({"window_s": [0.15, 0.3]}))
        (d / "timeseries.csv").write_text("t_s,fx_n\n" + rows)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        write_steady_series(tmp_path, ["short", "long"])
    with np.load(tmp_path / "steady_series.npz") as f:
        assert list(f["columns"]) == ["t_s", "fx_n"] and list(f["points"]) == ["short", "long"]
        assert f["p_short"].shape == (0, 2)
        assert f["p_long"].tolist() == [[0.2, 2.0], [0.3, 3.0]]
