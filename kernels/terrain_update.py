"""The terrain's launches: each composes the stress, compaction and contact functions over
the state block of an ``engine.terrain.Terrain`` (its fields and its fixed geometry).

Why blocks and not flat argument lists: in taichi 1.7.4 every field passed as a
``ti.template()`` argument costs about 1.7 us of Python per launch (measured: 93 us for
a launch with 30 field arguments, 44 us with one block holding them), and every launch
costs 30-40 us more. A wheel run's terrain update was five launches with 80 field
arguments, about 0.5 ms per update, a quarter of real time at 2 ms updates before any
cell was computed. ``kernel_terrain_update`` does the whole update in one launch:
top-level loops of inlined functions stay separate tasks, serial or parallel, in order.

The functions keep their flat, commented parameter lists (what each reads and writes);
the block's fields are bound here. Grid geometry (origin, spacing, reach, the nu groups)
is read from the block at compile time: it is fixed for the life of a Terrain.

``kernel_terrain_update_fast`` is the fast update (``stress.update: fast``,
docs/performance.md "Fast soil update"): the cells are split into depth bands
(engine.terrain.FastBand), each updated every ``period`` intervals from the load list of
the interval of its largest load, the deepest ones summed on coarser columns and
interpolated.
"""
import taichi as ti

from . import compaction as kc
from . import contact as ct
from . import soil_flow as sf
from . import spread as sp
from . import subsoil_stress as ss

# a fast band's entries in a row of Terrain.band_work: its work (J), plastic work (J), power (W)
BAND_WORK = 3


def group_loads(sub_used, sub_points, n: int, group, xy, force, count):
    """What stress group ``n`` (a row of Terrain.stress_groups or FastBand.runs) sums, chosen
    at compile time: (xy, force, count field, footprint points along, across).  Its loads'
    sub-points, one point each, where the group has a list (sub_used[n]; expanded by
    func_expand_sub_points; a band's kernels.subsoil_stress.BinnedSubPoints is summed column
    by column, func_band_stress_column); else the loads ``xy``, ``force``, ``count`` with the
    group's own footprint points."""
    if sub_used[n]:
        sub = sub_points[n]
        return sub.xy, sub.force, sub.count, 1, 1
    return xy, force, count, group[6], group[7]


@ti.func
def func_expand_sub_points(sub_used: ti.template(), sub_points: ti.template(), xy: ti.template(),
                           force: ti.template(), axis: ti.template(), half: ti.template(), n_loads):
    """A load list (its first ``n_loads``) as sub-points for each stress group that sums them
    (sub_used[n]: kernels.subsoil_stress.SubPointList), for a caller's serial loop: the
    terrain's own list (func_terrain_prepare) and each due band's (func_fast_schedule)."""
    for n in ti.static(range(len(sub_points))):
        if ti.static(sub_used[n]):
            ss.func_expand_footprints(xy, force, axis, half, n_loads, sub_points[n])


@ti.func
def func_bin_sub_points(terrain: ti.template(), sub_points: ti.template()):
    """Each binned list of ``sub_points`` sorted by column (kernels.subsoil_stress.func_bin_points),
    for a caller's serial loop, after func_expand_sub_points."""
    for n in ti.static(range(len(sub_points))):
        if ti.static(ss.is_binned(sub_points[n])):
            ss.func_bin_points(ti.static(terrain.origin[0]), ti.static(terrain.origin[1]), ti.static(terrain.dx),
                               sub_points[n])


@ti.func
def func_terrain_prepare(terrain: ti.template(), expand: ti.template()):
    """The loads' box and the columns they reach (kernels.subsoil_stress.func_box_region)
    and, with ``expand`` (static), the terrain's sub-points (func_expand_sub_points), in one
    serial task.  Only the direct sums over every cell read those sub-points (the exact
    update, Terrain.compute_stress off the FFT path): the fast update's bands expand their
    own lists, and the FFT path grids the loads."""
    ti.loop_config(serialize=True)
    for _ in range(1):
        ss.func_box_region(terrain.load_xy, terrain.load_half, terrain.load_count[None], ti.static(terrain.reach),
                           ti.static(terrain.origin[0]), ti.static(terrain.origin[1]), ti.static(terrain.dx),
                           ti.static(terrain.shape[0]), ti.static(terrain.shape[1]), terrain.bbox, terrain.region)
        if ti.static(expand):
            func_expand_sub_points(terrain.sub_used, terrain.sub_points, terrain.load_xy, terrain.load_force,
                                   terrain.load_axis, terrain.load_half, terrain.load_count[None])


