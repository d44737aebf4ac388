"""The runner's one registry of scenario kinds, its typed result, the summary screen of every
kind, shipped scenarios by name, and the tests' own kernel cache."""
import os
from pathlib import Path

import pytest
import yaml

from terratire.cli import main as cli
from terratire.engine import config
from terratire.engine.runner import KINDS, RunResult, run_scenario

# One quick case per scenario kind: a shipped scenario and the --set overrides that make it
# run in a few seconds.
QUICK = {
    "plate_load": ("plate_load", ["terrain.length_m=0.8", "terrain.width_m=0.8", "terrain.spacing_m=0.04",
                                  "terrain.depth_m=0.4", "terrain.cells_per_column=10", "dt_s=0.05",
                                  "load.peak_pressures_pa=[60e3,90e3]", "load.ramp_s=0.5", "load.hold_s=0.1",
                                  "load.rest_s=0.1", "plate.sizes_m=[0.08,0.16]"]),
    "static_load": ("static_load_ltx", []),          # as shipped: two static solves, a second or two
    "wheel": ("multipass_rigid", ["passes=2", "coupling.terrain=false", "phases.0.duration_s=0.2",
                                  "phases.1.duration_s=0.4", "steady_window_s=0.2", "vtk=false"]),
}
# what each kind's lines of the summary screen must name
NEEDLES = {"plate_load": ("plate 80 mm: max sinkage", "plate 160 mm", "Bekker fit: n"),
           "static_load": ("5128 N: deflection", "11022 N: deflection", "vertical stiffness", "wall/sim n/a"),
           "wheel": ("drawbar pull", "sinkage", "per pass: 1: DP", "tire dt", "after the first interval")}


def shipped_kinds():
    return {yaml.safe_load(p.read_text())["kind"] for p in (config.CONFIG_ROOT / "scenarios").glob("*.yaml")}


def test_one_registry_holds_every_kind():
    """Every kind a scenario can declare, and every shipped one, has its runner entry and a quick case here."""
    assert set(KINDS) == set(config.SCENARIO_KINDS) == set(QUICK) == set(NEEDLES)
    assert shipped_kinds() <= set(KINDS)
    for name, kind in KINDS.items():
        assert kind.name == name and callable(kind.simulate) and callable(kind.plot) and callable(kind.screen)


@pytest.mark.parametrize("kind", [pytest.param(k, marks=pytest.mark.slow) if k != "static_load" else k
                                  for k in sorted(QUICK)])
def test_summary_screen_of_every_kind(kind, tmp_path, capsys, monkeypatch):
    """``terratire run`` without --quiet prints the screen for each kind (static_load ended in a
    traceback: it has no simulated time, so no wall/sim ratio).  Run by name from a folder
    outside the checkout."""
    name, overrides = QUICK[kind]
    monkeypatch.chdir(tmp_path)
    rc = cli(["run", name, "--out", str(tmp_path / "run"), *sum((["--set", s] for s in overrides), [])])
    out, err = capsys.readouterr()
    assert rc == 0, err
    lines = out.strip().splitlines()
    assert lines[0].startswith(f"terratire {kind} on ") and lines[0].endswith(": done")
    assert "wall/sim" in lines[1] and lines[-1].startswith(f"  files in {tmp_path / 'run'}: ")
    for needle in NEEDLES[kind]:
        assert needle in out, needle
    assert "summary.json" in lines[-1] and "meta.json" in lines[-1]


