"""engine.backend.PreparedLaunch: a kernel launched past taichi's per-call template lookup
gives what the plain call gives, and follows a change of its template arguments."""
import numpy as np
import pytest


def test_prepared_launch_is_the_plain_call_and_follows_new_template_arguments(ti32):
    """Scalars change every call and stay on the direct path; another field as a template
    argument goes through the kernel's own call once (its instance), and the field the
    earlier calls wrote is left alone.  A launch that kept the first instance would write
    ``a`` again on the third call."""
    import taichi as ti

    from terratire.engine.backend import PreparedLaunch

    @ti.kernel
    def axpy(dst: ti.template(), src: ti.template(), scale: float, offset: ti.i32, negate: ti.template()):
        for i in dst:
            dst[i] = dst[i] + (-1.0 if ti.static(negate) else 1.0) * scale * src[i] + offset

    n = 16
    src, a, b, a_plain = (ti.field(ti.f32, n) for _ in range(4))
    src.from_numpy(np.arange(n, dtype=np.float32))
    launch = PreparedLaunch(axpy)
    plain_calls = []
    kernel = launch.kernel
    launch.kernel = lambda *args: (plain_calls.append(args[0]), kernel(*args))[1]

    for scale, offset in ((1.0, 0), (0.5, 2), (-2.0, 1)):
        launch(a, src, scale, offset, False)
        axpy(a_plain, src, scale, offset, False)
    assert np.array_equal(a.to_numpy(), a_plain.to_numpy())
    assert len(plain_calls) == 1                 # the first call only: then the held instance

    launch(b, src, 3.0, 1, False)
    assert len(plain_calls) == 2 and plain_calls[1] is b
    assert np.array_equal(b.to_numpy(), 3.0 * np.arange(n) + 1)
    assert np.array_equal(a.to_numpy(), a_plain.to_numpy())     # untouched by the call on b
    launch(b, src, 1.0, 0, False)
    assert len(plain_calls) == 2
    assert np.array_equal(b.to_numpy(), 4.0 * np.arange(n) + 1)
    # a static Python value as a template argument (WheelRun's update and cap) is an instance too
    launch(b, src, 1.0, 0, True)
    assert len(plain_calls) == 3
    assert np.array_equal(b.to_numpy(), 3.0 * np.arange(n) + 1)
    launch(b, src, 1.0, 0, True)
    assert len(plain_calls) == 3
    assert np.array_equal(b.to_numpy(), 2.0 * np.arange(n) + 1)


def test_a_kernel_with_an_ndarray_argument_takes_the_plain_call(ti32):
    """An ndarray's dtype and shape are part of taichi's key: such a kernel is not prepared."""
    import taichi as ti

    from terratire.engine.backend import PreparedLaunch

    @ti.kernel
    def fill(arr: ti.types.ndarray(), v: float):
        for i in arr:
            arr[i] = v

    launch = PreparedLaunch(fill)
    assert launch._primal is None
    arr = ti.ndarray(ti.f32, 4)
    launch(arr, 2.0)
    assert np.array_equal(arr.to_numpy(), np.full(4, 2.0))


def test_the_direct_launch_sets_scalars_as_taichi_does(ti32):
    """Held, the launch sets the scalars into taichi's launch context itself (no per-argument
    dispatch): a float, an i32 from a NumPy integer and a u32 reach the kernel as taichi's
    own call passes them, and a float where an integer is due is the error taichi raises.
    A kernel with a return value keeps taichi's launch (it syncs and reads the result)."""
    import taichi as ti
    from taichi.lang.exception import TaichiRuntimeTypeError

    from terratire.engine.backend import PreparedLaunch

    @ti.kernel
    def put(dst: ti.template(), a: float, b: ti.i32, c: ti.u32):
        dst[0] = a
        dst[1] = b
        dst[2] = c

    @ti.kernel
    def total(src: ti.template(), scale: float) -> ti.f32:
        s = 0.0
        for i in src:
            s += scale * src[i]
        return s

    dst = ti.field(ti.f32, 3)
    launch = PreparedLaunch(put)
    launch(dst, 0.0, 0, 0)                       # the plain call, which holds the instance
    assert launch._held is not None and launch._held[4] is not None
    for a, b, c in ((1.5, np.int64(-3), 7), (-2.25, 4, np.uint32(9))):
        launch(dst, a, b, c)
        assert dst.to_numpy().tolist() == [a, float(b), float(c)]
    with pytest.raises(TaichiRuntimeTypeError):
        put(dst, 1.0, 2.5, 1)
    with pytest.raises(TaichiRuntimeTypeError):
        launch(dst, 1.0, 2.5, 1)
    assert dst.to_numpy().tolist() == [-2.25, 4.0, 9.0]

    summed = PreparedLaunch(total)
    assert summed._scalars == ()
    assert summed(dst, 2.0) == pytest.approx(2.0 * (-2.25 + 4.0 + 9.0))
    assert summed._held[4] is None
    assert summed(dst, 1.0) == pytest.approx(-2.25 + 4.0 + 9.0)