@ti.func
def func_terrain_stress(terrain: ti.template()):
    """sigma of every cell by direct summation, one task per run of cells with one nu."""
    # (nu, 2 nu or -1, cutoff factor, lanes, k0, k1, footprint points along, across)
    for n, g in ti.static(enumerate(terrain.stress_groups)):
        xy, force, count, m_along, m_across = ti.static(*group_loads(
            terrain.sub_used, terrain.sub_points, n, g, terrain.load_xy, terrain.load_force, terrain.load_count))
        ss.func_stress_grid(g[0], g[1], g[2], g[3], ti.static(terrain.origin[0]), ti.static(terrain.origin[1]),
                            ti.static(terrain.dx), g[4], g[5], terrain.depth, xy, force, terrain.load_axis,
                            terrain.load_half, m_along, m_across, count, terrain.bbox, terrain.stress_cap,
                            terrain.region, terrain.sigma)


@ti.func
def func_terrain_compact(terrain: ti.template(), dt):
    """The density law over dt under the current sigma (kernels.compaction.func_compact)."""
    kc.func_compact(terrain.rho_ks, terrain.c_index, terrain.cs_index, terrain.sigma_k, terrain.sigma_s,
                    terrain.decay, ti.static(terrain.with_osr), terrain.law, terrain.osr_rho_s, terrain.osr_v_i,
                    terrain.osr_l_y, terrain.osr_n, terrain.osr_lambda, terrain.osr_kappa, terrain.osr_kappa2,
                    terrain.osr_p_per_sigma, ti.static(terrain.cell_area), ti.static(terrain.base_z), dt, terrain.sigma,
                    terrain.mass, terrain.region, terrain.surface_offset, terrain.rho, terrain.rho_p,
                    terrain.sigma_yield, terrain.sigma_prev,
                    terrain.sigma_peak, terrain.energy, terrain.energy_plastic, terrain.power, terrain.depth,
                    terrain.surface, terrain.surface_change, terrain.totals)


@ti.func
def func_terrain_displace(terrain: ti.template(), contact: ti.template(), regions: ti.template(),
                          n_regions: ti.template()):
    """One soil: the rut the grid's compaction does not explain goes to berms
    (kernels.soil_flow.func_displace) on the columns of ``regions[0..n_regions-1]``;
    compiled in only for a Bekker contact with ``coupling.surface: one_soil``."""
    func_terrain_displace_from(terrain, contact, contact.lowest, False, regions, n_regions)


@ti.func
def func_terrain_displace_from(terrain: ti.template(), contact: ti.template(), memory: ti.template(),
                               live: ti.template(), regions: ti.template(), n_regions: ti.template()):
    """func_terrain_displace from the contact memory ``memory``: the contact's own, or
    (``live``, static) the copy the pipelined interval took before its tire moved on
    (kernels.wheel_interval; the contact's memory is raised wherever the copy is)."""
    if ti.static(terrain.displaces):
        sf.func_displace(contact.prm[None], ti.static(terrain.h0), ti.static(terrain.cell_area),
                         ti.static(terrain.berm_axis), ti.static(terrain.berm_columns),
                         ti.static(terrain.berm_clearance), terrain.mass, terrain.rho_p,
                         regions, n_regions, terrain.bbox, memory, terrain.displaced, terrain.berm_from,
                         terrain.berm, terrain.surface_offset, terrain.surface, terrain.surface_change,
                         terrain.displacement_work, live, contact.lowest, terrain.flow)


