"""Soak: a minute of simulated rolling holds its memory flat (issue 15, section 6).

A rigid wheel with the subsoil grid on (one soil: stress, compaction, displacement) rolls
slowly for 60 s of simulated time in six 10 s phases.  The resident set size is sampled
at every phase's end (where the run reads its error word); past the first phase, which
compiles the kernels, it may grow only by what the time series itself holds.
"""
import numpy as np
import pytest

from terratire.engine import backend, simulation
from terratire.engine.config import load_scenario
from terratire.engine.simulation import WheelRun

pytestmark = pytest.mark.slow


def rss_mb() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def test_a_minute_of_rolling_holds_memory_flat(repo, monkeypatch):
    roll = [{"name": f"roll{k}", "duration_s": 10.0, "drivers": {"forward_speed_m_s": 0.04}} for k in range(6)]
    overrides = ["passes=1", "terrain.spacing_m=0.04", "terrain.cells_per_column=5", "terrain.length_m=3.6",
                 "figures=false", "vtk=false", "steady_window_s=5.0", "run.threads=1",
                 "phases=" + str([{"name": "settle", "duration_s": 0.3,
                                   "drivers": {"forward_speed_m_s": 0.0, "slip_ratio": 0.0}}] + roll)]
    sc, _ = load_scenario(repo / "configs/scenarios/multipass_rigid.yaml", overrides)
    backend.init("cpu", 1, "f32")
    samples = []
    original = WheelRun.check_health

    def sampled(self):
        original(self)
        samples.append((self.t, rss_mb()))

    monkeypatch.setattr(WheelRun, "check_health", sampled)
    run = WheelRun(sc)
    res = run.run()
    assert res["sim_time_s"] == pytest.approx(60.3, abs=0.01)
    after_first = [rss for t, rss in samples if t >= 10.3 - 1e-9]
    assert len(after_first) >= 100, samples
    rows_bytes = len(simulation.WHEEL_COLUMNS) * 8 * res["timeseries"].shape[0]
    growth = max(after_first) - after_first[0]
    # past the first 10 s: the time series' own rows (float64 on the host) and 8 MB of slack
    print(f"soak: RSS {after_first[0]:.1f} MB at 10 s, growth {growth:.2f} MB over 50 s, "
          f"rows {rows_bytes / 2**20:.2f} MB")
    assert growth < rows_bytes / 2**20 + 8.0, (growth, samples)
    assert np.all(np.isfinite(res["timeseries"]))