def test_a_printing_kernel_keeps_taichis_launch_and_errors_are_taichis(ti32, capfd):
    """Taichi learns that a kernel prints only when it compiles it, so the choice is made
    when the instance is held: a printing kernel keeps taichi's launch (which syncs, so the
    line is out when the call returns).  On the direct path an error of the C++ launch is
    raised as taichi raises it (a debug-mode bounds check: taichi's TaichiAssertionError,
    a RuntimeError, not the core module's bare AssertionError)."""
    import taichi as ti

    from terratire.engine import backend
    from terratire.engine.backend import PreparedLaunch

    @ti.kernel
    def shout(v: ti.i32):
        print("value", v)

    launch = PreparedLaunch(shout)
    launch(1)
    launch(7)
    assert launch._held[4] is None
    assert "value 7" in capfd.readouterr().out

    backend.init("cpu", 1, "f32", debug=True)
    small = ti.field(ti.f32, 4)

    @ti.kernel
    def poke(dst: ti.template(), i: ti.i32):
        dst[i] = 1.0

    prepared = PreparedLaunch(poke)
    prepared(small, 0)
    assert prepared._held[4] is not None
    with pytest.raises(Exception) as plain_error:
        poke(small, 9)
    with pytest.raises(Exception) as prepared_error:
        prepared(small, 9)
    assert type(prepared_error.value) is type(plain_error.value)
    assert isinstance(prepared_error.value, RuntimeError)
    backend.init("cpu", 1, "f32")


def test_without_taichis_internals_it_is_the_plain_call():
    """A callable without a taichi Kernel behind it (another taichi version) is called as is."""
    from terratire.engine.backend import PreparedLaunch

    calls = []
    launch = PreparedLaunch(lambda *args: calls.append(args) or len(calls))
    assert launch(1, 2.0) == 1 and launch(1, 3.0) == 2
    assert calls == [(1, 2.0), (1, 3.0)]


@pytest.mark.slow
@pytest.mark.parametrize("launch", ["one", "two"])
def test_a_wheel_run_through_the_prepared_launch_is_the_plain_calls_bit_for_bit(ti32, launch, run_short_main_job):
    """The main job shortened (one soil, fast update, one thread so that the running totals
    add up in one order), once through WheelRun's prepared interval launch and once through
    the plain kernel call: the same time series and soil bit for bit, in the users' one
    launch an interval and in the two of --quick-compile."""
    from terratire.engine import backend
    from terratire.kernels import wheel_interval as kw

    backend.init("cpu", 1, "f32")

    def plain(run):
        run._launch_interval = kw.kernel_wheel_interval
        run._launch_terrain_interval = kw.kernel_terrain_interval

    def run_once(prepared: bool):
        run = run_short_main_job(None if prepared else plain, launch=launch)
        return run.recorder.table().copy(), run.fields()

    table_a, fields_a = run_once(True)
    table_b, fields_b = run_once(False)
    assert table_a.shape[0] == 100 and np.abs(table_a).max() > 0.0
    assert np.array_equal(table_a, table_b)
    for key, value in fields_a.items():
        assert np.array_equal(fields_b[key], value), key