@ti.func
def func_copy_flow_memory(terrain: ti.template(), contact: ti.template()):
    """The contact memory and the berms on every line along the track that the one-soil
    flow visits now (terrain.flow_region[0]; a berm lands on its own line, anywhere across
    it) into ``terrain.flow_memory`` and ``terrain.flow_berm``: one serial task, a few
    thousand columns."""
    if ti.static(terrain.displaces):
        memory_out, berm_out = ti.static(terrain.flow_memory, terrain.flow_berm)
        axis = ti.static(terrain.berm_axis)
        along = ti.static(1 - axis)
        u = terrain.flow_region[0]
        n_across = ti.static(contact.lowest.shape[axis])
        ti.loop_config(serialize=True)
        for line in range(u[2 * along], u[2 * along + 1]):
            for c in range(n_across):
                i, j = sf.func_line_column(axis, line, c)
                memory_out[i, j] = contact.lowest[i, j]
                berm_out[i, j] = terrain.berm[i, j]


@ti.func
def func_terrain_displace_copied(terrain: ti.template(), contact: ti.template()):
    """The fast update's one-soil flow from the memory func_copy_flow_memory copied."""
    if ti.static(terrain.displaces):
        func_terrain_displace_from(terrain, contact, terrain.flow_memory, True, terrain.flow_region, 1)


@ti.kernel
def kernel_terrain_displace(terrain: ti.template(), contact: ti.template()):
    func_terrain_displace(terrain, contact, terrain.region, 3)


@ti.kernel
def kernel_terrain_stress(terrain: ti.template(), direct: ti.template()):
    """Box and reach of the current loads, then (``direct``) their stress."""
    func_terrain_prepare(terrain, direct)
    if ti.static(direct):
        func_terrain_stress(terrain)


@ti.kernel
def kernel_terrain_compact(terrain: ti.template(), dt: float):
    func_terrain_compact(terrain, dt)


@ti.kernel
def kernel_terrain_update(terrain: ti.template(), contact: ti.template(), n_nodes: ti.i32, cap: ti.template(),
                          dt: float):
    """A wheel run's terrain update in one launch (func_terrain_update)."""
    func_terrain_update(terrain, contact, n_nodes, cap, dt)


@ti.func
def func_terrain_update(terrain: ti.template(), contact: ti.template(), n_nodes, cap: ti.template(), dt):
    """A wheel run's terrain update: the contact's mean reactions of the interval become the
    load list (kernels.contact.func_loads_to_terrain), then box and reach, stress by direct
    summation, compaction over dt, and (one soil) the displaced soil's berms."""
    ct.func_loads_to_terrain(n_nodes, contact, cap, terrain.load_xy, terrain.load_force, terrain.load_axis,
                             terrain.load_half, terrain.load_count, terrain.stress_cap)
    func_terrain_prepare(terrain, True)
    func_terrain_stress(terrain)
    func_terrain_compact(terrain, dt)
    func_terrain_displace(terrain, contact, terrain.region, 3)


@ti.kernel
def kernel_contact_loads(terrain: ti.template(), contact: ti.template(), n_nodes: ti.i32, cap: ti.template()):
    """The contact's mean reactions become the terrain's load list (no terrain update)."""
    func_contact_loads(terrain, contact, n_nodes, cap)


@ti.func
def func_contact_loads(terrain: ti.template(), contact: ti.template(), n_nodes, cap: ti.template()):
    """kernel_contact_loads' work."""
    ct.func_loads_to_terrain(n_nodes, contact, cap, terrain.load_xy, terrain.load_force, terrain.load_axis,
                             terrain.load_half, terrain.load_count, terrain.stress_cap)


