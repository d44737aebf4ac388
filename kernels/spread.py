"""Parallel loops whose items are dealt to the CPU's threads in turn.

Why: taichi 1.7.4 splits a top-level range-for on the CPU statically (its IR pass
``make_cpu_multithreaded_range_for``): of T threads, thread t runs the contiguous block
[t B, (t + 1) B) of the n iterations, B = max(ceil(n / T), 512).  So a loop of at most 512
iterations runs on one thread whatever T, and a longer one gives each thread one
contiguous piece of it.  The fast update's loops are of both kinds: the berms' lines
along the track (about 40: one thread), and the columns around the wheel, whose work
sits under the tire, in one part of the flattened range (docs/performance.md, "Taichi's
split of a CPU range-for").

``func_spread_range(n)`` is the range such a loop runs over, and ``func_spread_item(m,
n)`` the item of its iteration m: thread t's block holds items t, t + T, t + 2 T, ...,
and iterations past them give n (none: the caller skips them).  On one thread, and on a
GPU (whose range-for has no such pass), the range is n and the item is m: the loop and
its order are what they were.
"""
import taichi as ti

# taichi 1.7.4's smallest block of a split range-for (make_cpu_multithreaded_range_for)
TAICHI_CPU_MIN_BLOCK = 512


def cpu_threads() -> int:
    """The threads taichi splits a CPU range-for over (cpu_max_num_threads), 1 off the CPU:
    read when a kernel compiles (taichi's offline cache keys a kernel by the thread count)."""
    return int(ti.lang.impl.current_cfg().cpu_max_num_threads) if on_cpu() else 1


def on_cpu() -> bool:
    """Whether kernels compile for the CPU (x64 or arm64), read when a kernel compiles."""
    return ti.lang.impl.current_cfg().arch in (ti.x64, ti.arm64)


@ti.func
def func_block(n, threads: ti.template()):
    """The block B = max(ceil(n / threads), 512) of n items on ``threads``: a range-for of
    threads x B iterations, split by taichi, gives each thread exactly B of them."""
    return ti.max((n + threads - 1) // threads, TAICHI_CPU_MIN_BLOCK)


@ti.func
def func_range(n, threads: ti.template()):
    """func_spread_range for ``threads`` (static)."""
    r = n
    if ti.static(threads > 1):
        r = threads * func_block(n, threads)
    return r


@ti.func
def func_item(m, n, threads: ti.template()):
    """func_spread_item for ``threads`` (static): iteration m lies in thread m // block's
    block, at place m % block; that thread's items are t, t + threads, ..."""
    f = m
    if ti.static(threads > 1):
        b = func_block(n, threads)
        f = (m % b) * threads + m // b
        if f >= n:
            f = n
    return f


@ti.func
def func_spread_range(n):
    """The range of a loop over n items dealt to the threads in turn (module docstring)."""
    return func_range(n, ti.static(cpu_threads()))


@ti.func
def func_spread_item(m, n):
    """The item of iteration m of func_spread_range(n): n where there is none."""
    return func_item(m, n, ti.static(cpu_threads()))

