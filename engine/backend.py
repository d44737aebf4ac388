"""The compute backend: the one place that calls ``ti.init``.

Everything that depends on the backend is derived here once:

* ``arch``       ``cpu`` | ``cuda`` | ``auto`` (auto takes CUDA when present, else CPU);
* ``threads``    CPU worker threads (``cpu_max_num_threads``); ignored on CUDA;
* ``precision``  ``f32`` | ``f64``.  Taichi's ``default_fp`` is set to it, so kernels
  written with the Python ``float`` annotation and ``ti.math.vec3`` compile in the
  chosen precision and never name ``f32``/``f64`` themselves; ``real_np`` is the
  matching NumPy dtype for host arrays.

Taichi traps that shape this module: a field created before ``ti.init`` is an error,
and a field used after a second ``ti.init`` crashes the interpreter.  Objects that own
fields (terrain, tire) therefore record the backend *generation* they were allocated
in and refuse to run in a later one (see :func:`require_generation`).

Moving to a maintained Taichi fork should be a change to this file alone.
"""
from __future__ import annotations

import contextlib
import dataclasses
import gc
import io
import os
import sys
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

ARCHES = ("cpu", "cuda", "auto")
PRECISIONS = ("f32", "f64")


@dataclasses.dataclass(frozen=True)
class BackendInfo:
    """What :func:`init` set up.

    Attributes:
        arch: the architecture actually running (``cpu`` or ``cuda``).
        requested_arch: what the caller asked for (``auto`` resolves to ``arch``).
        threads: CPU threads Taichi may use (``None`` on CUDA).
        precision: ``f32`` or ``f64``.
        real_np: NumPy dtype matching ``precision``.
        generation: incremented by every :func:`init`; fields of an older generation
            are invalid.
        cfg_optimization: Taichi's control-flow optimisation was on when the kernels were
            compiled.  ``TI_CFG_OPTIMIZATION=0`` (the CLI's --quick-compile; the test suite)
            turns it off, and then a wheel run launches its interval as two smaller kernels
            (engine.simulation.interval_launch): the main job compiles about 5x faster, with
            the same results to rounding (docs/performance.md, Compile time).
        pinned_cpus: the CPU each of Taichi's pool workers was bound to (:func:`pin_workers`),
            in the workers' order; empty where they were left to the OS.
    """

    arch: str
    requested_arch: str
    threads: Optional[int]
    precision: str
    real_np: type
    generation: int
    cfg_optimization: bool = True
    pinned_cpus: tuple = ()


_current: Optional[BackendInfo] = None
_generation = 0


class StateBlock:
    """Base of the objects passed whole to kernels as one ``ti.template()`` argument (a
    Tire, a Terrain, a SoilContact): the kernel reads their fields as attributes at compile
    time and Taichi keys the compiled kernel on a weak reference to the object.

    Not ``@ti.data_oriented``: that decorator replaces ``__getattribute__``, which made
    every attribute access from Python cost about 1 us (measured: a tire step launch went
    from 50 to 120 us). The ``_data_oriented`` marker alone is what taichi 1.7's argument
    mapper looks for (kernel_impl.TaichiCallableTemplateMapper.extract_arg).
    """
    _data_oriented = True

    def _built(self) -> None:
        """The last step of a fresh ``__init__``: once dropped, this object may be taken
        by a new one of its signature (:func:`taken_or_new`)."""
        key = getattr(self, "_reuse_key", None)
        if key is not None:
            register(key, self)


# StateBlocks built in this process, by (class name, backend generation, static signature):
# Taichi keys a StateBlock argument by the object and a field argument by the field, so a
# new object compiles (or loads from the offline cache) every kernel it is passed to again,
# seconds per object.  A new object whose signature matches one that nothing references any
# more takes that object, fields and compiled kernels included (Terrain, Tire).
_BUILT: Dict[tuple, List[Any]] = {}
# references to an object that nothing else holds, inside reusable(): its slot in _BUILT, the
# loop's name and getrefcount's own argument
_FREE_REFS = 3