# --------------------------------------------------------------------------- fast update
@ti.func
def func_fast_schedule(terrain: ti.template(), dt, flush: ti.template()):
    """The fast update's serial part, after the interval's load list is made
    (kernels.contact.func_loads_to_terrain): each band keeps the load list of the interval
    with the largest total vertical load since its last update (its peak: the cells' peak
    stress, their plastic compaction and its work all follow the peaks of the load, which
    a rolling tire's nodes make oscillate by several per cent at the rate they pass); a band
    whose period is up takes it, with its box and regions (now, last update, the one
    before: as kernels.subsoil_stress.func_box_region), its interval dt and the decay
    exp(-dt / tau) of its cells.  A band is due early when the total load differs from its
    last update's by more than ``terrain.fast_load_change`` of it (a wheel dropped onto
    the soil, a step in the load).  A band not due gets empty regions: its stress and
    compaction tasks do nothing.  Sets the totals' update energy to zero and their power to
    the bands' not due (the due ones add theirs).  ``flush`` (static): no new loads; every
    band with time since its last update is due (Terrain.flush)."""
    ti.loop_config(serialize=True)
    for _ in range(1):
        n = terrain.load_count[None]
        w = 0.0
        for m in range(n):
            w += ti.max(0.0, -terrain.load_force[m][2])
        t = terrain.totals[None]
        power = 0.0
        surf = ti.Vector([0, 0, 0, 0])
        empty = ti.Vector([0, 0, 0, 0])
        for b in ti.static(terrain.bands):
            due = False
            if ti.static(flush):
                due = b.elapsed[None] > 0
            else:
                b.tick[None] += 1
                b.elapsed[None] += 1
                if w >= b.w_max[None]:
                    b.w_max[None] = w
                    for m in range(n):
                        b.xy[m] = terrain.load_xy[m]
                        b.force[m] = terrain.load_force[m]
                        b.axis[m] = terrain.load_axis[m]
                        b.half[m] = terrain.load_half[m]
                    b.count[None] = n
                    b.cap[None] = terrain.stress_cap[None]
                due = b.tick[None] >= b.period_now[None] or \
                    ti.abs(w - b.w_last[None]) > ti.static(terrain.fast_load_change) * b.w_last[None]
            b.sregion[None] = empty
            b.cregion[None] = empty
            if due:
                b.tick[None] = 0
                b.w_last[None] = b.w_max[None]
                b.w_max[None] = -1.0
                ss.func_box_region(b.xy, b.half, b.count[None], ti.static(b.reach), ti.static(terrain.origin[0]),
                                   ti.static(terrain.origin[1]), ti.static(terrain.dx), ti.static(terrain.shape[0]),
                                   ti.static(terrain.shape[1]), b.bbox, b.region)
                s_u = ss.func_union(b.region[0], b.region[1])
                c_u = ss.func_union(s_u, b.region[2])
                func_expand_sub_points(b.sub_used, b.sub_points, b.xy, b.force, b.axis, b.half, b.count[None])
                func_bin_sub_points(terrain, b.sub_points)
                b.sregion[None] = s_u
                b.cregion[None] = c_u
                dt_b = b.elapsed[None] * dt
                b.elapsed[None] = 0
                b.dt[None] = dt_b
                for kk in ti.static(range(b.k0, b.k1)):
                    tau = terrain.tau[kk]
                    terrain.fast_decay[kk] = ti.exp(-dt_b / tau) if tau > 0.0 else 0.0
                b.power[None] = 0.0
                surf = ss.func_union(surf, c_u)
            else:
                power += b.power[None]
        terrain.totals[None] = ti.Vector([0.0, t[1], t[2], power])
        # the surface is rebuilt where a band moved now or at the update before
        terrain.surf_region[1] = ss.func_union(surf, terrain.surf_region[0])
        terrain.surf_region[0] = surf
        # the one-soil flow visits the columns whose plastic settlement changed now (the due
        # bands' compaction) and those whose contact memory can have (the loads' box and one
        # node arc around it), across the whole grid along the berms' axis: a berm lands
        # beside its column, and the surface is rebuilt there now and at the next update
        flow = surf
        if ti.static(not flush):
            if n > 0:
                flow = ss.func_union(surf, func_flow_box(terrain, n))
        flow = func_across_berm_axis(terrain, flow)
        terrain.flow_region[1] = terrain.flow_region[0]
        terrain.flow_region[0] = flow


@ti.func
def func_across_berm_axis(terrain: ti.template(), r):
    """Region r (half-open, i0, i1, j0, j1) widened to the whole grid along the berms' axis
    (kernels.soil_flow spreads a column's berm along it at the same index across); an
    empty region stays empty."""
    out = r
    nx, ny = ti.static(terrain.shape[0], terrain.shape[1])
    if r[1] > r[0] and r[3] > r[2]:
        if ti.static(terrain.berm_axis == 0):
            out[0] = 0
            out[1] = nx
        else:
            out[2] = 0
            out[3] = ny
    return out


