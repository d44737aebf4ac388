"""Small kernels that scale load patterns and record diagnostics on the device.

Diagnostics are written into a device-side buffer (rows x columns) and copied to the
host in chunks by ``engine.outputs.Recorder``, never per step.
"""
import taichi as ti

from . import contact as ct


@ti.kernel
def kernel_scale_loads(unit_force_in: ti.template(), scale: float, count: ti.i32, force_out: ti.template()):
    """force_out[k] = scale * unit_force_in[k] for the first ``count`` loads."""
    for k in range(count):
        force_out[k] = scale * unit_force_in[k]


@ti.kernel
def kernel_record_plate(
    # Record:
    row: ti.i32, t: float, pressure: float, force: float,
    # Terrain in:
    mask_in: ti.template(), mask_sum: float, surface_in: ti.template(), totals_in: ti.template(),
    # Out:
    buffer_out: ti.template(),
):
    """Row = (t, pressure, force, mean sinkage under mask, E_step, E, E_plastic, power)."""
    tot = totals_in[None]
    buffer_out[row, 0] = t
    buffer_out[row, 1] = pressure
    buffer_out[row, 2] = force
    buffer_out[row, 3] = 0.0
    for c in range(4):
        buffer_out[row, 4 + c] = tot[c]
    for i, j in surface_in:
        if mask_in[i, j] > 0.0:
            buffer_out[row, 3] += -surface_in[i, j] * mask_in[i, j] / mask_sum


# bits of a wheel run's error word (kernel_record_wheel sets them, engine.simulation reads
# them every few intervals and stops the run with the first one's time, node and value)
ERROR_NOT_FINITE = 1        # a rim or node state NaN, inf, or beyond 1e6 m (m/s, rad/s)
ERROR_BELOW_GRID = 2        # a node below the grid's bottom
ERROR_BURIED = 4            # a node deeper below the undisturbed surface than the tire's radius
ERROR_OFF_GRID = 8          # the axle outside the grid's plan
ERROR_SOIL_NOT_FINITE = 16  # the soil's energy total NaN or inf
ABSURD = 1e6


@ti.func
def func_absurd(x):
    """True for NaN, inf and |x| > ABSURD (NaN fails every comparison)."""
    return not (ti.abs(x) <= ABSURD)


@ti.func
def func_flag(health_io: ti.template(), bit, node, t, value):
    """Set ``bit`` in the error word health_io[None][0]; the first error keeps its (node, t, value)."""
    h = health_io[None]
    if h[0] == 0.0:
        health_io[None] = ti.Vector([ti.cast(bit, float), ti.cast(node, float), t, value])
    else:
        word = ti.cast(h[0], ti.i32) | bit
        health_io[None][0] = ti.cast(word, float)


WHEEL_COLUMNS = [
    "t_s", "pass", "x_m", "forward_speed_m_s", "omega_rad_s", "slip_ratio", "slip_angle_deg",
    "fx_n", "fy_n", "fz_n", "mx_nm", "my_nm", "mz_nm",
    "sinkage_left_m", "sinkage_right_m", "sinkage_belt_m", "rut_depth_m",
    "soil_energy_j", "soil_power_w", "surface_work_j", "contact_nodes", "max_pressure_pa",
    "contact_work_j", "contact_returned_j",
]


@ti.func
def func_slip_ratio(omega, r_e, vx):
    """SAE slip ratio (omega R_e - V_x) / max(|omega R_e|, |V_x|) in [-1, 1] (MODEL 2.3);
    reference.slip_ratio."""
    denom = ti.max(ti.max(ti.abs(omega * r_e), ti.abs(vx)), 1e-12)
    return ti.max(-1.0, ti.min(1.0, (omega * r_e - vx) / denom))


@ti.func
def func_bekker_rut(surface, lowest, prm_k, prm_n, prm_k0, prm_au, plastic, law: ti.template()):
    """Rut depth below ``surface`` (the contact's undisturbed level) that a Bekker column keeps
    after Wong's elastic rebound (0 for the penalty law)."""
    rut = 0.0
    if ti.static(law != 0):
        rut = ct.func_wong_rut(ti.max(0.0, surface - lowest), prm_k, prm_n, prm_k0, prm_au, plastic)
    return rut


@ti.kernel
def kernel_bekker_rut(soil: ti.template(), law: ti.template(), rut_out: ti.template()):
    """rut_out[i, j] = func_bekker_rut of every column's memory (for fields.npz)."""
    prm = soil.prm[None]
    for i, j in rut_out:
        rut_out[i, j] = func_bekker_rut(soil.surface[i, j], soil.lowest[i, j], prm.k, prm.n, prm.k0, prm.a_u,
                                        prm.plastic, law)