def reusable(key: tuple) -> Optional[Any]:
    """A StateBlock built under ``key`` ((class name, generation, signature...); see
    :func:`register`) that nothing references any more, or None.  A collection pass first
    frees those held only by reference cycles; objects of older generations are dropped."""
    for old in [k for k in _BUILT if k[1] != _generation]:       # a new backend: their fields are gone
        del _BUILT[old]
    built = _BUILT.get(key)
    if not built:
        return None
    for attempt in range(2):
        for obj in built:
            if sys.getrefcount(obj) <= _FREE_REFS:
                return obj
        if attempt == 0:
            gc.collect()
    return None


def register(key: tuple, obj: Any) -> None:
    """Record a newly built StateBlock under ``key`` for :func:`reusable`."""
    _BUILT.setdefault(key, []).append(obj)


def taken_or_new(cls, signature: tuple):
    """``cls.__new__``'s part for a StateBlock of static ``signature``: a dropped object of
    that class and signature (:func:`reusable`), marked for its ``__init__`` to renew
    (``_renew``), or a new one, which its ``__init__`` registers once it is built
    (:meth:`StateBlock._built`; one whose build failed is never handed out).  Not for
    threads building objects at once: one thread per process builds them (the engine's
    Dask workers are processes)."""
    ensure()
    key = (cls.__qualname__, _generation) + tuple(signature)
    obj = reusable(key)
    if obj is None:
        obj = object.__new__(cls)
        obj._reuse_key, obj._renew = key, False
    else:
        obj._renew = True
    return obj


class BackendError(RuntimeError):
    """The backend was asked for something it cannot provide (e.g. CUDA without a GPU)."""


def cuda_available() -> bool:
    """True if Taichi can start its CUDA backend on this machine (no init needed)."""
    try:
        from taichi._lib import core as _ti_core

        return bool(_ti_core.with_cuda())
    except Exception:  # pragma: no cover - depends on the Taichi build
        return False


# Taichi's offline cache of compiled kernels is the user's: its folder (~/.cache/taichi by
# default), size cap (100 MB) and trimming stay Taichi's own settings, which the user sets
# through Taichi's environment variables (TI_OFFLINE_CACHE_FILE_PATH,
# TI_OFFLINE_CACHE_MAX_SIZE_OF_FILES, ...; ti.init reads every TI_<OPTION>).
# TERRATIRE_TI_CACHE_DIR points terratire's kernels alone at a folder of their own, so that
# other Taichi programs do not evict them from a shared cache (or the reverse).
CACHE_DIR_ENV = "TERRATIRE_TI_CACHE_DIR"


# TERRATIRE_PIN_THREADS=0 (or false, no, off) leaves taichi's CPU workers where the OS puts them
# (pin_workers)
PIN_ENV = "TERRATIRE_PIN_THREADS"


def _threads_now() -> set:
    """The thread ids of this process (Linux: /proc/self/task), empty where unreadable."""
    try:
        return {int(t) for t in os.listdir("/proc/self/task")}
    except OSError:
        return set()