@ti.func
def func_flow_box(terrain: ti.template(), n_loads):
    """The columns whose contact memory can change this interval: those within one node arc
    and a column of the loads' box (terrain.bbox). Why an arc: the contact writes a loaded
    node's memory along its chord to the next node of the ring (kernels.contact), which
    reaches up to a whole arc beyond the node, while the box holds the loads' footprints,
    half an arc (load_half[k][0] is half the chord's horizontal length)."""
    arc = 0.0
    for k in range(n_loads):
        arc = ti.max(arc, 2.0 * terrain.load_half[k][0])
    return ss.func_columns_near_box(terrain.bbox[None], arc + ti.static(terrain.dx), ti.static(terrain.origin[0]),
                                    ti.static(terrain.origin[1]), ti.static(terrain.dx),
                                    ti.static(terrain.shape[0]), ti.static(terrain.shape[1]))


@ti.func
def func_fast_stress(terrain: ti.template()):
    """Each due band's stress: direct sums on its own columns (c = 1), one task per band, or
    on its coarse nodes, one task for every coarse band (the staged profile; the users'
    launch fuses it with the compaction, func_fast_columns)."""
    for b in ti.static(terrain.bands):
        if ti.static(b.c == 1):
            u = b.sregion[None]
            for i, j in ti.ndrange((u[0], u[1]), (u[2], u[3])):
                func_band_stress_column(terrain, b, i, j)
    func_fast_coarse_stress(terrain)


@ti.func
def func_band_stress_column(terrain: ti.template(), b: ti.template(), i, j):
    """Band b's direct stress sums on column (i, j), one run of cells with the same nu and
    footprint points after the other (kernels.subsoil_stress.func_stress_column)."""
    bb = b.bbox[None]
    cap = b.cap[None]
    for n, g in ti.static(enumerate(b.runs)):
        xy, force, count, m_along, m_across = ti.static(*group_loads(b.sub_used, b.sub_points, n, g, b.xy, b.force,
                                                                     b.count))
        ss.func_stress_column(g[0], g[1], g[2], g[3], ti.static(terrain.origin[0]), ti.static(terrain.origin[1]),
                              ti.static(terrain.dx), g[4], g[5], terrain.depth, xy, force, b.axis, b.half, m_along,
                              m_across, count[None], bb, cap, b.sub_points[n], i, j, terrain.sigma)


@ti.func
def func_fast_compact(terrain: ti.template()):
    """Each due band's density law over its own interval, band by band, then the surface
    (the staged profile's plan; the users' launch fuses it with the stress, func_fast_columns)."""
    func_clear_band_work(terrain)
    for b in ti.static(terrain.bands):
        u = b.cregion[None]
        for i, j in ti.ndrange((u[0], u[1]), (u[2], u[3])):
            w = func_band_compact_column(terrain, b, i, j)
            for c in ti.static(range(BAND_WORK)):
                terrain.band_work[i][BAND_WORK * b.index + c] += w[c]
    func_fast_band_sums(terrain)
    kc.func_surface_from_bands(ti.static(terrain.base_z), terrain.surf_region, terrain.flow_region,
                               terrain.band_height, terrain.surface_offset, terrain.surface, terrain.surface_change)


@ti.func
def func_band_compact_column(terrain: ti.template(), b: ti.template(), i, j):
    """Band b's density law on column (i, j) over the band's interval
    (kernels.compaction.func_compact_band_column on the terrain's fields); returns its work
    there (J: total, plastic) and its power (W)."""
    return kc.func_compact_band_column(
        terrain.rho_ks, terrain.c_index, terrain.cs_index, terrain.sigma_k, terrain.sigma_s, terrain.fast_decay,
        ti.static(terrain.with_osr), terrain.law, terrain.osr_rho_s, terrain.osr_v_i, terrain.osr_l_y,
        terrain.osr_n, terrain.osr_lambda, terrain.osr_kappa, terrain.osr_kappa2, terrain.osr_p_per_sigma, b.k0,
        b.k1, b.index, b.c, b.z_first, b.h_level, b.n_levels, ti.static(terrain.cell_area),
        ti.static(terrain.origin[0]), ti.static(terrain.origin[1]), ti.static(terrain.dx), terrain.cutoff_by_k,
        b.dt[None], b.sregion[None], b.bbox[None], b.coarse, terrain.mass, terrain.sigma, terrain.rho,
        terrain.rho_p, terrain.sigma_yield, terrain.sigma_prev, terrain.sigma_peak, terrain.energy,
        terrain.energy_plastic, terrain.band_height, terrain.power, terrain.depth, i, j)