@ti.kernel
def kernel_record_wheel(
    # Record:
    row: ti.i32, t: float, pass_index: ti.i32, r_e: float, rut_offset: float, half_width: float,
    heading_in: ti.template(),
    # Blocks in: the tire (engine.tire.Tire: X V W drive_frame pos f_contact), its soil
    # contact (kernels.contact), the terrain (engine.terrain.Terrain: the load list and the
    # surface change of the last update)
    rigid: ti.template(), tire: ti.template(), soil: ti.template(), law: ti.template(), terrain: ti.template(),
    totals_in: ti.template(), grid_rut: ti.template(),
    # Checks: the grid's plan (x0, x1, y0, y1) and bottom z, the burial depth bound (m)
    grid_box: ti.template(), grid_bottom: float, buried_depth: float,
    # Out (health_io: 0-d vec4 error word, node (-1: the rim or the soil), t, value):
    surface_work_io: ti.template(), health_io: ti.template(), buffer_out: ti.template(),
):
    """One row of WHEEL_COLUMNS (func_record_wheel)."""
    func_record_wheel(row, t, pass_index, r_e, rut_offset, half_width, heading_in, rigid, tire, soil, law, terrain,
                      totals_in, grid_rut, grid_box, grid_bottom, buried_depth, surface_work_io, health_io, buffer_out)


@ti.func
def func_record_wheel(
    # Record:
    row, t, pass_index, r_e, rut_offset, half_width,
    heading_in: ti.template(),
    # Blocks in: the tire (engine.tire.Tire: X V W drive_frame pos f_contact), its soil
    # contact (kernels.contact), the terrain (engine.terrain.Terrain: the load list and the
    # surface change of the last update)
    rigid: ti.template(), tire: ti.template(), soil: ti.template(), law: ti.template(), terrain: ti.template(),
    totals_in: ti.template(), grid_rut: ti.template(),
    # Checks: the grid's plan (x0, x1, y0, y1) and bottom z, the burial depth bound (m)
    grid_box: ti.template(), grid_bottom, buried_depth,
    # Out (health_io: 0-d vec4 error word, node (-1: the rim or the soil), t, value):
    surface_work_io: ti.template(), health_io: ti.template(), buffer_out: ti.template(),
):
    """One row of WHEEL_COLUMNS: forces on the wheel in the heading frame, moments about the
    axle (my = driving torque = minus the soil's moment about the spin axis), sinkage below
    the undisturbed surface per plane, rut depth behind the wheel (the grid's surface with
    ``grid_rut``, one soil; else the contact's), soil energy and power.

    The surface work of the loads accumulates here: sum of F_z dH over the loads, with dH
    the surface change of each load's column in the last terrain update (zero without one).
    ``heading_in[None]`` is the heading frame (a field: a matrix argument costs ~0.15 ms
    of Python per launch).

    Health: the ERROR_* bits found in this interval's state go into ``health_io`` (a serial
    pass over values this kernel reads anyway: no extra launch, no copy).

    A serial task of the row's two halves, the tire's (func_wheel_row_tire) and the soil's
    (func_wheel_row_soil); kernels.wheel_interval's pipelined interval runs them apart."""
    ti.loop_config(serialize=True)
    for _ in range(1):
        vals = func_wheel_row_tire(t, pass_index, r_e, heading_in, rigid, tire, soil, grid_box, grid_bottom,
                                   buried_depth, health_io)
        func_wheel_row_soil(vals, row, t, rut_offset, half_width, soil, law, terrain, totals_in, grid_rut,
                            surface_work_io, health_io, buffer_out)


# the row's values as func_wheel_row_tire hands them to func_wheel_row_soil: WHEEL_COLUMNS,
# then the axle's y (where the soil's half reads the rut)
ROW_STAGE = len(WHEEL_COLUMNS) + 1
SOIL_COLUMNS = tuple(WHEEL_COLUMNS.index(c) for c in ("rut_depth_m", "soil_energy_j", "soil_power_w",
                                                       "surface_work_j"))