def pin_workers(created: Sequence[int], workers: int) -> tuple:
    """Bind taichi's CPU pool workers one to each CPU this process may run on, when they are
    as many as those CPUs (>= 2); returns the CPUs in the workers' order, () where nothing
    was bound.  ``created``: the threads ti.init started, in the order of their ids.

    Why: taichi 1.7.4's pool wakes its workers for every parallel task, and the launching
    thread sleeps until they are done.  Left to the scheduler, the woken workers were often
    queued on one vCPU of the 2-vCPU development VM while the other sat idle: a parallel
    task of 2.3 ms on one thread took 2.4 ms on two (0.96x), and 1.2 ms (1.93x) with the
    workers bound; the main job on two threads ran 1.07-1.85x faster bound than free in
    three pairs of processes (docs/performance.md, "Taichi's workers bound to the CPUs").
    OpenMP runtimes bind the same way when asked to (OMP_PROC_BIND).

    Which threads: ti.init starts the pool's workers last and one after the other
    (taichi 1.7.4: the ThreadPool is the last thing its CPU program builds), so they are
    the ``workers`` newest of ``created``, with consecutive ids; where the newest ids are
    not consecutive (ids wrapped around, or another thread started meanwhile) nothing is
    bound.  tests/test_backend_pinning.py holds the pick to the threads that run a
    parallel kernel.  Only when the workers are as many as the CPUs allowed
    (``os.sched_getaffinity``): then binding cannot crowd two workers onto a CPU that an
    unbound pair would have spread over, and processes that share a machine stay apart
    as long as each has its own CPUs (a scheduler's affinity mask, ``taskset``).  The
    main thread is never bound (its affinity is the caller's, and every thread it starts
    would inherit it).  ``TERRATIRE_PIN_THREADS`` set to 0, false, no or off turns this off;
    if binding one worker fails, those already bound are let go again."""
    if os.environ.get(PIN_ENV, "1").strip().lower() in ("0", "false", "no", "off") or \
            not hasattr(os, "sched_setaffinity"):
        return ()
    try:
        allowed = sorted(os.sched_getaffinity(0))
    except OSError:
        return ()
    if workers < 2 or workers != len(allowed) or len(created) < workers:
        return ()
    ids = sorted(created)[-workers:]
    if ids[-1] - ids[0] != workers - 1:
        return ()
    done = []
    try:
        for tid, cpu in zip(ids, allowed):
            os.sched_setaffinity(tid, {cpu})
            done.append(tid)
    except OSError:                     # a thread gone, or binding refused: let them all be
        for tid in done:
            try:
                os.sched_setaffinity(tid, set(allowed))
            except OSError:
                pass
        return ()
    return tuple(allowed)


def init(arch: str = "cpu", threads: Optional[int] = None, precision: str = "f64",
         debug: bool = False, profile: bool = False) -> BackendInfo:
    """Start (or restart) Taichi and derive the dtypes.

    Args:
        arch: ``cpu``, ``cuda`` or ``auto``.
        threads: CPU worker threads; ``None`` uses every core.
        precision: ``f32`` or ``f64``.
        debug: Taichi debug mode (bounds checks; slow).
        profile: Taichi's kernel profiler (``ti.profiler.print_kernel_profiler_info()``).

    Returns:
        The :class:`BackendInfo` now in force.

    Raises:
        ValueError: an unknown arch or precision, or threads < 1.
        BackendError: ``cuda`` was requested and no CUDA device is usable.  A CUDA run
            never silently falls back to the CPU.
    """
    global _current, _generation
    import taichi as ti

    if arch not in ARCHES:
        raise ValueError(f"arch must be one of {ARCHES}, got {arch!r}")
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {PRECISIONS}, got {precision!r}")
    if threads is not None and int(threads) < 1:
        raise ValueError(f"threads must be >= 1, got {threads!r}")

    resolved = arch
    if arch == "auto":
        resolved = "cuda" if cuda_available() else "cpu"
    if resolved == "cuda" and not cuda_available():
        raise BackendError("arch=cuda requested but this Taichi build or machine has no CUDA device")

    real = ti.f64 if precision == "f64" else ti.f32
    kwargs = dict(default_fp=real, default_ip=ti.i32, debug=debug, kernel_profiler=profile)
    if os.environ.get(CACHE_DIR_ENV):
        kwargs["offline_cache_file_path"] = os.environ[CACHE_DIR_ENV]
    if "TI_LOG_LEVEL" not in os.environ:        # Taichi warns when both are given
        kwargs["log_level"] = os.environ.get("TERRATIRE_TI_LOG", "warn")
    if resolved == "cpu":
        kwargs["arch"] = ti.cpu
        if threads is not None:
            kwargs["cpu_max_num_threads"] = int(threads)
    else:
        kwargs["arch"] = ti.cuda
        kwargs["enable_fallback"] = False
    before = _threads_now()
    with contextlib.redirect_stdout(io.StringIO()):  # Taichi prints a banner on stdout
        ti.init(**kwargs)
    _generation += 1
    pinned = ()
    if resolved == "cpu":
        pinned = pin_workers(sorted(_threads_now() - before),
                             int(ti.lang.impl.current_cfg().cpu_max_num_threads))
    _current = BackendInfo(
        arch=resolved,
        requested_arch=arch,
        threads=(int(threads) if threads is not None else os.cpu_count()) if resolved == "cpu" else None,
        precision=precision,
        real_np=np.float64 if precision == "f64" else np.float32,
        generation=_generation,
        cfg_optimization=bool(ti.lang.impl.current_cfg().cfg_optimization),
        pinned_cpus=pinned,
    )
    return _current