@ti.func
def func_clear_band_work(terrain: ti.template()):
    """Zero ``terrain.band_work`` on the rows of func_fast_columns' region, for the plans
    that add their columns' work into it (the staged profile, a GPU)."""
    u = func_fast_columns_region(terrain)
    for i in range(u[0], u[1]):
        terrain.band_work[i] = ti.Vector([0.0] * terrain.band_work.n)


@ti.func
def func_fast_band_sums(terrain: ti.template()):
    """The due bands' work, held per row of columns in ``terrain.band_work`` (band b's
    total work, plastic work and power at components BAND_WORK b + 0, 1, 2), into the
    totals (this update, total, plastic, power) and each band's power: one serial task,
    rows in order, so the sums do not depend on which thread did which row.
    (func_fast_schedule set the totals' update energy to 0 and their power to the bands'
    not due.)"""
    u = func_fast_columns_region(terrain)
    ti.loop_config(serialize=True)
    for _ in range(1):
        for b in ti.static(terrain.bands):
            if b.cregion[None][1] > b.cregion[None][0]:          # due now
                e, e_p, power = 0.0, 0.0, 0.0
                for i in range(u[0], u[1]):
                    e += terrain.band_work[i][BAND_WORK * b.index]
                    e_p += terrain.band_work[i][BAND_WORK * b.index + 1]
                    power += terrain.band_work[i][BAND_WORK * b.index + 2]
                terrain.totals[None] += ti.Vector([e, e, e_p, power])
                b.power[None] += power


def has_coarse_bands(bands) -> bool:
    """Whether any fast-update band sums on coarse nodes (engine.terrain.FastBand.c > 1)."""
    return any(b.c > 1 for b in bands)


@ti.func
def func_fast_coarse_stress(terrain: ti.template()):
    """The due coarse bands' stress on their nodes (kernels.subsoil_stress.func_coarse_nodes
    around each band's stress region, empty when the band is not due), every coarse band's
    nodes in ONE parallel task, before the columns that interpolate them.

    Why one task for all of them: a parallel task costs a wake-up of the thread pool even
    when it has nothing to do (taichi 1.7.4 wakes its workers for an empty range too; 20-50
    us on the 2-core VM, depending on its spell), and a coarse band is due one
    interval in 8 or 16: a task per band was that cost every interval for each."""
    if ti.static(has_coarse_bands(terrain.bands)):
        # the items: on the CPU a row of nodes, dealt to the threads in turn (kernels.spread;
        # a row, so that two threads never write nodes side by side), on a GPU a node
        per_row = ti.static(sp.on_cpu())
        n_items = 0
        for b in ti.static(terrain.bands):
            if ti.static(b.c > 1):
                n_items += func_coarse_items(b, per_row)[1]
        for it in range(sp.func_spread_range(n_items)):
            t = sp.func_spread_item(it, n_items)
            first = 0                   # the index of the current band's first item
            for b in ti.static(terrain.bands):
                if ti.static(b.c > 1):
                    r, n_b = func_coarse_items(b, per_row)
                    nj = r[3] - r[2]
                    if first <= t < first + n_b:
                        ic, j0, j1 = r[0] + t - first, r[2], r[3]
                        if ti.static(not per_row):
                            m = t - first
                            ic, j0 = r[0] + m // nj, r[2] + m % nj
                            j1 = j0 + 1
                        bb = b.bbox[None]
                        cap = b.cap[None]
                        n_loads = b.count[None]
                        for jc in range(j0, j1):
                            for g in ti.static(b.runs):
                                ss.func_stress_coarse_node(g[0], g[1], g[2], ti.static(b.level_lanes),
                                                           ti.static(terrain.origin[0]),
                                                           ti.static(terrain.origin[1]), ti.static(terrain.dx), b.c,
                                                           b.z_first, b.h_level, b.n_levels, b.xy, b.force, n_loads,
                                                           bb, cap, ic, jc, b.coarse)
                    first += n_b


