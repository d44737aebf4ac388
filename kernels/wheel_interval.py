"""A wheel run's terrain interval in one launch: the tire's sub-steps with soil contact
(kernels.tire_dynamics.func_tire_substeps), the terrain's update from the contact's mean
reactions (kernels.terrain_update: fast or exact; or only the load list without a terrain
update), and the interval's row of the time series with its health checks
(kernels.diagnostics.func_record_wheel).

Why one launch: every launch costs Python time before any work starts (taichi 1.7.4 maps
each template argument to its compiled kernel: on the development VM about 100 us for the
tire's launch and 60-160 us for the row's, against 10 us of work in the row's kernel), and
an interval had three.  Inlined, the three keep their own tasks in the same order; the
result is the same bit for bit (tests/test_fast_update_plans.py).  engine.simulation.WheelRun
launches it where it can (the CPU's serial tire step and a terrain with direct stress
sums); the GPU's block-wide tire step and the FFT stress path keep their own launches.

kernel_terrain_interval is the same interval in two launches, after the tire's own
kernel_tire_substeps: what WheelRun launches under --quick-compile, because Taichi's
compile time grows faster than linearly in a kernel's size (engine.simulation
INTERVAL_LAUNCHES).
"""
import taichi as ti

from . import contact as ct
from . import diagnostics as kd
from . import soil_flow as sf
from . import spread as sp
from . import terrain_update as ku
from . import tire_dynamics as kt

UPDATE_FAST, UPDATE_EXACT, UPDATE_LOADS = 0, 1, 2     # the terrain's part (static)


@ti.func
def func_terrain_and_row(
    rigid: ti.template(), law: ti.template(), tire: ti.template(), soil: ti.template(),
    terrain: ti.template(), update: ti.template(), n_nodes: ti.i32, cap: ti.template(), terrain_dt: float,
    row: ti.i32, t: float, pass_index: ti.i32, r_e: float, rut_offset: float, half_width: float,
    heading_in: ti.template(), totals_in: ti.template(), grid_rut: ti.template(), grid_box: ti.template(),
    grid_bottom: float, buried_depth: float, surface_work_io: ti.template(), health_io: ti.template(),
    buffer_out: ti.template(),
):
    """An interval's part after the tire's sub-steps: the terrain's update (UPDATE_*) and the row."""
    if ti.static(update == UPDATE_FAST):
        ku.func_terrain_update_fast(terrain, soil, n_nodes, cap, terrain_dt)
    elif ti.static(update == UPDATE_EXACT):
        ku.func_terrain_update(terrain, soil, n_nodes, cap, terrain_dt)
    else:
        ku.func_contact_loads(terrain, soil, n_nodes, cap)
    kd.func_record_wheel(row, t, pass_index, r_e, rut_offset, half_width, heading_in, rigid, tire, soil, law, terrain,
                         totals_in, grid_rut, grid_box, grid_bottom, buried_depth, surface_work_io, health_io,
                         buffer_out)


@ti.kernel
def kernel_wheel_interval(
    # The tire's sub-steps (as kernel_tire_substeps; soil: its contact block, also the terrain's loads):
    n_sub: ti.i32, dt: float, rim_mass: float, rigid: ti.template(), ground: ti.template(), law: ti.template(),
    tire: ti.template(), soil: ti.template(),
    # The terrain's part (UPDATE_*) over terrain_dt, from the first n_nodes nodes' reactions:
    terrain: ti.template(), update: ti.template(), n_nodes: ti.i32, cap: ti.template(), terrain_dt: float,
    # The row (as kernel_record_wheel):
    row: ti.i32, t: float, pass_index: ti.i32, r_e: float, rut_offset: float, half_width: float,
    heading_in: ti.template(), totals_in: ti.template(), grid_rut: ti.template(), grid_box: ti.template(),
    grid_bottom: float, buried_depth: float, surface_work_io: ti.template(), health_io: ti.template(),
    buffer_out: ti.template(),
):
    """One terrain interval of a wheel run (see the module docstring); ``t`` is the time at
    its end, which the row records."""
    kt.func_tire_substeps(n_sub, dt, rim_mass, rigid, ground, law, tire, soil)
    func_terrain_and_row(rigid, law, tire, soil, terrain, update, n_nodes, cap, terrain_dt, row, t, pass_index, r_e,
                         rut_offset, half_width, heading_in, totals_in, grid_rut, grid_box, grid_bottom, buried_depth,
                         surface_work_io, health_io, buffer_out)


