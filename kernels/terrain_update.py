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
"""
import taichi as ti

from . import compaction as kc
from . import contact as ct
from . import soil_flow as sf
from . import subsoil_stress as ss


@ti.func
def func_terrain_prepare(terrain: ti.template()):
    """The loads' box and the columns they reach (kernels.subsoil_stress.func_prepare_loads)."""
    ss.func_prepare_loads(terrain.load_xy, terrain.load_half, terrain.load_count, ti.static(terrain.reach),
                          ti.static(terrain.origin[0]), ti.static(terrain.origin[1]), ti.static(terrain.dx),
                          ti.static(terrain.shape[0]), ti.static(terrain.shape[1]), terrain.bbox, terrain.region)


@ti.func
def func_terrain_stress(terrain: ti.template()):
    """sigma of every cell by direct summation, one task per run of cells with one nu."""
    # (nu, 2 nu or -1, cutoff factor, lanes, k0, k1, footprint points along, across)
    for g in ti.static(terrain.stress_groups):
        ss.func_stress_grid(g[0], g[1], g[2], g[3], ti.static(terrain.origin[0]), ti.static(terrain.origin[1]),
                            ti.static(terrain.dx), g[4], g[5], terrain.depth, terrain.load_xy, terrain.load_force,
                            terrain.load_axis, terrain.load_half, g[6], g[7], terrain.load_count, terrain.bbox,
                            terrain.stress_cap, terrain.region, terrain.sigma)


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
def func_terrain_displace(terrain: ti.template(), contact: ti.template()):
    """One soil: the rut the grid's compaction does not explain goes to berms
    (kernels.soil_flow.func_displace); compiled in only for a Bekker contact with
    ``coupling.surface: one_soil``."""
    if ti.static(terrain.displaces):
        sf.func_displace(contact.prm[None], ti.static(terrain.h0), ti.static(terrain.cell_area),
                         ti.static(terrain.berm_axis), ti.static(terrain.berm_columns),
                         ti.static(terrain.berm_clearance), terrain.mass, terrain.rho_p,
                         terrain.region, terrain.bbox, contact.lowest, terrain.displaced, terrain.berm_from,
                         terrain.berm, terrain.surface_offset, terrain.surface, terrain.surface_change,
                         terrain.displacement_work, terrain.flow)


@ti.kernel
def kernel_terrain_displace(terrain: ti.template(), contact: ti.template()):
    func_terrain_displace(terrain, contact)


@ti.kernel
def kernel_terrain_stress(terrain: ti.template(), direct: ti.template()):
    """Box and reach of the current loads, then (``direct``) their stress."""
    func_terrain_prepare(terrain)
    if ti.static(direct):
        func_terrain_stress(terrain)


@ti.kernel
def kernel_terrain_compact(terrain: ti.template(), dt: float):
    func_terrain_compact(terrain, dt)


@ti.kernel
def kernel_terrain_update(terrain: ti.template(), contact: ti.template(), n_nodes: ti.i32, cap: ti.template(),
                          dt: float):
    """A wheel run's terrain update in one launch: the contact's mean reactions of the
    interval become the load list (kernels.contact.func_loads_to_terrain), then box and
    reach, stress by direct summation, compaction over dt, and (one soil) the displaced
    soil's berms."""
    ct.func_loads_to_terrain(n_nodes, contact, cap, terrain.load_xy, terrain.load_force, terrain.load_axis,
                             terrain.load_half, terrain.load_count, terrain.stress_cap)
    func_terrain_prepare(terrain)
    func_terrain_stress(terrain)
    func_terrain_compact(terrain, dt)
    func_terrain_displace(terrain, contact)


@ti.kernel
def kernel_contact_loads(terrain: ti.template(), contact: ti.template(), n_nodes: ti.i32, cap: ti.template()):
    """The contact's mean reactions become the terrain's load list (no terrain update)."""
    ct.func_loads_to_terrain(n_nodes, contact, cap, terrain.load_xy, terrain.load_force, terrain.load_axis,
                             terrain.load_half, terrain.load_count, terrain.stress_cap)