def current() -> Optional[BackendInfo]:
    """The backend in force, or ``None`` before the first :func:`init`."""
    return _current


def ensure(precision: str = "f64") -> BackendInfo:
    """Return the backend in force, starting a CPU one in ``precision`` if none is."""
    return _current if _current is not None else init("cpu", None, precision)


def require_generation(generation: int, owner: str) -> None:
    """Raise if an object allocated in ``generation`` is used after a re-init."""
    if _current is None or _current.generation != generation:
        raise BackendError(f"{owner} was allocated under an earlier ti.init; allocate it again")


def real_np() -> type:
    """NumPy dtype of the current precision (starts a default backend if needed)."""
    return ensure().real_np


def sync() -> None:
    """Wait for all queued kernels (used by timers; a no-op cost on CPU)."""
    import taichi as ti

    ti.sync()


def _scalar_setter(annotation):
    """How taichi 1.7.4's ``Kernel.launch_kernel`` sets a scalar argument of this annotation
    (``set_arg_float``, ``set_arg_int`` or ``set_arg_uint`` of the launch context), with the
    same type check and the same error; None for any other argument."""
    from taichi.lang.exception import TaichiRuntimeTypeError
    from taichi.lang.util import cook_dtype
    from taichi.types import primitive_types
    from taichi.types.utils import is_signed

    name = annotation.to_string() if hasattr(annotation, "to_string") else str(annotation)   # for the error
    if id(annotation) in primitive_types.real_type_ids:
        def set_real(ctx, slot, v):
            if not isinstance(v, (float, int, np.floating, np.integer)):
                raise TaichiRuntimeTypeError.get(slot, name, type(v))
            ctx.set_arg_float(slot, float(v))
        return set_real
    if id(annotation) in primitive_types.integer_type_ids:
        # read when the launch is prepared (for a bare ``int``, the backend's default_ip,
        # fixed for the life of a ti.init)
        signed = is_signed(cook_dtype(annotation))

        def set_integer(ctx, slot, v):
            if not isinstance(v, (int, np.integer)):
                raise TaichiRuntimeTypeError.get(slot, name, type(v))
            (ctx.set_arg_int if signed else ctx.set_arg_uint)(slot, int(v))
        return set_integer
    return None