@ti.kernel
def kernel_terrain_interval(
    # The tire's blocks the terrain and the row read (the sub-steps ran in their own launch):
    rigid: ti.template(), law: ti.template(), tire: ti.template(), soil: ti.template(),
    # The terrain's part and the row, as kernel_wheel_interval:
    terrain: ti.template(), update: ti.template(), n_nodes: ti.i32, cap: ti.template(), terrain_dt: float,
    row: ti.i32, t: float, pass_index: ti.i32, r_e: float, rut_offset: float, half_width: float,
    heading_in: ti.template(), totals_in: ti.template(), grid_rut: ti.template(), grid_box: ti.template(),
    grid_bottom: float, buried_depth: float, surface_work_io: ti.template(), health_io: ti.template(),
    buffer_out: ti.template(),
):
    """kernel_wheel_interval's terrain part and row, after kernels.tire_dynamics.kernel_tire_substeps."""
    func_terrain_and_row(rigid, law, tire, soil, terrain, update, n_nodes, cap, terrain_dt, row, t, pass_index, r_e,
                         rut_offset, half_width, heading_in, totals_in, grid_rut, grid_box, grid_bottom, buried_depth,
                         surface_work_io, health_io, buffer_out)


# A node this close above a berm the flow has just changed (m), on its column or one beside
# it, may have borne on it had it seen the change (kernels.wheel_interval
# func_flag_fresh_berms): generous, so that a miss needs the node to fall faster than 5 m/s
FRESH_BERM_MARGIN_M = 0.01


