"""engine.backend.pin_workers: taichi's CPU pool workers bound one to each allowed CPU when
they are as many as those CPUs, and the threads bound are the ones that run parallel work."""
import os
import sys

import pytest

LINUX = sys.platform.startswith("linux") and hasattr(os, "sched_setaffinity")


def _allowed():
    return sorted(os.sched_getaffinity(0))


def _bound_threads(among):
    """{thread id: its CPU} for the threads of ``among`` bound to exactly one CPU."""
    out = {}
    for t in among:
        try:
            cpus = os.sched_getaffinity(int(t))
        except OSError:
            continue
        if len(cpus) == 1:
            out[int(t)] = next(iter(cpus))
    return out


def _run_ns(tid: int) -> int:
    with open(f"/proc/self/task/{tid}/schedstat") as f:
        return int(f.read().split()[0])


@pytest.mark.skipif(not LINUX or len(os.sched_getaffinity(0)) < 2, reason="needs Linux and two CPUs or more")
def test_the_bound_threads_are_the_workers_that_run_a_parallel_kernel(monkeypatch):
    """As many threads as CPUs: each worker bound to its own CPU, the main thread left as it
    was, and the bound threads are the ones doing a parallel kernel's work (each runs for a
    good part of it: a wrong pick, a compile or cache thread, would not run at all)."""
    import taichi as ti

    from terratire.engine import backend

    monkeypatch.delenv(backend.PIN_ENV, raising=False)
    allowed = _allowed()
    main_before = os.sched_getaffinity(0)
    before = backend._threads_now()
    info = backend.init("cpu", len(allowed), "f32")
    assert info.pinned_cpus == tuple(allowed)
    assert os.sched_getaffinity(0) == main_before
    # the threads this init started (an earlier init's idle workers may live on beside them)
    bound = _bound_threads(backend._threads_now() - before)
    assert sorted(bound.values()) == allowed

    x = ti.field(ti.f32, 64 * 1024)

    @ti.kernel
    def busy(rounds: ti.i32):
        for i in x:
            v = x[i]
            for _ in range(rounds):
                v = ti.sin(v) + 0.1
            x[i] = v

    busy(1)
    started = backend._threads_now() - before
    ran0 = {t: _run_ns(t) for t in started}
    busy(200 * len(allowed))                    # about 0.2 s of work per CPU
    ran = {t: (_run_ns(t) - ran0[t]) * 1e-9 for t in started}
    total = sum(ran.values())
    # each bound thread did a good part of the work, and together nearly all of what the
    # threads this init started did (a compile or cache thread does none of it)
    assert all(ran[t] > 0.25 * total / len(allowed) for t in bound), ran
    assert sum(ran[t] for t in bound) > 0.9 * total, ran
    backend.init("cpu", 1, "f32")


@pytest.mark.skipif(not LINUX or len(os.sched_getaffinity(0)) < 2, reason="needs Linux and two CPUs or more")
def test_fewer_workers_than_cpus_or_the_switch_off_bind_nothing(monkeypatch):
    from terratire.engine import backend

    allowed = _allowed()
    monkeypatch.delenv(backend.PIN_ENV, raising=False)
    assert backend.init("cpu", 1, "f32").pinned_cpus == ()
    assert backend.init("cpu", len(allowed) + 1, "f32").pinned_cpus == ()
    monkeypatch.setenv(backend.PIN_ENV, "0")
    before = backend._threads_now()
    assert backend.init("cpu", len(allowed), "f32").pinned_cpus == ()
    started = backend._threads_now() - before
    assert len(started) >= len(allowed) and _bound_threads(started) == {}
    backend.init("cpu", 1, "f32")


def test_pin_workers_refuses_what_it_cannot_do_safely(monkeypatch):
    """No binding for one worker, for a count other than the CPUs allowed, or with fewer
    threads started than workers; nothing is called on the OS then."""
    from terratire.engine import backend

    calls = []
    monkeypatch.delenv(backend.PIN_ENV, raising=False)
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1, 2, 3}, raising=False)
    monkeypatch.setattr(os, "sched_setaffinity", lambda tid, cpus: calls.append((tid, set(cpus))), raising=False)
    assert backend.pin_workers([10, 11, 12, 13], 1) == ()
    assert backend.pin_workers([10, 11, 12, 13, 14], 2) == ()
    assert backend.pin_workers([10, 11, 12], 4) == ()
    assert backend.pin_workers([10, 11, 12, 20, 21, 30], 4) == ()       # ids not consecutive
    monkeypatch.setenv(backend.PIN_ENV, "off")
    assert backend.pin_workers([13, 14, 15, 16], 4) == ()
    monkeypatch.delenv(backend.PIN_ENV)
    assert calls == []
    # four workers, the newest four of the threads started, in id order onto the CPUs
    assert backend.pin_workers([14, 10, 11, 12, 13, 15, 16], 4) == (0, 1, 2, 3)
    assert calls == [(13, {0}), (14, {1}), (15, {2}), (16, {3})]

    # binding refused for the third worker: the two bound first are let go again
    calls.clear()

    def refuse_third(tid, cpus):
        if tid == 15 and len(cpus) == 1:
            raise PermissionError("not allowed")
        calls.append((tid, set(cpus)))
    monkeypatch.setattr(os, "sched_setaffinity", refuse_third, raising=False)
    assert backend.pin_workers([13, 14, 15, 16], 4) == ()
    assert calls == [(13, {0}), (14, {1}), (13, {0, 1, 2, 3}), (14, {0, 1, 2, 3})]