class PreparedLaunch:
    """A kernel launched again and again with the same template arguments, past Taichi's
    per-call lookup of its compiled instance.

    Why: on every call taichi 1.7.4 maps each argument to its part of the instance key
    (``extract_arg``: weak references for data-oriented blocks, the value for static
    Python values) and looks the key up, before it sets the arguments and launches. For
    the 28 arguments of a wheel interval (kernels.wheel_interval) that is about 30 us of
    Python on the 2-core VM (measured alone), every interval, for a key that only its
    template arguments decide (its scalar arguments map to a placeholder).
    So the key is looked up once per set of template arguments, held here by identity
    (strong references: an id cannot be reused while they live), and the compiled
    instance is launched directly (``Kernel.launch_kernel``) while the same objects come
    back; any other set goes through the kernel's own call, which compiles it if needed.
    Held, a kernel of templates and scalars without a return value or a print is also
    launched past ``Kernel.launch_kernel``'s own per-argument dispatch (a closure and type
    tests per argument, and the compiled data looked up again): its scalars go straight
    into a new launch context, with taichi's type check (``_scalar_setter``), and the
    compiled data is held with the instance.  On the main job's launch (13 scalars) that
    took the no-soil interval from 0.091 to 0.074 wall/sim on one thread (1.23x, one
    process, alternating blocks; docs/performance.md).

    Relies on taichi 1.7.4's ``Kernel`` internals (the pinned version: pyproject.toml);
    where they are missing, or the kernel takes an argument other than a template or a
    scalar (an ndarray's dtype and shape would be part of the key too), it is the plain
    call.  The instance is held with the kernel's table of instances and dropped when
    taichi replaces that table (``Kernel.reset``, a new ``ti.init``) or drops it from the
    table (``SNodeTree.destroy`` empties it).  Autodiff tapes and
    forward mode would not see these launches (the engine uses neither).
    ``tests/test_prepared_launch.py`` holds it to the plain call bit for bit, and to a
    switch of template arguments."""

    def __init__(self, kernel):
        import taichi as ti
        from taichi.types import template

        self.kernel = kernel
        primal = getattr(kernel, "_primal", None)
        usable = primal is not None and all(hasattr(primal, name) for name in
                                            ("arguments", "ensure_compiled", "compiled_kernels", "launch_kernel"))
        # scalars (ti.i32, float, ...) map to a placeholder in taichi's key; anything else may not
        usable = usable and all(isinstance(a.annotation, (template, type(ti.i32))) or a.annotation in (int, float)
                                for a in primal.arguments)
        self._primal = primal if usable else None
        self._templates = tuple(i for i, a in enumerate(primal.arguments) if isinstance(a.annotation, template)) \
            if usable else ()
        # the scalars' slots in the launch context, in taichi's order (templates take none), and
        # how each is set: a kernel with a return value keeps taichi's own launch, which syncs
        # and reads it (so does one with a print: taichi knows that only once it has compiled
        # the kernel, so it is asked when the instance is held)
        simple = usable and getattr(primal, "return_type", None) is None
        self._values = tuple(i for i, a in enumerate(primal.arguments) if not isinstance(a.annotation, template)) \
            if simple else ()
        setters = tuple(_scalar_setter(primal.arguments[i].annotation) for i in self._values)
        self._direct = simple and all(s is not None for s in setters)
        self._scalars = setters if self._direct else ()
        # (template arguments, instance table, key, compiled instance, its compiled data and
        # program, or None and None for taichi's own launch)
        self._held: Optional[tuple] = None

    def __call__(self, *args):
        primal = self._primal
        if primal is None:
            return self.kernel(*args)
        held = self._held
        # the table is replaced by Kernel.reset (a new ti.init) and emptied in place when a
        # field tree is destroyed (SNodeTree.destroy): either way the held instance is dropped
        if held is not None and held[1] is primal.compiled_kernels and held[1].get(held[2]) is held[3] and \
                len(args) == len(primal.arguments) and all(args[i] is t for i, t in zip(self._templates, held[0])):
            if held[4] is None:
                return primal.launch_kernel(held[3], *args)
            # taichi's launch_kernel without its per-argument dispatch: the scalars straight into
            # a new launch context, the compiled data held, a C++ error raised as taichi's own
            ctx = held[3].make_launch_context()
            for slot, (setter, value) in enumerate(zip(self._scalars, (args[i] for i in self._values))):
                setter(ctx, (slot,), value)
            try:
                held[5].launch_kernel(held[4], ctx)
            except Exception as e:          # raised as Kernel.launch_kernel raises it (a debug-mode
                from taichi.lang.exception import handle_exception_from_cpp    # assertion, say)
                raise handle_exception_from_cpp(e) from None
            return None
        result = self.kernel(*args)                  # compiles or loads it, and launches
        key = primal.ensure_compiled(*args)          # now a lookup
        table = primal.compiled_kernels
        instance = table[key]
        data = prog = None
        if self._direct and not getattr(primal, "has_print", True):
            import taichi as ti
            prog = ti.lang.impl.get_runtime().prog
            data = prog.compile_kernel(prog.config(), prog.get_device_caps(), instance)
        self._held = (tuple(args[i] for i in self._templates), table, key, instance, data, prog)
        return result
