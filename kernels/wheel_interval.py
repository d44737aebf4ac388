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

from . import diagnostics as kd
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