@ti.func
def func_coarse_items(b: ti.template(), per_row: ti.template()):
    """Coarse band b's nodes around its stress region (kernels.subsoil_stress.func_coarse_nodes)
    and their count as func_fast_coarse_stress' items: rows of nodes (``per_row``) or nodes."""
    r = ss.func_coarse_nodes(b.sregion[None], b.c)
    n = r[1] - r[0]
    if ti.static(not per_row):
        n *= r[3] - r[2]
    return r, n


@ti.func
def func_fast_columns(terrain: ti.template()):
    """The due bands' stress and compaction and the surface, column by column, in ONE
    parallel task (the fused fast update; with the coarse bands' nodes and the berms, three
    parallel tasks per interval instead of 17).

    Why one task: on the 2-core development machine every top-level parallel loop costs
    about 25 us on one thread and 53 us on two even when it has nothing to do (the thread
    pool's wake-up and join; measured with empty loops), and the band-by-band update had 17
    of them per interval: 0.9 ms of a 2.3 ms interval on two threads, and the reason two
    threads ran only 1.2x faster than one.  Fused, each column does what the separate loops
    did to it, in the same order (every due band's stress, then every due band's
    compaction from the top band down, then its surface), and a column depends only on
    itself (its cells' depths, heights and stress), so the result is the same; the coarse
    bands' nodes are summed before (func_fast_coarse_stress), and the berms after, because
    they write other columns.  The loop runs over the columns where the surface is rebuilt
    (a band moved now or at the update before, the one-soil flow's columns now and before),
    which hold every due band's compaction region."""
    u = func_fast_columns_region(terrain)
    if ti.static(sp.on_cpu()):
        # the rows of columns dealt to the threads in turn (kernels.spread): the work sits
        # under the tire; a row, not a column, so that two threads never write columns side
        # by side in one cache line
        n_rows = ti.max(u[1] - u[0], 0)
        for m in range(sp.func_spread_range(n_rows)):
            row = sp.func_spread_item(m, n_rows)
            if row < n_rows:
                func_fast_column_row(terrain, u, row)
    else:                       # a GPU thread per column
        func_clear_band_work(terrain)
        for i, j in ti.ndrange((u[0], u[1]), (u[2], u[3])):
            terrain.band_work[i] += func_fast_column(terrain, i, j)
    func_fast_band_sums(terrain)


@ti.func
def func_fast_columns_region(terrain: ti.template()):
    """func_fast_columns' columns (i0, i1, j0, j1, half-open): where the surface is rebuilt."""
    return ss.func_union(ss.func_union(terrain.flow_region[0], terrain.flow_region[1]), terrain.surf_region[1])


@ti.func
def func_fast_column_row(terrain: ti.template(), u, row):
    """func_fast_columns' work on row ``row`` of its region ``u``, column after column, and
    the row's bands' work into ``terrain.band_work`` (func_fast_band_sums)."""
    work = ti.Vector([0.0] * terrain.band_work.n)
    for j in range(u[2], u[3]):
        work += func_fast_column(terrain, u[0] + row, j)
    terrain.band_work[u[0] + row] = work


@ti.func
def func_fast_rows_taken(terrain: ti.template(), u):
    """func_fast_columns' rows of region ``u``, each taken by whichever worker asks first
    (``terrain.rows_taken``, reset to 0 before the task): inside the pipelined interval's
    task (kernels.wheel_interval), where one worker starts with the tire's sub-steps and
    joins when they are done.  A column depends only on itself, so which worker does a
    row changes nothing in the soil."""
    n_rows = ti.max(u[1] - u[0], 0)
    row = ti.atomic_add(terrain.rows_taken[None], 1)
    while row < n_rows:
        func_fast_column_row(terrain, u, row)
        row = ti.atomic_add(terrain.rows_taken[None], 1)


@ti.func
def func_fast_column(terrain: ti.template(), i, j):
    """func_fast_columns' work on column (i, j); returns its bands' work (as a row of
    ``terrain.band_work``, func_fast_band_sums)."""
    for b in ti.static(terrain.bands):
        if ti.static(b.c == 1):
            sr = b.sregion[None]
            if sr[0] <= i < sr[1] and sr[2] <= j < sr[3]:
                func_band_stress_column(terrain, b, i, j)
    work = ti.Vector([0.0] * terrain.band_work.n)
    for b in ti.static(terrain.bands):
        cr = b.cregion[None]
        if cr[0] <= i < cr[1] and cr[2] <= j < cr[3]:
            w = func_band_compact_column(terrain, b, i, j)
            for c in ti.static(range(BAND_WORK)):
                work[BAND_WORK * b.index + c] = w[c]
    kc.func_surface_column(ti.static(terrain.base_z), terrain.band_height, terrain.surface_offset, terrain.surface,
                           terrain.surface_change, i, j)
    return work


