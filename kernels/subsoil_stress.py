"""Vertical subsoil stress from surface point forces: Froehlich-Boussinesq + Cerruti.

For a surface force with vertical (downward) part W and horizontal part H at
horizontal offset d = (cell - load) from a cell at depth z (R^2 = |d|^2 + z^2):

    sigma_z = nu W z^nu / (2 pi R^(nu+2))                     (Froehlich-Boussinesq)
            + nu (nu - 2) (H . d) z^(nu-1) / (2 pi R^(nu+2))  (Cerruti, nu-generalised)

Compression is positive.  At nu = 3 both terms are the elastic solutions; the
Cerruti constant nu (nu - 2) is the one whose first moment integrates to H z for
every nu (MODEL.md section 4).  Written with t = z^2 / R^2 the pair costs one
division:  z^nu / R^(nu+2) = t^(nu/2) / R^2.

Powers.  ``t^(nu/2)`` is built at compile time from products, ``sqrt`` and
``sqrt(sqrt)`` when 2 nu is an integer (nu = 3, 3.5, 4, ...) and falls back to a
run-time ``ti.pow`` otherwise (about 25x slower on CPU).  ``nu_quarters`` is the
static selector: ``round(2 nu)`` for the fast path, ``-1`` for the general one.

Gather form: every cell loops over the loads (no atomics).  A pair is
``p (a W_k + b (H_k . d) / z)`` with ``p = t^(nu/2) / R^2``, ``a = nu / (2 pi)`` and
``b = nu (nu - 2) / (2 pi)``; the cells of one column block share the x-y part.

Influence cutoff (grid kernel only): a cell whose horizontal distance to the
bounding box of all loads exceeds ``f z`` is skipped (sigma = 0), where
``(1 + f^2)^(-(nu+2)/2) = eps``: every load then contributes less than ``eps`` of
the value it would have on its own axis at that depth.  The force carried by the
skipped part of a plane is at most ``eps^(nu/(nu+2))`` of W (1 % for eps = 1e-3,
nu = 4); see :func:`cutoff_factor` and the tests.

This module holds Taichi kernels and funcs only; it never imports ``engine``.  Its float64
reference is ``engine.reference.point_load_kernels`` (held to it by tests/test_laws.py).
"""
import math

import taichi as ti

INV_TWO_PI = 1.0 / (2.0 * math.pi)


def nu_quarters(nu: float) -> int:
    """Static power selector: ``round(2 nu)`` if 2 nu is an integer, else ``-1``."""
    q = round(2.0 * nu)
    return int(q) if abs(2.0 * nu - q) < 1e-9 else -1


def cutoff_factor(nu: float, eps: float) -> float:
    """Radius factor f with (1 + f^2)^(-(nu+2)/2) = eps (point value relative to axis)."""
    if eps <= 0.0:
        return 1e30
    return math.sqrt(eps ** (-2.0 / (nu + 2.0)) - 1.0)


