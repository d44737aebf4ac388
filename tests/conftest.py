"""Shared fixtures: a fresh Taichi runtime per test (CPU by default, f64 unless asked).

``--backend cuda`` runs the same suite on a GPU (enable_fallback=False in the backend,
so a CUDA run never silently falls back to the CPU).
"""
import os
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("TI_LOG_LEVEL", "error")
REPO = Path(__file__).resolve().parent.parent

# The tests compile their kernels into a pinned cache of their own (as STYLE.md asks), never
# into the user's ~/.cache/taichi: every grid shape and option set of the suite compiles its
# own kernels, about 160 MB, which would evict the user's (Taichi trims its cache least
# recently used past 100 MB).  The cache is per user, not per checkout
# (TERRATIRE_TEST_KERNEL_CACHE moves it): Taichi keys a kernel by its code and compile
# options, so a fresh clone, as CI's .ci/run makes, loads what an earlier clone compiled
# instead of compiling it again, and compiling is most of a cold suite's time.  Delete it at
# will (and an old clone's .taichi_cache/tests).  Set in the environment before any ti.init,
# so worker processes (sweep --jobs) and CLI runs in the tests inherit it; 512 MB so that
# the suite never trims its own kernels.  No version check either: it writes
# ~/.cache/taichi/version_info.
def _test_kernel_cache() -> Path:
    if os.environ.get("TERRATIRE_TEST_KERNEL_CACHE"):      # absolute: CI's wheel tests run elsewhere
        return Path(os.environ["TERRATIRE_TEST_KERNEL_CACHE"]).expanduser().resolve()
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "terratire" / "test-kernels"


TEST_KERNEL_CACHE = _test_kernel_cache()
os.environ["TI_OFFLINE_CACHE_FILE_PATH"] = str(TEST_KERNEL_CACHE)
os.environ["TI_OFFLINE_CACHE_MAX_SIZE_OF_FILES"] = str(512 * 1024 * 1024)
os.environ["TI_SKIP_VERSION_CHECK"] = "ON"
os.environ.pop("TERRATIRE_TI_CACHE_DIR", None)      # would override the path above
# The suite compiles without Taichi's control-flow optimisation (as the CLI's --quick-compile):
# a wheel run's interval then compiles as two smaller kernels, about 5x faster, and compiling
# kernel variants is most of the suite's time on 2 cores; the results are the same to rounding
# and every comparison in the suite is between runs of one configuration (the one-launch
# interval is compared with the two-launch one in tests/test_fast_update_plans.py).  The shipped
# default (optimisation on) still runs in CI: the README's main job, and the wheel-install's
# main job.  TI_CFG_OPTIMIZATION=1 runs the suite with it.
os.environ.setdefault("TI_CFG_OPTIMIZATION", "0")


def pytest_addoption(parser):
    parser.addoption("--backend", default="cpu", choices=["cpu", "cuda"], help="Taichi arch for the tests")


@pytest.fixture
def arch(request):
    return request.config.getoption("--backend")


@pytest.fixture
def ti64(arch):
    """Fresh runtime in f64."""
    from terratire.engine import backend

    return backend.init(arch, 2, "f64")


@pytest.fixture
def ti32(arch):
    """Fresh runtime in f32."""
    from terratire.engine import backend

    return backend.init(arch, 2, "f32")


@pytest.fixture
def assert_same_state():
    """``assert_same_state(a, b)``: two ``{name: field.to_numpy()}`` records of Taichi
    fields (engine.checkpoint.state_fields; a struct field's record is a dict of its members)
    hold the same names and the same bits."""
    def check(a, b):
        assert a.keys() == b.keys()
        for name, value in a.items():
            if isinstance(value, dict):
                assert value.keys() == b[name].keys(), name
                for member, v in value.items():
                    assert np.array_equal(b[name][member], v), (name, member)
            else:
                assert np.array_equal(b[name], value), name
    return check


@pytest.fixture(scope="session")
def repo():
    return REPO


# the main job shortened: 24 masses a plane, a 2 m grid, 0.05 s of settling, 0.15 s of
# rolling (one soil, the fast update with its coarse bands)
SHORT_MAIN_JOB = ["tire.masses_per_plane=24", "terrain.length_m=2.0", "phases.0.duration_s=0.05",
                  "phases.1.duration_s=0.15"]


@pytest.fixture
def run_short_main_job():
    """``run_short_main_job(before=None, **wheel_run_options)``: a new WheelRun of the
    shortened main job (SHORT_MAIN_JOB, one scenario object for every call of the test),
    placed and run interval by interval through its phases on the current backend;
    ``before(run)``, if given, is called on the new run before it is placed (to swap a part
    for a comparison).  Returns the run."""
    from terratire.engine.config import load_scenario
    from terratire.engine.drivers import apply_drivers
    from terratire.engine.simulation import WheelRun

    sc, _ = load_scenario("rolling_ltx", SHORT_MAIN_JOB)

    def run_it(before=None, **wheel_run_options):
        run = WheelRun(sc, **wheel_run_options)
        if before is not None:
            before(run)
        run.place(sc.phases[0].drivers)
        for ph in sc.phases:
            apply_drivers(run.tire, ph.drivers)
            for _ in range(int(round(ph.duration_s / run.steps["terrain_dt"]))):
                run.interval(0, ph.drivers)
        return run
    return run_it