def test_run_scenario_returns_a_typed_result(repo, tmp_path):
    res = run_scenario("static_load_ltx", ["tire.masses_per_plane=36", "loads_n=[3000,6000]",
                                           "measured_deflection_m=[0.015,0.029]", "figures=false"], tmp_path / "s")
    assert isinstance(res, RunResult)
    assert res.kind == "static_load" and res.run_dir == tmp_path / "s"
    assert res.meta["scenario"] == "static_load" and res.meta["real_time_factor"] is None
    assert res.columns == (tmp_path / "s" / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert res.timeseries.shape == (2, len(res.columns))
    assert res.summary["loads"][1]["load_n"] == 6000.0
    assert {"config.yaml", "timeseries.csv", "fields.npz", "summary.json", "meta.json"} <= set(res.files)
    assert not hasattr(res, "__getitem__")        # no string-keyed dict carrying live simulation objects


@pytest.mark.parametrize("given", ["rolling_ltx", "rolling_ltx.yaml", "configs/scenarios/rolling_ltx.yaml"])
def test_a_shipped_scenario_is_found_by_name_from_any_folder(repo, tmp_path, monkeypatch, given):
    monkeypatch.chdir(tmp_path)
    shipped = config.CONFIG_ROOT / "scenarios" / "rolling_ltx.yaml"
    assert config.scenario_path(given) == shipped
    sc, resolved = config.load_scenario(given, ["drivers.slip_ratio=0.2"])
    assert sc.kind == "wheel" and resolved == config.load_scenario(shipped, ["drivers.slip_ratio=0.2"])[1]


def test_a_file_that_exists_wins_over_a_shipped_name(repo, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "rolling_ltx.yaml").write_text((config.CONFIG_ROOT / "scenarios" / "plate_load.yaml").read_text())
    assert config.load_scenario("rolling_ltx.yaml")[0].kind == "plate_load"
    assert config.scenario_path("rolling_ltx") == config.CONFIG_ROOT / "scenarios" / "rolling_ltx.yaml"
    for missing in ("no_such_scenario", "configs/scenarios/no_such.yaml", str(tmp_path / "rolling_ltx")):
        with pytest.raises(config.ConfigError, match="file not found"):
            config.load_scenario(missing)
    assert cli(["run", "no_such_scenario"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no_such_scenario" in err[0]


def test_tests_compile_into_their_own_kernel_cache(repo, tmp_path, monkeypatch):
    """The tests' kernels go to a cache of their own (conftest: per user, shared by clones,
    outside the checkout and outside ~/.cache/taichi), and the library keeps
    Taichi's own cache policy: it no longer raises the 100 MB cap; TERRATIRE_TI_CACHE_DIR
    moves its kernels to a folder of their own."""
    import taichi as ti

    from terratire.engine import backend

    backend.init("cpu", 1, "f64")
    cfg = ti.lang.impl.current_cfg()
    tests_cache = Path(cfg.offline_cache_file_path).resolve()
    assert cfg.offline_cache
    assert not tests_cache.is_relative_to((Path.home() / ".cache" / "taichi").resolve())   # not the user's
    if not os.environ.get("TERRATIRE_TEST_KERNEL_CACHE"):        # per user, so clones share it
        assert tests_cache.parts[-2:] == ("terratire", "test-kernels")
        assert not tests_cache.is_relative_to(repo.resolve())
    monkeypatch.delenv("TI_OFFLINE_CACHE_MAX_SIZE_OF_FILES")
    monkeypatch.setenv("TERRATIRE_TI_CACHE_DIR", str(tmp_path / "kernels"))
    backend.init("cpu", 1, "f64")
    cfg = ti.lang.impl.current_cfg()
    assert cfg.offline_cache_max_size_of_files == 100 * 1024 * 1024           # Taichi's default
    assert Path(cfg.offline_cache_file_path) == tmp_path / "kernels"


def test_frozen_gc_freezes_what_exists_collects_new_garbage_and_keeps_a_callers_freeze():
    """engine.simulation.frozen_gc: inside, the process's existing objects sit in the frozen
    generation, a reference cycle made inside is still collected, the function it yields
    freezes the objects made since, and at the end nothing stays frozen, except what a
    caller froze before it."""
    import gc
    import weakref

    from terratire.engine.simulation import frozen_gc

    class Node:
        pass

    assert gc.get_freeze_count() == 0
    with frozen_gc() as freeze_new:
        before = gc.get_freeze_count()
        assert before > 1000
        a, b = Node(), Node()
        a.other, b.other = b, a
        gone = weakref.ref(a)
        del a, b
        gc.collect()
        assert gone() is None
        kept = [Node() for _ in range(50)]
        freeze_new()
        assert gc.get_freeze_count() >= before + 50
    assert gc.get_freeze_count() == 0
    gc.freeze()
    try:
        outer = gc.get_freeze_count()
        with frozen_gc():
            pass
        assert gc.get_freeze_count() >= outer > 0
    finally:
        gc.unfreeze()
    del kept


def test_the_wheel_run_loop_runs_frozen_and_unfreezes_at_its_end_even_after_an_error(monkeypatch):
    """WheelRun.run runs its intervals inside frozen_gc, the objects of its first interval
    (compilation) frozen too, and an interval's error leaves nothing frozen."""
    import gc

    from terratire.engine import backend, simulation
    from terratire.engine.config import load_scenario

    small = ["passes=1", "phases.0.duration_s=0.02", "phases.1.duration_s=0.02", "terrain.spacing_m=0.05",
             "terrain.cells_per_column=10", "snapshot_times_s=[]", "figures=false", "vtk=false",
             "run.threads=1", "run.precision=f64"]
    sc, _ = load_scenario("multipass_rigid", small)
    backend.init("cpu", 1, "f64")
    sim = simulation.WheelRun(sc)
    counts = []
    interval = sim.interval

    def counting(*args):
        counts.append(gc.get_freeze_count())
        if len(counts) == 3 and sim.fail:
            raise RuntimeError("a fault in interval 3")
        return interval(*args)

    sim.interval, sim.fail = counting, False
    sim.run()
    assert len(counts) >= 3 and all(c > 1000 for c in counts)
    assert counts[1] > counts[0]                 # the first interval's new objects frozen after it
    assert gc.get_freeze_count() == 0
    sim.rewind(sc)
    counts.clear()
    sim.fail = True
    with pytest.raises(RuntimeError, match="interval 3"):
        sim.run()
    assert gc.get_freeze_count() == 0