@ti.func
def func_pow_t(t, nu, q: ti.template()):
    """t^(nu/2); products and square roots when ``q = 2 nu`` is static, else ti.pow."""
    r = t * 0.0 + 1.0
    if ti.static(q < 0):
        r = ti.pow(t, 0.5 * nu)
    else:
        for _ in ti.static(range(q // 4)):
            r *= t
        if ti.static((q % 4) >= 2):
            r *= ti.sqrt(t)
        if ti.static((q % 4) % 2 == 1):
            r *= ti.sqrt(ti.sqrt(t))
    return r


@ti.func
def func_sum_loads(x, y, z, nu, q: ti.template(),
                   load_xy: ti.template(), load_force: ti.template(), n_loads):
    """Superposed sigma_z at (x, y, depth z > 0) of loads 0..n_loads-1 (z may be a vector of
    depths: the x-y part of each pair is then shared by them).

    Layout matters (measured, 80 x 80 x 20 cells, one thread, f32, nu = 4): LLVM
    vectorises the loop over loads, and with the loads in ``ti.Layout.SOA`` fields and
    the Boussinesq and Cerruti parts summed apart (``sv``, ``sh``) it ran at 2.9-3.2e9
    pairs/s (300 loads), against 1.9e9 for the array-of-structs fields and one sum
    (strided loads, and the per-lane ``a W + b (H . d) / z`` on the critical path).
    """
    sv, sh = func_load_range_sums(x, y, z * z, nu, q, load_xy, load_force, 0, n_loads)
    return func_pair_coefficients(z, nu, sv, sh)


@ti.func
def func_load_range_sums(x, y, z2, nu, q: ti.template(), load_xy: ti.template(), load_force: ti.template(), k0, k1):
    """func_sum_loads' two sums (sv: of p W, sh: of p (H . d)) over loads [k0, k1)."""
    sv = z2 * 0.0
    sh = z2 * 0.0
    for k in range(k0, k1):
        dx = x - load_xy[k][0]
        dy = y - load_xy[k][1]
        inv_r2 = 1.0 / (dx * dx + dy * dy + z2)
        p = func_pow_t(z2 * inv_r2, nu, q) * inv_r2
        f = load_force[k]
        sv += p * f[2]
        sh += p * (f[0] * dx + f[1] * dy)
    return sv, sh


@ti.func
def func_pair_coefficients(z, nu, sv, sh):
    """sigma_z from func_load_range_sums' sums: the pair coefficients a W and b H (module
    docstring), applied once per cell."""
    return (-nu * INV_TWO_PI) * sv + (nu * (nu - 2.0) * INV_TWO_PI) * sh / z


@ti.func
def func_sum_footprints(x, y, z, nu, q: ti.template(), load_xy: ti.template(), load_force: ti.template(),
                        load_axis: ti.template(), load_half: ti.template(), n_loads,
                        m_along: ti.template(), m_across: ti.template()):
    """func_sum_loads with each load spread evenly over its footprint, a rectangle of half
    sizes ``load_half[k]`` (along ``load_axis[k]``, a horizontal unit vector, and across
    it) centred on ``load_xy[k]``, by the midpoint rule on m_along x m_across points
    (static; 1 x 1 is the point load itself).

    Why: a tire node's reaction is the pressure on its share of the tread, not a point.
    Summed as points, the loads of a 3-plane tire left stripes with gaps under the tread
    in the top cells and overshot the contact pressure there by a factor of two, because
    a cell shallower than the spacing of the points sees each point's singular bulb. On
    a lattice of spacing s a cell at depth z reads the uniform pressure to 1.3 % when
    s <= z / 1.5 (nu 3-5): :func:`footprint_points` picks the counts per layer from that.
    """
    out = z * 0.0
    if ti.static(m_along == 1 and m_across == 1):
        out = func_sum_loads(x, y, z, nu, q, load_xy, load_force, n_loads)
    else:
        z2 = z * z
        sv = z * 0.0
        sh = z * 0.0
        share = 1.0 / (m_along * m_across)
        for k in range(n_loads):
            e = load_axis[k]
            h = load_half[k]
            f = load_force[k] * share
            for a, b in ti.static(ti.ndrange(m_along, m_across)):
                u = ((2 * a + 1) / m_along - 1.0) * h[0]
                w = ((2 * b + 1) / m_across - 1.0) * h[1]
                dx = x - (load_xy[k][0] + u * e[0] - w * e[1])
                dy = y - (load_xy[k][1] + u * e[1] + w * e[0])
                inv_r2 = 1.0 / (dx * dx + dy * dy + z2)
                p = func_pow_t(z2 * inv_r2, nu, q) * inv_r2
                sv += p * f[2]
                sh += p * (f[0] * dx + f[1] * dy)
        out = (-nu * INV_TWO_PI) * sv + (nu * (nu - 2.0) * INV_TWO_PI) * sh / z
    return out


def footprint_points(extent_m, depth_m: float, largest: int = 12) -> int:
    """Midpoint-rule points across a footprint of ``extent_m`` for a cell at ``depth_m``:
    spacing at most depth / 1.5 (see func_sum_footprints), 1 to ``largest``."""
    if extent_m <= 0.0:
        return 1
    return int(min(largest, max(1, math.ceil(1.5 * extent_m / depth_m - 1e-9))))


def load_fields(n: int):
    """(load_xy, load_force) fields for n loads in the layout func_sum_loads is fast with."""
    return (ti.Vector.field(2, float, n, layout=ti.Layout.SOA),
            ti.Vector.field(3, float, n, layout=ti.Layout.SOA))


def footprint_fields(n: int):
    """(load_axis, load_half): per load, the horizontal unit vector along its footprint and
    the footprint's half sizes (along, across), m; zero half sizes are point loads."""
    return (ti.Vector.field(2, float, n, layout=ti.Layout.SOA),
            ti.Vector.field(2, float, n, layout=ti.Layout.SOA))


@ti.data_oriented
class SubPointList:
    """A load list's footprints as their midpoint-rule sub-points (``m_along`` x ``m_across``
    per load, as func_sum_footprints spreads them), each with its share of the force:
    room for ``n_loads`` loads, and the count made (func_expand_footprints).

    Why: summed over this list with func_sum_loads (SOA loads, a loop LLVM vectorises), the
    main job (whose top cell takes 3 x 10 points a load) ran 8-11 % faster than through the
    footprint kernel's unrolled points, for the same pairs (docs/performance.md)."""

    def __init__(self, n_loads: int, m_along: int, m_across: int):
        self.m_along, self.m_across = int(m_along), int(m_across)
        self.xy, self.force = load_fields(max(1, int(n_loads) * self.m_along * self.m_across))
        self.count = ti.field(ti.i32, ())


# A binned list (BinnedSubPoints) sums, for a cell at depth z, the points of the columns
# whose centres lie within f z of the cell's own, f the reach beyond which a uniform load's
# points carry BIN_TOLERANCE of the cell's stress: a point r away adds (1 + r^2 / z^2)^(-(nu
# + 2) / 2) of what it adds straight above, so those beyond f z carry (1 + f^2)^(-nu / 2) of
# it, f = sqrt(BIN_TOLERANCE^(-2 / nu) - 1): 3 depths at nu 6, 5.5 at nu 4, 10 at nu 3.
# The tolerance sits ten times below the fast update's cutoff (1 % of a depth's axis
# stress) and twenty below its contract (2 % of each field's largest value).
BIN_TOLERANCE = 1e-3


def bin_reach_depths(nu: float) -> float:
    """f of the comment above: the reach of a binned cell, in depths, for Froehlich's nu."""
    return math.sqrt(BIN_TOLERANCE ** (-2.0 / nu) - 1.0)


def bin_half_width(depth_m: float, spacing_m: float, nu: float) -> int:
    """Columns on each side of a cell's own whose points a binned list sums for a cell at
    most ``depth_m`` deep (bin_reach_depths from the cell; it sits mid-column, so its own
    column already reaches half a spacing)."""
    reach = bin_reach_depths(nu) * depth_m
    return max(0, int(math.ceil((reach - 0.5 * spacing_m) / spacing_m - 1e-9)))


@ti.data_oriented
class BinnedSubPoints(SubPointList):
    """A SubPointList also sorted by the grid column each point lies over (func_bin_points),
    for the fast update's top cells: a cell sums the points of the columns within
    ``half_width`` of its own (bin_half_width) instead of every point.

    Why: a shallow cell needs many quadrature points a load (the main job's top cell 3 x
    10), and every column within its reach summed every one of them, though the points more
    than a few depths away carry almost nothing of its stress (BIN_TOLERANCE; measured in
    docs/performance.md, "The top cell's points binned by column").

    ``sorted_xy``, ``sorted_force``: the points in column order (row after row, i then j);
    ``bin_start[i, j]``: the first sorted point of column (i, j), ``bin_start[i, ny]`` the
    end of row i; written for the rows ``rows[0] .. rows[1]`` that hold points."""

    def __init__(self, n_loads: int, m_along: int, m_across: int, shape, half_width: int):
        super().__init__(n_loads, m_along, m_across)
        nx, ny = int(shape[0]), int(shape[1])
        n = max(1, int(n_loads) * self.m_along * self.m_across)
        self.sorted_xy, self.sorted_force = load_fields(n)
        self.point_column = ti.Vector.field(2, ti.i32, n)
        self.bin_start = ti.field(ti.i32, (nx, ny + 1))
        self.bin_cursor = ti.field(ti.i32, (nx, ny))
        self.rows = ti.field(ti.i32, 2)
        self.half_width = int(half_width)


def is_binned(sub) -> bool:
    """Whether a stress group's list is a BinnedSubPoints (static, for the kernels)."""
    return isinstance(sub, BinnedSubPoints)


@ti.func
def func_column_index(v, origin: float, spacing: float, n: ti.template()):
    """The index of the column (0 to n - 1) over coordinate v, the grid's edge beyond it."""
    return ti.min(ti.max(ti.cast(ti.floor((v - origin) / spacing), ti.i32), 0), n - 1)


@ti.func
def func_bin_points(origin_x: float, origin_y: float, spacing: float, sub: ti.template()):
    """Sort a BinnedSubPoints' points (its first count[None]) by the column each lies over (a
    counting sort, for a caller's serial loop, after func_expand_footprints); points beyond
    the grid go to its edge columns.  Only the rows that hold points are written."""
    nx, ny = ti.static(sub.bin_start.shape[0], sub.bin_start.shape[1] - 1)
    n = sub.count[None]
    lo, hi = nx, -1
    for m in range(n):
        p = sub.xy[m]
        ci = func_column_index(p[0], origin_x, spacing, nx)
        cj = func_column_index(p[1], origin_y, spacing, ny)
        sub.point_column[m] = ti.Vector([ci, cj])
        lo = ti.min(lo, ci)
        hi = ti.max(hi, ci)
    for i in range(lo, hi + 1):
        for j in range(ny + 1):
            sub.bin_start[i, j] = 0
    for m in range(n):                  # counted one slot on: the running sum then gives starts
        c = sub.point_column[m]
        sub.bin_start[c[0], c[1] + 1] += 1
    total = 0
    for i in range(lo, hi + 1):
        for j in range(ny + 1):
            total += sub.bin_start[i, j]
            sub.bin_start[i, j] = total
        for j in range(ny):
            sub.bin_cursor[i, j] = sub.bin_start[i, j]
    for m in range(n):
        c = sub.point_column[m]
        at = sub.bin_cursor[c[0], c[1]]
        sub.bin_cursor[c[0], c[1]] = at + 1
        sub.sorted_xy[at] = sub.xy[m]
        sub.sorted_force[at] = sub.force[m]
    sub.rows[0] = lo
    sub.rows[1] = hi


@ti.func
def func_sum_binned(x, y, z, nu, q: ti.template(), sub: ti.template(), i, j):
    """func_sum_loads over a BinnedSubPoints' points in the columns within its half_width of
    column (i, j) (func_bin_points): one contiguous run of sorted points per row."""
    ny = ti.static(sub.bin_start.shape[1] - 1)
    w = ti.static(sub.half_width)
    z2 = z * z
    sv = z * 0.0
    sh = z * 0.0
    j0 = ti.max(j - w, 0)
    j1 = ti.min(j + w + 1, ny)
    for ii in range(ti.max(i - w, sub.rows[0]), ti.min(i + w, sub.rows[1]) + 1):
        a, b = func_load_range_sums(x, y, z2, nu, q, sub.sorted_xy, sub.sorted_force, sub.bin_start[ii, j0],
                                    sub.bin_start[ii, j1])
        sv += a
        sh += b
    return func_pair_coefficients(z, nu, sv, sh)


@ti.func
def func_expand_footprints(load_xy_in: ti.template(), load_force_in: ti.template(), load_axis_in: ti.template(),
                           load_half_in: ti.template(), n_loads, sub: ti.template()):
    """The first ``n_loads`` loads' sub-points into ``sub`` (a SubPointList), for a caller's
    serial loop: the points and shares of func_sum_footprints, load after load (loops, not
    unrolled: a few thousand points once an interval, where 30 unrolled copies only added
    compile time)."""
    ma, mc = ti.static(sub.m_along, sub.m_across)
    share = 1.0 / (ma * mc)
    for k in range(n_loads):
        e = load_axis_in[k]
        h = load_half_in[k]
        c = load_xy_in[k]
        f = load_force_in[k] * share
        for a in range(ma):
            u = ((2 * a + 1) / ma - 1.0) * h[0]
            for b in range(mc):
                w = ((2 * b + 1) / mc - 1.0) * h[1]
                m = (k * ma + a) * mc + b
                sub.xy[m] = ti.Vector([c[0] + u * e[0] - w * e[1], c[1] + u * e[1] + w * e[0]])
                sub.force[m] = f
    sub.count[None] = n_loads * ma * mc


@ti.kernel
def kernel_stress_points(
    # Model:
    nu: float, q: ti.template(),
    # Loads in:
    load_xy_in: ti.template(), load_force_in: ti.template(), n_loads: ti.i32,
    # Cells in: (x, y, depth) per point
    point_in: ti.template(),
    # Out:
    sigma_out: ti.template(),
):
    """sigma_z at an arbitrary list of points (x, y, depth > 0)."""
    for m in point_in:
        c = point_in[m]
        sigma_out[m] = func_sum_loads(c[0], c[1], c[2], nu, q, load_xy_in, load_force_in, n_loads)


@ti.func
def func_box_region(load_xy_in: ti.template(), load_half_in: ti.template(), n_loads, reach: float,
                    origin_x: float, origin_y: float, spacing: float, nx: ti.i32, ny: ti.i32,
                    bbox_out: ti.template(), region_io: ti.template()):
    """Bounding box of the loads and the columns they reach, for a caller's serial loop (no
    top-level loop here: kernels.terrain_update.func_terrain_prepare, func_fast_schedule).

    ``bbox_out[None]`` = (xmin, xmax, ymin, ymax) of the loads, their footprints included.
    ``region_io``: [0] the columns within ``reach`` of the box now, [1] and [2] the two
    updates before.  ``reach`` = (largest cutoff factor) x (deepest cell depth), m.  A
    region is (i0, i1, j0, j1), half-open; empty without loads.  Stress is evaluated on the
    union of now and before (so cells that leave the reach are set back to zero once),
    compaction on the union of all three (so they are compacted under zero stress once
    more and their power returns to zero)."""
    lo = ti.Vector([1e30, 1e30])
    hi = ti.Vector([-1e30, -1e30])
    for k in range(n_loads):
        r = load_half_in[k].norm()           # the footprint lies within r of its centre
        lo = ti.min(lo, load_xy_in[k] - r)
        hi = ti.max(hi, load_xy_in[k] + r)
    bb = ti.Vector([lo[0], hi[0], lo[1], hi[1]])
    bbox_out[None] = bb
    region_io[2] = region_io[1]
    region_io[1] = region_io[0]
    r = ti.Vector([0, 0, 0, 0])
    if n_loads > 0:
        r = func_columns_near_box(bb, reach, origin_x, origin_y, spacing, nx, ny)
    region_io[0] = r


@ti.func
def func_columns_near_box(bb, reach, origin_x: float, origin_y: float, spacing: float, nx: ti.i32, ny: ti.i32):
    """The columns whose centres lie within ``reach`` (m) of the box bb = (xmin, xmax, ymin,
    ymax), and a column more on each side, clipped to the grid: a half-open region
    (i0, i1, j0, j1), never inverted."""
    r = ti.Vector([ti.max(0, ti.cast(ti.floor((bb[0] - reach - origin_x) / spacing - 0.5), ti.i32)),
                   ti.min(nx, ti.cast(ti.floor((bb[1] + reach - origin_x) / spacing - 0.5), ti.i32) + 2),
                   ti.max(0, ti.cast(ti.floor((bb[2] - reach - origin_y) / spacing - 0.5), ti.i32)),
                   ti.min(ny, ti.cast(ti.floor((bb[3] + reach - origin_y) / spacing - 0.5), ti.i32) + 2)])
    r[1] = ti.max(r[1], r[0])
    r[3] = ti.max(r[3], r[2])
    return r


@ti.func
def func_union(a, b):
    """Bounding union of two half-open regions (an empty one adds nothing)."""
    out = a
    if a[1] <= a[0] or a[3] <= a[2]:
        out = b
    elif b[1] > b[0] and b[3] > b[2]:
        out = ti.Vector([ti.min(a[0], b[0]), ti.max(a[1], b[1]), ti.min(a[2], b[2]), ti.max(a[3], b[3])])
    return out


def depth_lanes(n_cells: int) -> int:
    """Cells of one column summed together as a vector (the loads' x-y work is shared):
    the width in 4..12 that wastes the fewest lanes on a group of ``n_cells``, widest on
    a tie (a 10-cell group: 10; 14: 7; 20: 10; 24: 12)."""
    return min(range(12, 3, -1), key=lambda w: (-(-n_cells // w) * w - n_cells, -w)) if n_cells > 4 else n_cells


@ti.func
def func_stress_grid(
    # Model:
    nu: float, q: ti.template(), cutoff_f: float, lanes: ti.template(),
    # Grid:
    origin_x: float, origin_y: float, spacing: float, k_begin: ti.template(), k_end: ti.template(),
    depth_in: ti.template(),
    # Loads in (footprints: see func_sum_footprints; m_along x m_across points, static):
    load_xy_in: ti.template(), load_force_in: ti.template(), load_axis_in: ti.template(),
    load_half_in: ti.template(), m_along: ti.template(), m_across: ti.template(),
    count_in: ti.template(), bbox_in: ti.template(), cap_in: ti.template(), region_in: ti.template(),
    # Out:
    sigma_out: ti.template(),
):
    """sigma_z of the cells with layer index in [k_begin, k_end) (static), cut off by influence.

    Parallel over the columns of region_in[0] (the loads' reach now) and region_in[1]
    (at the last update: set back to zero); every other cell already holds zero.  Each
    column sums ``lanes`` cells at a time as one vector (static, see depth_lanes), so
    the horizontal part of every load-cell pair is computed once per column block and
    the depth lanes vectorise.  The blocks of a column are unrolled at compile time: a
    parallel loop over (column, block) cost 0.5 ms more per 128k cells in index
    arithmetic and clamping (1.1 against 0.65 ms with one load, 3.3 against 2.6 ms with
    33, one thread).  A block is skipped when the column lies beyond the reach of its
    deepest cell, and a cell beyond its own reach (the column's distance from the loads'
    box above ``cutoff_f`` x its depth) is set to zero as if its block had been skipped.
    ``depth_in[i, j, k]`` is the depth of the cell centre below its column's surface.
    Column (i, j) has its centre at ``origin + (i + 1/2, j + 1/2) * spacing``.
    ``cap_in[None] > 0`` caps the compressive stress at that value (seed 004 caps it at
    the surface contact pressure): summed point loads overshoot near the surface where
    the cell depth is below half the load spacing.
    """
    bb = bbox_in[None]
    cap = cap_in[None]
    n_loads = count_in[None]
    u = func_union(region_in[0], region_in[1])
    for i, j in ti.ndrange((u[0], u[1]), (u[2], u[3])):
        func_stress_column(nu, q, cutoff_f, lanes, origin_x, origin_y, spacing, k_begin, k_end, depth_in,
                           load_xy_in, load_force_in, load_axis_in, load_half_in, m_along, m_across, n_loads,
                           bb, cap, 0, i, j, sigma_out)


@ti.func
def func_stress_column(
    # Model, grid and loads as func_stress_grid (n_loads, bb, cap: its count, box and cap, read once):
    nu: float, q: ti.template(), cutoff_f: float, lanes: ti.template(), origin_x: float, origin_y: float,
    spacing: float, k_begin: ti.template(), k_end: ti.template(), depth_in: ti.template(),
    load_xy_in: ti.template(), load_force_in: ti.template(), load_axis_in: ti.template(),
    load_half_in: ti.template(), m_along: ti.template(), m_across: ti.template(), n_loads, bb, cap,
    # The group's sub-point list, whose points are then the loads (static; 0 or None: none):
    # a BinnedSubPoints is summed column by column (func_sum_binned):
    sub_points: ti.template(),
    # The column:
    i, j,
    # Out:
    sigma_out: ti.template(),
):
    """func_stress_grid's work on one column (i, j): its cells [k_begin, k_end), ``lanes`` at
    a time, for a caller's own loop over columns (kernels.terrain_update's fused fast update);
    with a binned ``sub_points``, over the points of the columns near (i, j) only."""
    x = origin_x + (i + 0.5) * spacing
    y = origin_y + (j + 0.5) * spacing
    ox = ti.max(0.0, ti.max(bb[0] - x, x - bb[1]))
    oy = ti.max(0.0, ti.max(bb[2] - y, y - bb[3]))
    off2 = ox * ox + oy * oy
    for blk in ti.static(range((k_end - k_begin + lanes - 1) // lanes)):
        k0 = ti.static(k_begin + blk * lanes)
        # the last block of a group may be short: its spare lanes repeat the last cell
        z = ti.Vector([depth_in[i, j, min(k0 + lane, k_end - 1)] for lane in ti.static(range(lanes))])
        s = z * 0.0
        if n_loads > 0 and off2 <= (cutoff_f * z.max()) ** 2:
            if ti.static(is_binned(sub_points)):
                s = func_sum_binned(x, y, z, nu, q, sub_points, i, j)
            else:
                s = func_sum_footprints(x, y, z, nu, q, load_xy_in, load_force_in, load_axis_in, load_half_in,
                                        n_loads, m_along, m_across)
            if cap > 0.0:
                s = ti.min(s, cap)
        for lane in ti.static(range(lanes)):
            if ti.static(k0 + lane < k_end):
                # beyond its own depth's reach a cell is zero like the skipped blocks, so
                # the cutoff does not depend on how the cells are blocked, and compaction
                # can pass the cell by (it is quiet at zero stress)
                sigma_out[i, j, k0 + lane] = s[lane] if off2 <= (cutoff_f * z[lane]) ** 2 else 0.0


@ti.func
def func_coarse_nodes(region, c: ti.template()):
    """The coarse nodes (ic0, ic1, jc0, jc1; half-open; node (ic, jc) sits on column (c ic,
    c jc)) around the fine columns of ``region`` (i0, i1, j0, j1), one beyond it on each
    side: the nodes func_interpolate reads there.  None for an empty region."""
    out = ti.Vector([0, 0, 0, 0])
    if region[1] > region[0] and region[3] > region[2]:
        out = ti.Vector([region[0] // c, (region[1] + c - 1) // c + 1, region[2] // c, (region[3] + c - 1) // c + 1])
    return out


@ti.func
def func_stress_coarse_node(
    # Model:
    nu: float, q: ti.template(), cutoff_f: float, lanes: ti.template(),
    # Grid (coarse: a node every ``c`` columns, static; node (ic, jc) sits on column (c ic, c jc)),
    # its levels: n_levels depths from z_first, h apart (static):
    origin_x: float, origin_y: float, spacing: float, c: ti.template(), z_first: ti.template(), h: ti.template(),
    n_levels: ti.template(),
    # Loads in (point loads: the coarse layers lie deeper than any footprint needs), their
    # count, box and cap, read once by the caller:
    load_xy_in: ti.template(), load_force_in: ti.template(), n_loads, bb, cap,
    # The node:
    ic, jc,
    # Out: (nodes x, nodes y, levels): sigma z^2 (N: it varies slowly with depth)
    coarse_out: ti.template(),
):
    """func_stress_grid's sums on a coarser lattice of columns and at fixed depths, for
    interpolation (func_interpolate), at node (ic, jc) of func_coarse_nodes' range, for a
    caller's loop over nodes (kernels.terrain_update.func_fast_coarse_stress).  Fixed
    depths because the cells' own depths differ from column to column by the compaction
    above them (under a rut by a good part of a cell), which a lattice of columns cannot
    follow.  The cutoff skips a node only beyond the reach of its deepest level plus the
    node spacing, so that every fine cell within its own reach interpolates from nodes
    that were summed."""
    margin = 1.5 * c * spacing
    x = origin_x + (c * ic + 0.5) * spacing
    y = origin_y + (c * jc + 0.5) * spacing
    ox = ti.max(0.0, ti.max(bb[0] - x, x - bb[1]))
    oy = ti.max(0.0, ti.max(bb[2] - y, y - bb[3]))
    off = ti.sqrt(ox * ox + oy * oy)
    for blk in ti.static(range((n_levels + lanes - 1) // lanes)):
        m0 = ti.static(blk * lanes)
        z = ti.Vector([z_first + h * min(m0 + lane, n_levels - 1) for lane in ti.static(range(lanes))])
        s = z * 0.0
        if n_loads > 0 and off <= cutoff_f * z.max() + margin:
            s = func_sum_loads(x, y, z, nu, q, load_xy_in, load_force_in, n_loads)
            if cap > 0.0:
                s = ti.min(s, cap)
        for lane in ti.static(range(lanes)):
            if ti.static(m0 + lane < n_levels):
                coarse_out[ic, jc, m0 + lane] = s[lane] * z[lane] * z[lane]


@ti.func
def func_interpolate(i, j, depth, c: ti.template(), z_first: ti.template(), h: ti.template(),
                     n_levels: ti.template(), coarse_in: ti.template()):
    """sigma at column (i, j) and ``depth`` from the nodes of func_stress_coarse_node: bilinear
    across the columns, linear in depth between levels (clamped to them), of sigma z^2."""
    ic = i // c
    jc = j // c
    tx = (i - c * ic) / c
    ty = (j - c * jc) / c
    t = ti.min(ti.max((depth - z_first) / h, 0.0), n_levels - 1.0)
    m = ti.min(ti.cast(ti.floor(t), ti.i32), n_levels - 2)
    w = t - m
    g0 = ((1.0 - tx) * ((1.0 - ty) * coarse_in[ic, jc, m] + ty * coarse_in[ic, jc + 1, m])
          + tx * ((1.0 - ty) * coarse_in[ic + 1, jc, m] + ty * coarse_in[ic + 1, jc + 1, m]))
    g1 = ((1.0 - tx) * ((1.0 - ty) * coarse_in[ic, jc, m + 1] + ty * coarse_in[ic, jc + 1, m + 1])
          + tx * ((1.0 - ty) * coarse_in[ic + 1, jc, m + 1] + ty * coarse_in[ic + 1, jc + 1, m + 1]))
    return ((1.0 - w) * g0 + w * g1) / (depth * depth)