@ti.func
def func_wheel_row_tire(t, pass_index, r_e, heading_in: ti.template(), rigid: ti.template(), tire: ti.template(),
                        soil: ti.template(), grid_box: ti.template(), grid_bottom, buried_depth,
                        health_io: ti.template()):
    """The row's values from the tire and its contact (func_record_wheel; the soil's columns
    SOIL_COLUMNS left 0), ROW_STAGE long; its checks into ``health_io``.  Also takes the
    contact's normal work since the last row into its totals."""
    nm, n_nodes = ti.static(tire.nm_kernel, tire.pos.shape[0])
    X, V, W, drive_frame, pos, f_contact = ti.static(tire.X, tire.V, tire.W, tire.drive_frame, tire.pos,
                                                     tire.f_contact)
    heading = heading_in[None]
    Xs, Vs, Ws = X[None], V[None], W[None]
    for c in ti.static(range(3)):
        if func_absurd(Xs[c]) or func_absurd(Vs[c]) or func_absurd(Ws[c]):
            func_flag(health_io, ERROR_NOT_FINITE, -1, t, Xs[c] + Vs[c] + Ws[c])
    if Xs[0] < grid_box[None][0] or Xs[0] > grid_box[None][1] or Xs[1] < grid_box[None][2] or \
            Xs[1] > grid_box[None][3]:
        func_flag(health_io, ERROR_OFF_GRID, -1, t, Xs[0])
    spin = ti.Vector([drive_frame[None][0, 1], drive_frame[None][1, 1], drive_frame[None][2, 1]])
    F = ti.Vector([0.0, 0.0, 0.0])
    M = ti.Vector([0.0, 0.0, 0.0])
    sink = ti.Vector([0.0, 0.0, 0.0])
    n_contact = 0
    p_max = 0.0
    for n in range(n_nodes):
        soil.normal_work_total[None] += soil.normal_work[n]
        soil.normal_work[n] = ti.Vector([0.0, 0.0])
        f = f_contact[n]
        F += f
        M += (pos[n] - Xs).cross(f)
        plane = n // nm
        if ti.static(rigid):
            plane = 2
        sink[plane] = ti.max(sink[plane], -pos[n][2])
        z = pos[n][2]
        if func_absurd(z) or func_absurd(pos[n][0]) or func_absurd(pos[n][1]):
            func_flag(health_io, ERROR_NOT_FINITE, n, t, z)
        elif z < grid_bottom:
            func_flag(health_io, ERROR_BELOW_GRID, n, t, z)
        elif -z > buried_depth:
            func_flag(health_io, ERROR_BURIED, n, t, z)
        if soil.pressure[n] > 0.0:
            n_contact += 1
            p_max = ti.max(p_max, soil.pressure[n])
    if ti.static(rigid):
        sink[0] = sink[2]
        sink[1] = sink[2]
    Fh = heading.transpose() @ F
    Mh = heading.transpose() @ M
    hx = ti.Vector([heading[0, 0], heading[1, 0], heading[2, 0]])
    hy = ti.Vector([heading[0, 1], heading[1, 1], heading[2, 1]])
    vx = Vs.dot(hx)
    vy = Vs.dot(hy)
    omega = Ws.dot(spin)
    slip = func_slip_ratio(omega, r_e, vx)
    return ti.Vector([t, ti.cast(pass_index, float), Xs[0], vx, omega, slip,
                      ti.atan2(vy, ti.max(ti.abs(vx), 1e-12)) * 180.0 / 3.141592653589793,
                      Fh[0], Fh[1], Fh[2], Mh[0], -M.dot(spin), Mh[2], sink[0], sink[1], sink[2],
                      0.0, 0.0, 0.0, 0.0,
                      ti.cast(n_contact, float), p_max, soil.normal_work_total[None][0],
                      soil.normal_work_total[None][1], Xs[1]])


@ti.func
def func_wheel_row_soil(vals, row, t, rut_offset, half_width, soil: ti.template(), law: ti.template(),
                        terrain: ti.template(), totals_in: ti.template(), grid_rut: ti.template(),
                        surface_work_io: ti.template(), health_io: ti.template(), buffer_out: ti.template()):
    """The row's soil columns (SOIL_COLUMNS) into ``vals`` (func_wheel_row_tire's), the
    loads' surface work, and the row into ``buffer_out[row]``."""
    load_xy_in, load_force_in, load_count_in, surface_change_in = ti.static(
        terrain.load_xy, terrain.load_force, terrain.load_count, terrain.surface_change)
    # rut: mean over the wheel's width of the column rut a fixed distance behind the axle
    prm = soil.prm[None]
    nx, ny = soil.lowest.shape[0], soil.lowest.shape[1]
    for k in range(load_count_in[None]):
        ci, cj, inside = ct.func_column(load_xy_in[k][0], load_xy_in[k][1], prm, nx, ny)
        if inside:
            surface_work_io[None] += load_force_in[k][2] * surface_change_in[ci, cj]
    rut_sum = 0.0
    rut_n = 0
    x_axle, y_axle = vals[2], vals[ROW_STAGE - 1]
    i = ti.cast(ti.floor((x_axle - rut_offset - prm.origin[0]) / prm.dx), ti.i32)
    for j in range(ny):
        yc = prm.origin[1] + (j + 0.5) * prm.dx
        if 0 <= i < nx and ti.abs(yc - y_axle) <= half_width:
            if ti.static(grid_rut):      # one soil: the grid's surface is the rut
                rut_sum += -terrain.surface[i, j]
            else:
                rut_sum += -soil.surface[i, j] + func_bekker_rut(soil.surface[i, j], soil.lowest[i, j], prm.k,
                                                                 prm.n, prm.k0, prm.a_u, prm.plastic, law)
            rut_n += 1
    tot = totals_in[None]
    if func_absurd(tot[1] * 1e-12):            # J: only NaN and inf are absurd here
        func_flag(health_io, ERROR_SOIL_NOT_FINITE, -1, t, tot[1])
    out = vals
    out[SOIL_COLUMNS[0]] = rut_sum / ti.max(1, rut_n)
    out[SOIL_COLUMNS[1]] = tot[1]
    out[SOIL_COLUMNS[2]] = tot[3]
    out[SOIL_COLUMNS[3]] = surface_work_io[None]
    for c in ti.static(range(len(WHEEL_COLUMNS))):
        buffer_out[row, c] = out[c]
