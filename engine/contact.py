"""Tire-soil contact state: the fields that kernels.contact reads and writes, built from configs.

A :class:`SoilContact` belongs to one tire and one terrain grid.  It owns the per-node
contact state (shear displacement, pressure, accumulated reactions) and the per-column
Bekker memory (lowest elevation reached); its ``surface`` is the terrain's own surface
field when terrain feedback is on, so the contact sees the compacted ruts without a copy.
"""
from __future__ import annotations

import math
from typing import Any, Dict, Optional

import numpy as np
import taichi as ti

from . import backend, reference
from .config import ContactOptions, Soil, TerrainGrid, TireSpec
from ..kernels import contact as kc
from ..kernels import diagnostics as kd

LAWS = {"penalty": 0, "bekker": 1, "grahn": 2}


def node_contact_geometry(spec: TireSpec, n_alloc: int):
    """Per node: contact area (m^2), circumferential length (m), side (+1 left / -1 right sidewall, 0)."""
    nm = spec.masses_per_plane
    area, arc, side = np.zeros(n_alloc), np.zeros(n_alloc), np.zeros(n_alloc)
    if spec.model == "lumped_3layer":
        radii = [spec.unloaded_radius_m - spec.tread_height_m] * 2 + [spec.unloaded_radius_m]
        for plane, (r, s) in enumerate(zip(radii, (1.0, -1.0, 0.0))):
            sl = slice(plane * nm, (plane + 1) * nm)
            arc[sl] = 2 * math.pi * r / nm
            area[sl] = spec.width_m / 3.0 * arc[sl]
            side[sl] = s
    else:
        rows = spec.nodes_across
        for row in range(rows):
            sl = slice(row * nm, (row + 1) * nm)
            arc[sl] = 2 * math.pi * spec.unloaded_radius_m / nm
            area[sl] = spec.width_m / rows * arc[sl]
            if rows > 1 and row in (0, rows - 1):
                side[sl] = -1.0 if row == 0 else 1.0     # rows run from y = -b/2 to +b/2 (strip centres)
    return area, arc, side


def ring_successors(spec: TireSpec, n_alloc: int) -> np.ndarray:
    """Per node, the index of the next node of its ring (plane of the 3-layer tire, row of
    a rigid wheel: ``masses_per_plane`` nodes each, in angle order); itself for padding."""
    nm = spec.masses_per_plane
    rings = 3 if spec.model == "lumped_3layer" else spec.nodes_across
    n = np.arange(n_alloc)
    nxt = (n // nm) * nm + (n % nm + 1) % nm
    return np.where(n < rings * nm, nxt, n).astype(np.int32)


def contact_parameters(soil: Soil, options: ContactOptions, spec: TireSpec, grid: TerrainGrid) -> Dict[str, Any]:
    """The members of kernels.contact.params_type, from the configs (SI; flags 0 / 1)."""
    b = options.bekker_width_m or spec.width_m
    bk, sh = soil.bekker, soil.shear
    phi = math.radians(sh.friction_angle_deg)
    return {
        "k": reference.bekker_modulus(bk.k_c, bk.k_phi, b), "n": bk.n,
        "k0": bk.k0_pa_m, "a_u": bk.au_pa_m2,
        "cohesion": sh.cohesion_pa, "tan_phi": math.tan(phi), "k_x": sh.janosi_kx_m, "k_y": sh.janosi_ky_m,
        "gamma": soil.layers[0].density_kg_m3 * reference.G, "n_phi": reference.passive_earth_coefficient(phi),
        "k_pen": options.penalty_stiffness_pa_m, "c_pen": options.penalty_damping_pa_s_m,
        "grahn_a": options.grahn_velocity_exponent, "grahn_v0": options.grahn_reference_speed_m_s,
        "origin": list(grid.origin), "dx": grid.spacing_m,
        "shear": int(options.shear), "bulldoze": int(options.bulldozing),
        "plastic": int(options.unloading == "plastic"),
    }


class SoilContact(backend.StateBlock):
    """Contact state of one tire on one grid (see kernels.contact for the fields)."""

    def __init__(self, spec: TireSpec, n_alloc: int, soil: Optional[Soil] = None,
                 options: ContactOptions = ContactOptions(), grid: Optional[TerrainGrid] = None,
                 surface: Optional[ti.Field] = None):
        self.info = backend.ensure()
        real = self.info.real_np
        self.law = LAWS[options.normal_law]
        self.options = options
        shape = grid.shape[:2] if grid is not None else (1, 1)
        self.params_type = kc.params_type()
        self.prm = self.params_type.field(shape=())
        if soil is not None:
            # floats rounded to the runtime's precision here, as NumPy rounds them (the flags stay ints)
            values = {name: (v if isinstance(v, int) else np.asarray(v, dtype=np.float64).astype(real).tolist())
                      for name, v in contact_parameters(soil, options, spec, grid).items()}
            self.prm[None] = self.params_type(**values)
        self.own_surface = ti.field(float, shape)
        self.surface = surface if surface is not None else self.own_surface
        self.lowest = ti.field(float, shape)
        vec2 = lambda: ti.Vector.field(2, float, n_alloc)  # noqa: E731
        self.node_area, self.node_arc, self.node_side = (ti.field(float, n_alloc) for _ in range(3))
        area, arc, side = node_contact_geometry(spec, n_alloc)
        self.node_area.from_numpy(area.astype(real))
        self.node_arc.from_numpy(arc.astype(real))
        self.node_side.from_numpy(side.astype(real))
        # the next node of each node's ring (its neighbour along the tread), for the
        # memory of the tread between them (kernels.contact.func_remember_tread)
        self.node_next = ti.field(ti.i32, n_alloc)
        self.node_next.from_numpy(ring_successors(spec, n_alloc))
        self.shear_disp, self.tau, self.acc_xy, self.acc_dir = vec2(), vec2(), vec2(), vec2()
        self.pressure, self.acc_weight = ti.field(float, n_alloc), ti.field(float, n_alloc)
        self.acc_force = ti.Vector.field(3, float, n_alloc)
        self.acc_steps = ti.field(ti.i32, ())
        self.acc_pressure_max = ti.field(float, ())
        self.normal_work = vec2()                        # J per node since the last record
        self.normal_work_total = ti.Vector.field(2, float, ())
        self.n_alloc = n_alloc
        self._rut = None          # (nx, ny) output of bekker_rut, made on first use

    def reset_nodes(self) -> None:
        """Forget node contact state (a new placement); the soil's memory stays."""
        for f in (self.shear_disp, self.tau, self.acc_xy, self.acc_dir, self.pressure, self.acc_weight,
                  self.acc_force, self.normal_work):
            f.fill(0.0)
        self.acc_steps[None] = 0
        self.acc_pressure_max[None] = 0.0

    def bekker_rut(self) -> np.ndarray:
        """(nx, ny) rut depth of the Bekker memory after Wong's elastic rebound (m), by the
        same function the diagnostics kernel uses for the rut behind the wheel."""
        if self._rut is None:
            self._rut = ti.field(float, self.lowest.shape)
        kd.kernel_bekker_rut(self, self.law, self._rut)
        return self._rut.to_numpy().astype(np.float64)
