"""Loops whose items are dealt to the CPU's threads in turn (kernels.spread).

The mapping against taichi 1.7.4's static split of a CPU range-for (thread t of T runs the
iterations [t B, (t + 1) B), B = max(ceil(N / T), 512)): every item once, thread t's items
t, t + T, ...; and the fast update, whose columns, coarse nodes and berm lines use it, gives
the same soil on two threads as on one.
"""
import numpy as np
import pytest
import taichi as ti

from terratire.kernels import spread as sp


def taichi_blocks(n_iterations: int, threads: int):
    """The iterations each thread runs under taichi 1.7.4's split (make_cpu_multithreaded_range_for)."""
    block = max(-(-n_iterations // threads), sp.TAICHI_CPU_MIN_BLOCK)
    return [range(t * block, min((t + 1) * block, n_iterations)) for t in range(threads)]


@pytest.mark.parametrize("threads", [2, 3, 4, 8])
def test_every_item_once_and_thread_t_gets_items_t_plus_multiples_of_the_threads(ti32, threads):
    counts = [0, 1, 5, 511, 512, 513, 1024, 1500, 4099]
    n_max = max(counts)
    item = ti.field(ti.i32, 8 * n_max + 8 * sp.TAICHI_CPU_MIN_BLOCK)
    n_range = ti.field(ti.i32, ())

    @ti.kernel
    def deal(n: ti.i32):
        ti.loop_config(serialize=True)
        for _ in range(1):
            n_range[None] = sp.func_range(n, threads)
            for m in range(sp.func_range(n, threads)):
                item[m] = sp.func_item(m, n, threads)

    for n in counts:
        deal(n)
        total = int(n_range[None])
        assert total == threads * max(-(-n // threads), sp.TAICHI_CPU_MIN_BLOCK)
        got = item.to_numpy()[:total]
        blocks = taichi_blocks(total, threads)
        assert sum(len(b) for b in blocks) == total
        seen = []
        for t, block in enumerate(blocks):
            mine = got[block.start:block.stop]
            real = mine[mine < n]
            assert np.all(real % threads == t), (n, t)
            assert np.all(np.diff(real) == threads), (n, t)
            assert np.all(mine[len(real):] == n), (n, t)        # the rest: none, at the end
            seen.extend(real.tolist())
        assert sorted(seen) == list(range(n)), n


def test_one_thread_is_the_plain_loop(ti32):
    item = ti.field(ti.i32, 700)

    @ti.kernel
    def deal(n: ti.i32):
        for m in range(sp.func_range(n, 1)):
            item[m] = sp.func_item(m, n, 1)

    deal(700)
    assert np.array_equal(item.to_numpy(), np.arange(700))


def test_the_worker_loop_has_one_worker_per_thread_and_they_run_at_once(ti32):
    """func_spread_range / func_spread_item over as many items as threads, as the pipelined
    interval deals its workers (kernels.wheel_interval), on the two threads of ti32:
    workers 0 and 1, once each, at the same time (worker 0 waits for worker 1's mark,
    bounded); there the tire runs on worker 0 while worker 1 takes rows.  Until 2026-12-24
    a helper of its own gave that loop a range of 1 (a ti.static assignment inside a
    ti.static if), and the second worker never ran."""
    if not sp.on_cpu():
        pytest.skip("the worker loop splits only on the CPU")
    threads = sp.cpu_threads()
    assert threads == 2
    n_range = ti.field(ti.i32, ())
    runs = ti.field(ti.i32, 4)
    mark = ti.field(ti.i32, ())
    saw_mark = ti.field(ti.i32, ())

    @ti.kernel
    def workers(spin_limit: ti.i32):
        n_range[None] = sp.func_spread_range(threads)
        mark[None] = 0
        for m in range(sp.func_spread_range(threads)):
            w = sp.func_spread_item(m, threads)
            if w < threads:
                ti.atomic_add(runs[w], 1)
            if w == 1:
                ti.atomic_add(mark[None], 1)
            if w == 0:
                k = 0
                while ti.atomic_add(mark[None], 0) == 0 and k < spin_limit:
                    k += 1
                saw_mark[None] = ti.atomic_add(mark[None], 0)

    workers(1 << 27)
    assert n_range[None] == threads * sp.TAICHI_CPU_MIN_BLOCK
    assert runs.to_numpy().tolist() == [1, 1, 0, 0]
    assert saw_mark[None] == 1


@pytest.mark.slow
def test_the_fast_update_on_two_threads_is_the_one_threads_soil_bit_for_bit():
    """The fused fast update's columns, coarse nodes and berm lines, dealt to two threads in
    turn, give every field as one thread does: a column, a node row and a berm line each have
    one writer, so an item dealt twice or not at all would show.  Only the running totals,
    sums of the threads' parts, may differ in their last bits."""
    from terratire.engine import backend
    from terratire.engine.config import load_scenario
    from terratire.engine.drivers import apply_drivers
    from terratire.engine.simulation import WheelRun

    out = []
    for threads in (1, 2):
        backend.init("cpu", threads, "f32")
        sc, _ = load_scenario("rolling_ltx", ["tire.masses_per_plane=24", "terrain.length_m=2.0",
                                              "phases.0.duration_s=0.05", "phases.1.duration_s=0.15"])
        run = WheelRun(sc)
        assert any(b.c > 1 for b in run.terrain.bands)
        run.place(sc.phases[0].drivers)
        for ph in sc.phases:
            apply_drivers(run.tire, ph.drivers)
            for _ in range(int(round(ph.duration_s / run.steps["terrain_dt"]))):
                run.interval(0, ph.drivers)
        out.append((run.terrain.fields(), run.terrain.totals_host()))
    (one, t_one), (two, t_two) = out
    for key in ("density", "sigma_z_max", "energy", "energy_plastic", "power", "surface_height", "cell_depth",
                "displaced", "berm", "displacement_work"):
        assert np.array_equal(one[key], two[key]), key
    assert one["displaced"].max() > 0.0 and np.abs(one["density_change"]).max() > 0.0
    assert t_two["energy_j"] == pytest.approx(t_one["energy_j"], rel=1e-5)
