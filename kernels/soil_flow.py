"""One soil (``coupling.surface: one_soil``): the soil a Bekker rut holds that the grid's
compaction does not explain is displaced into berms beside the track (MODEL 5c).

The Bekker contact (kernels.contact) sinks each column to its memory z_u and lets it
rebound along Wong's line to the plastic rut r_b = z_u - rebound.  The grid's density law
compacts the same column by s_c = sum_k (h_0 - m_k / rho_p,k), its plastic settlement.  The
rest of the rut, d = max(0, r_b - s_c), is not volume change: it is soil pushed out of the
column, as SCM's bulldozing flow moves it.  Here it moves sideways, half to each side of
the track, spread evenly over ``berm_columns`` columns from the first column on that side
that the tread has never touched (chosen once per source column, so that the flow is
reversible: when the grid's compaction catches up with the rut, the compaction lags the
stress by tau, d shrinks and its berm with it).  Soil volume is conserved exactly:
the berms hold what the ruts lost, less what left the grid at its edges (counted).

The grid's surface is then base + sum of cell heights + berm - d: the rut of every
output, within the compaction's elastic part of the contact's rut.  The contact sees the
berms: its surface is the berm field (soil above the undisturbed level), and the
memory of a column that receives berm rises with it, so the berm is virgin soil to a
tread that reaches it.

This module holds Taichi funcs only; it never imports ``engine``.
"""
import taichi as ti

from . import contact as ct
from . import spread as sp
from . import subsoil_stress as ss

UNSET = -1          # berm_from: no target chosen yet
OFF_GRID = -2       # berm_from: no untouched column on that side (the soil leaves the grid)


@ti.func
def func_column_sinkage(H, lowest):
    """Largest sinkage z_u of a column: its memory below its undisturbed (berm) surface."""
    return ti.max(0.0, H - lowest)


@ti.func
def func_find_berm(i, j, s: ti.template(), axis: ti.template(), lo, hi, origin, spacing, berm_in: ti.template(),
                   lowest_in: ti.template()):
    """Index along the lateral ``axis`` of the first column from (i, j) in direction s (+1 or
    -1) whose memory has never gone below its surface and whose centre lies outside the
    loads' lateral extent [lo, hi] (so that no berm lands where the tread has yet to
    reach: at the front of the patch the edges of the track are still untouched);
    OFF_GRID if none."""
    n_b = ti.static(berm_in.shape[axis])
    c = j if ti.static(axis == 1) else i
    found = OFF_GRID
    step = c + s
    line = func_line_of(axis, i, j)
    while 0 <= step < n_b and found == OFF_GRID:
        ii, jj = func_line_column(axis, line, step)
        centre = origin + (step + 0.5) * spacing
        if (centre < lo or centre > hi) and lowest_in[ii, jj] >= berm_in[ii, jj] - 1e-9:
            found = step
        step += s
    return found


@ti.func
def func_spread_berm(i, j, start, s: ti.template(), share, axis: ti.template(), n_cols: ti.template(),
                     berm_io: ti.template(), lowest_io: ti.template(), offset_io: ti.template(),
                     surface_io: ti.template(), surface_change_io: ti.template(), live: ti.template(),
                     live_lowest_io: ti.template()):
    """Add ``share`` (m over one column) evenly to n_cols columns from ``start`` outwards in
    direction s; returns what fell off the grid (m over one column).  ``live`` (static):
    also raise ``live_lowest_io`` where ``lowest_io`` is raised (func_displace)."""
    n_b = ti.static(berm_io.shape[axis])
    lost = 0.0
    each = share / n_cols
    if start == OFF_GRID:
        lost = share
    else:
        line = func_line_of(axis, i, j)
        for q in range(n_cols):
            c = start + s * q
            if 0 <= c < n_b:
                ii, jj = func_line_column(axis, line, c)
                # an untouched column's memory is its surface: it rises with the berm
                if lowest_io[ii, jj] >= berm_io[ii, jj] - 1e-9:
                    lowest_io[ii, jj] = lowest_io[ii, jj] + each
                    if ti.static(live):
                        live_lowest_io[ii, jj] = live_lowest_io[ii, jj] + each
                berm_io[ii, jj] = berm_io[ii, jj] + each
                offset_io[ii, jj] = offset_io[ii, jj] + each
                surface_io[ii, jj] = surface_io[ii, jj] + each
                surface_change_io[ii, jj] = surface_change_io[ii, jj] + each
            else:
                lost += each
    return lost