@ti.kernel
def kernel_wheel_interval_pipelined(
    # The tire's sub-steps of the next interval (as kernel_wheel_interval):
    n_sub: ti.i32, dt: float, rim_mass: float, rigid: ti.template(), ground: ti.template(), law: ti.template(),
    tire: ti.template(), soil: ti.template(),
    # The fast terrain update of the interval the tire has done, from its reactions:
    terrain: ti.template(), n_nodes: ti.i32, cap: ti.template(), terrain_dt: float,
    # That interval's row (as kernel_wheel_interval), and the row's tire half held between
    # the two halves (a 0-d vector field of kernels.diagnostics.ROW_STAGE):
    row: ti.i32, t: float, pass_index: ti.i32, r_e: float, rut_offset: float, half_width: float,
    heading_in: ti.template(), totals_in: ti.template(), grid_rut: ti.template(), grid_box: ti.template(),
    grid_bottom: float, buried_depth: float, surface_work_io: ti.template(), health_io: ti.template(),
    buffer_out: ti.template(), stage_io: ti.template(),
    # 0-d i32: 0 while the tire runs beside the columns; set to 1 (for good) once it met a
    # berm the flow had just changed, after which it runs after the flow, as in plain order:
    serial_tire_io: ti.template(),
):
    """Interval n's soil beside interval n + 1's tire, in one launch (the pipelined interval).

    Order: the row's tire half of interval n (the tire as interval n left it), interval
    n's fast update up to its column task (its load list takes and clears the contact's
    reactions of interval n) and a copy of the contact memory and the berms on the flow's
    lines, then ONE parallel task in which worker 0 runs interval n + 1's sub-steps and
    every worker takes rows of interval n's columns (worker 0 once its sub-steps are done),
    then the rows' band work into the totals, interval n's one-soil flow from the copied
    memory, and the row's soil half.

    Why it is safe: with a Bekker contact and one soil the tire reads the berms (its
    surface) and the contact memory; the column task writes neither; the flow, which reads
    the memory and writes the berms, runs after the task from the memory as interval n
    left it.  So the tire of n + 1 sees the berms as interval n - 1 left them, 2 ms late;
    every field has one writer at a time, and the soil is the same bit for bit on any
    number of threads.  Where that lag could matter (a node near a berm the flow of n has
    just changed: func_flag_fresh_berms) the launch sets ``serial_tire_io``, and from the
    next launch on the tire runs after the flow, in the plain order (engine.simulation
    WheelRun.pipelined_interval; docs/performance.md, "The pipelined interval")."""
    ti.loop_config(serialize=True)
    for _ in range(1):
        stage_io[None] = kd.func_wheel_row_tire(t, pass_index, r_e, heading_in, rigid, tire, soil, grid_box,
                                                grid_bottom, buried_depth, health_io)
    ku.func_fast_update_before_columns(terrain, soil, n_nodes, cap, terrain_dt)
    ku.func_copy_flow_memory(terrain, soil)
    u = ku.func_fast_columns_region(terrain)
    terrain.rows_taken[None] = 0
    beside = serial_tire_io[None] == 0
    # one worker per thread: the T threads' items dealt in turn (kernels.spread), thread t's
    # first item t, its others none (T).  (Were two blocks run on one thread, it would be two
    # workers in turn: the rows, shared through an atomic counter, still get done once.)
    n_workers = ti.static(sp.cpu_threads())
    for m in range(sp.func_spread_range(n_workers)):
        w = sp.func_spread_item(m, n_workers)
        if w == 0 and beside:
            for _s in range(n_sub):
                kt.func_tire_substep(dt, rim_mass, rigid, ground, law, tire, soil)
        if w < n_workers:
            ku.func_fast_rows_taken(terrain, u)
    ku.func_fast_band_sums(terrain)
    ku.func_terrain_displace_copied(terrain, soil)
    ti.loop_config(serialize=True)
    for _ in range(1):
        kd.func_wheel_row_soil(stage_io[None], row, t, rut_offset, half_width, soil, law, terrain, totals_in, grid_rut,
                               surface_work_io, health_io, buffer_out)
        if beside and n_sub > 0:          # (a drain's tire did not move beside the soil)
            func_flag_fresh_berms(tire, soil, terrain, serial_tire_io)
        else:
            for _s in range(n_sub):
                kt.func_tire_substep(dt, rim_mass, rigid, ground, law, tire, soil)


@ti.func
def func_flag_fresh_berms(tire: ti.template(), soil: ti.template(), terrain: ti.template(),
                          serial_tire_io: ti.template()):
    """Set ``serial_tire_io`` if a tire node (where interval n + 1 left it) lies less than
    FRESH_BERM_MARGIN_M above a berm that interval n's flow changed, on the node's column
    or one beside it: the tire, which read the berms before that change, might have borne
    on it.  Only the flow's lines are compared, where terrain.flow_berm holds the berms
    the tire read (elsewhere the flow changed nothing)."""
    if ti.static(terrain.displaces):
        axis = ti.static(terrain.berm_axis)
        along = ti.static(1 - axis)
        u = terrain.flow_region[0]
        prm = soil.prm[None]
        nx, ny = ti.static(terrain.shape[0], terrain.shape[1])
        for n in range(tire.pos.shape[0]):
            p = tire.pos[n]
            ci, cj, _inside = ct.func_column(p[0], p[1], prm, nx, ny)
            for di, dj in ti.static(ti.ndrange((-1, 2), (-1, 2))):
                i, j = ci + di, cj + dj
                line = sf.func_line_of(axis, i, j)
                if 0 <= i < nx and 0 <= j < ny and u[2 * along] <= line < u[2 * along + 1]:
                    # (above the higher of the two: a berm the flow lowered had borne too)
                    if terrain.berm[i, j] != terrain.flow_berm[i, j] and \
                            p[2] < ti.max(terrain.berm[i, j], terrain.flow_berm[i, j]) + FRESH_BERM_MARGIN_M:
                        serial_tire_io[None] = 1