@ti.kernel
def kernel_terrain_update_fast(terrain: ti.template(), contact: ti.template(), n_nodes: ti.i32, cap: ti.template(),
                               dt: float):
    """The fast update in one launch (func_terrain_update_fast)."""
    func_terrain_update_fast(terrain, contact, n_nodes, cap, dt)


@ti.func
def func_terrain_update_fast(terrain: ti.template(), contact: ti.template(), n_nodes, cap: ti.template(), dt):
    """The fast update: the contact's load list (the terrain's ``load_*``
    fields, as kernel_terrain_update) and its reach, the bands' schedule and load lists,
    the due coarse bands' nodes, then the due bands' stress and compaction and the surface
    in one parallel task (func_fast_columns), and (one soil) the berms."""
    func_fast_update_before_columns(terrain, contact, n_nodes, cap, dt)
    func_fast_columns(terrain)
    func_terrain_displace(terrain, contact, terrain.flow_region, 1)


@ti.func
def func_fast_update_before_columns(terrain: ti.template(), contact: ti.template(), n_nodes, cap: ti.template(),
                                    dt):
    """The fast update up to its column task (func_terrain_update_fast): the load list, its
    reach, the bands' schedule and the due coarse bands' nodes."""
    ct.func_loads_to_terrain(n_nodes, contact, cap, terrain.load_xy, terrain.load_force, terrain.load_axis,
                             terrain.load_half, terrain.load_count, terrain.stress_cap)
    func_terrain_prepare(terrain, False)
    func_fast_schedule(terrain, dt, False)
    func_fast_coarse_stress(terrain)


@ti.kernel
def kernel_fast_loads(terrain: ti.template(), contact: ti.template(), n_nodes: ti.i32, cap: ti.template(),
                      dt: float):
    """The fast update's first stage alone (the staged profile): schedule, loads, reach."""
    ct.func_loads_to_terrain(n_nodes, contact, cap, terrain.load_xy, terrain.load_force, terrain.load_axis,
                             terrain.load_half, terrain.load_count, terrain.stress_cap)
    func_terrain_prepare(terrain, False)
    func_fast_schedule(terrain, dt, False)


@ti.kernel
def kernel_fast_stress(terrain: ti.template()):
    """The staged profile's stress stage: the due bands' stress, band by band (as func_fast_columns)."""
    func_fast_stress(terrain)


@ti.kernel
def kernel_fast_compact(terrain: ti.template()):
    """The staged profile's compaction stage: band by band, then the surface (as func_fast_columns)."""
    func_fast_compact(terrain)


@ti.kernel
def kernel_fast_displace(terrain: ti.template(), contact: ti.template()):
    """The staged profile's one-soil flow (as kernel_terrain_update_fast's)."""
    func_terrain_displace(terrain, contact, terrain.flow_region, 1)


@ti.kernel
def kernel_terrain_flush(terrain: ti.template(), dt: float):
    """The fast update's bands brought up to date without new loads (Terrain.flush)."""
    func_terrain_flush(terrain, dt)


@ti.kernel
def kernel_terrain_flush_displace(terrain: ti.template(), contact: ti.template(), dt: float):
    """kernel_terrain_flush, then the one-soil flow on the columns the bands settled, whose
    displaced soil their settlement lowers (a kernel of its own: the contact is a template
    argument, so a terrain without the flow does not compile a flush per contact)."""
    func_terrain_flush(terrain, dt)
    func_terrain_displace(terrain, contact, terrain.flow_region, 1)


@ti.func
def func_terrain_flush(terrain: ti.template(), dt):
    """Each band with time since its last update applies its held load list over that time."""
    func_fast_schedule(terrain, dt, True)
    func_fast_coarse_stress(terrain)
    func_fast_columns(terrain)