@ti.func
def func_displace(
    # Model: the contact's parameters (kernels.contact.params_type), grid constants:
    prm, h0: float, cell_area: float, axis: ti.template(), n_cols: ti.template(), half_track: float,
    # State in (regions_in[0..n_regions-1]: the columns to visit, their union; bbox_in: the
    # loads' box, xmin, xmax, ymin, ymax):
    mass_in: ti.template(), rho_p_in: ti.template(), regions_in: ti.template(), n_regions: ti.template(),
    bbox_in: ti.template(),
    # State in/out:
    lowest_io: ti.template(), displaced_io: ti.template(), berm_from_io: ti.template(), berm_io: ti.template(),
    offset_io: ti.template(), surface_io: ti.template(), surface_change_io: ti.template(),
    displacement_work_io: ti.template(),
    # ``live`` (static): lowest_io is a copy of the contact's memory taken before the tire
    # moved on (the pipelined interval, kernels.wheel_interval), and live_lowest_io the
    # memory itself, raised wherever the copy is (an untouched column rises with its berm):
    live: ti.template(), live_lowest_io: ti.template(),
    # Out: (displaced, berm, left the grid) volumes, m^3, running totals per line along the
    # track (indexed by the coordinate along it; their sum is the grid's)
    flow_io: ti.template(),
):
    """Bring every column of the regions (the exact update: the loads' reach now and at the
    two updates before; the fast one: where a band compacted now and the contact's box) to
    d = max(0, r_b - s_c), move the change of d into its berms (module docstring) and keep
    the work of the displacement per column (J).  A column outside them keeps its d: neither
    its plastic settlement nor its memory changed since it was last visited."""
    nz = ti.static(mass_in.shape[2])
    # no berm inside the loads' lateral extent, nor within half a tread of its middle (at
    # touch-down only the middle of the tread bears yet)
    box = bbox_in[None]
    mid = 0.5 * (box[2 * axis] + box[2 * axis + 1])
    lo = ti.min(box[2 * axis], mid - half_track)
    hi = ti.max(box[2 * axis + 1], mid + half_track)
    u = regions_in[0]
    for r in ti.static(range(1, n_regions)):
        u = ss.func_union(u, regions_in[r])
    along = ti.static(1 - axis)
    # One task per line along the track, its columns across in order: a column's berms land
    # on its own line (func_find_berm and func_spread_berm never leave it), so lines are
    # independent and each is summed in one fixed order.  Columns of one line in parallel
    # would add to the same berm columns in thread order: the berms, the surface and the
    # memory would differ in their last bits from run to run on two threads.  So each field
    # update below has one writer, and is written as a load and a store: in a parallel task
    # Taichi makes += on a field an atomic add (a compare-and-swap loop for floats on the
    # CPU) whatever the writers.
    first = u[2 * along]
    n_lines = ti.max(u[2 * along + 1] - first, 0)
    # the lines dealt to the threads in turn (kernels.spread: a loop of at most 512 would run
    # on one thread)
    for m in range(sp.func_spread_range(n_lines)):
        offset = sp.func_spread_item(m, n_lines)
        if offset < n_lines:
            line = first + offset
            moved = ti.Vector([0.0, 0.0, 0.0])
            for c in range(u[2 * axis], u[2 * axis + 1]):
                i, j = func_line_column(axis, line, c)
                moved += func_displace_column(prm, h0, cell_area, axis, n_cols, lo, hi, nz, mass_in, rho_p_in, i,
                                              j, lowest_io, displaced_io, berm_from_io, berm_io, offset_io,
                                              surface_io, surface_change_io, displacement_work_io, live,
                                              live_lowest_io)
            flow_io[line] = flow_io[line] + moved


@ti.func
def func_line_column(axis: ti.template(), line, c):
    """The grid column (i, j) at index ``c`` across the track on ``line``, the index along
    the track of a line of columns across it (``axis``: the grid's axis across the track,
    Terrain.berm_axis, along which a berm spreads); func_line_of inverts it."""
    i, j = line, c
    if ti.static(axis == 0):
        i, j = c, line
    return i, j


@ti.func
def func_line_of(axis: ti.template(), i, j):
    """The line of columns across the track that grid column (i, j) lies on, as an index
    along the track (func_line_column)."""
    line = i
    if ti.static(axis == 0):
        line = j
    return line


@ti.func
def func_displace_column(prm, h0, cell_area, axis: ti.template(), n_cols: ti.template(), lo, hi, nz: ti.template(),
                         mass_in: ti.template(), rho_p_in: ti.template(), i, j, lowest_io: ti.template(),
                         displaced_io: ti.template(), berm_from_io: ti.template(), berm_io: ti.template(),
                         offset_io: ti.template(), surface_io: ti.template(), surface_change_io: ti.template(),
                         displacement_work_io: ti.template(), live: ti.template(), live_lowest_io: ti.template()):
    """func_displace on column (i, j); returns the volumes (displaced, into berms, off the
    grid) it moved now, m^3.  [lo, hi]: where no berm may land, across the track."""
    moved = ti.Vector([0.0, 0.0, 0.0])
    z_u = func_column_sinkage(berm_io[i, j], lowest_io[i, j])
    if z_u > 0.0:
        settle = 0.0
        for k in range(nz):
            settle += h0 - mass_in[i, j, k] / rho_p_in[i, j, k]
        d_new = ti.max(0.0, ct.func_wong_rut(z_u, prm.k, prm.n, prm.k0, prm.a_u, prm.plastic) - settle)
        delta = d_new - displaced_io[i, j]
        if delta != 0.0:
            sides = berm_from_io[i, j]
            if sides[0] == UNSET:
                sides = ti.Vector([
                    func_find_berm(i, j, -1, axis, lo, hi, prm.origin[axis], prm.dx, berm_io, lowest_io),
                    func_find_berm(i, j, 1, axis, lo, hi, prm.origin[axis], prm.dx, berm_io, lowest_io)])
                berm_from_io[i, j] = sides
            # the work of pushing it out: the contact's pressure on the column now, which is
            # on Bekker's virgin line whenever d grows (d grows only with z_u); when the
            # compaction catches up and d shrinks, its work shrinks in proportion
            if delta > 0.0:
                displacement_work_io[i, j] = (displacement_work_io[i, j]
                                              + ct.func_bekker_pressure(z_u, prm.k, prm.n) * delta * cell_area)
            else:
                displacement_work_io[i, j] *= d_new / displaced_io[i, j]      # (Taichi has no atomic *=)
            displaced_io[i, j] = d_new
            offset_io[i, j] = offset_io[i, j] - delta
            surface_io[i, j] = surface_io[i, j] - delta
            surface_change_io[i, j] = surface_change_io[i, j] - delta
            lost = func_spread_berm(i, j, sides[0], -1, 0.5 * delta, axis, n_cols, berm_io, lowest_io,
                                    offset_io, surface_io, surface_change_io, live, live_lowest_io)
            lost += func_spread_berm(i, j, sides[1], 1, 0.5 * delta, axis, n_cols, berm_io, lowest_io,
                                     offset_io, surface_io, surface_change_io, live, live_lowest_io)
            moved = ti.Vector([delta, delta - lost, lost]) * cell_area
    return moved
