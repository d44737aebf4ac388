"""Tire models that own their fields: the 3-layer lumped-mass tire and the rigid wheel.

Geometry (MODEL.md section 2.1): ``Nm`` masses per plane at theta_a = 2 pi a / Nm (a = 0
at the bottom, theta growing in the rolling direction about +y), sidewall planes at
radius R_u - h and lateral offsets +b/3 (left) and -b/3 (right), the belt/tread plane
at R_u, y = 0.  Masses: m_tire / (3 Nm) each (sidewalls together 2/3 of m_tire, belt
1/3).  Rim: a solid cylinder of radius R_u - h and width b for its inertia.

``element_scale`` in the tire file turns the thesis' whole-tire element values into
per-element ones; :func:`engine.calibrate.calibrate_tire` finds the scales that
reproduce a measured rigid-ground load-deflection curve (replacing the thesis' rule of
dividing by the number of masses in contact).
"""
from __future__ import annotations

import math
from typing import Any, Dict, Optional

import numpy as np
import taichi as ti

from . import backend
from .reference import G
from .config import GroundContact, TireSpec  # noqa: F401  (re-exported for callers)
from ..kernels import tire_dynamics as kt

# Order of a passenger/light-truck tire's vertical stiffness: sets only the damping and
# block length of the static (dynamic-relaxation) solve, never the answer.
RELAXATION_STIFFNESS_N_M = 2e5


def element_values(spec: TireSpec) -> np.ndarray:
    """k1..k8 and c1..c7 after ``element_scale`` (c = fraction * k)."""
    e = spec.elements
    rim, ring = spec.element_scale.get("rim", 1.0), spec.element_scale.get("ring", 1.0)
    bend = spec.element_scale.get("bending", ring)
    lateral = spec.element_scale.get("lateral", rim)
    k = np.array([e.k1 * rim, e.k2 * rim, e.k3 * bend, e.k4 * ring, e.k5 * ring, e.k6 * ring, e.k7 * lateral,
                  e.k8 * ring])
    # Each damper takes its fraction of the spring it sits beside (kernel order c1..c7:
    # rim radial k1, rim circumferential k2, side-belt lateral k5, ring circumferential
    # k4, side-belt radial k6, side-belt circumferential k8, rim lateral k7).  Taking
    # c3 = 0.01 k3 literally would put the stiff bending spring's value on the soft
    # lateral element (relaxation time ~1 s after calibration), which no tire has.
    c = np.array(e.c_fraction) * k[[0, 1, 4, 3, 5, 7, 6]]
    return k, c


def tire_parameters(spec: TireSpec, ground: Optional[GroundContact] = None, global_damping: float = 0.0,
                    ground_z: float = 0.0, servo_speed: float = 0.05) -> Dict[str, Any]:
    """The members of kernels.tire_dynamics.params_type (SI): element stiffness k1..k8 as
    ``k`` and damping c1..c7 as ``c`` (:func:`element_values`; zeros for a rigid wheel),
    the rigid ground's penalty and friction, the global (dynamic-relaxation) damping, the
    ground height and the height servo's speed limit."""
    k, c = element_values(spec) if spec.model != "rigid" else (np.zeros(8), np.zeros(7))
    g = ground or GroundContact()
    return {"k": list(k), "c": list(c), "ground_k": g.stiffness_n_m, "ground_c": g.damping_n_s_m,
            "mu": g.friction, "friction_reg": g.friction_regularisation_m_s, "global_damp": global_damping,
            "ground_z": ground_z, "servo_speed": servo_speed}


def node_geometry(spec: TireSpec):
    """Undeformed node places u (rim frame), local axes e_c, e_r, masses; (N, 3) arrays."""
    R_u, b, h = spec.unloaded_radius_m, spec.width_m, spec.tread_height_m
    if spec.model == "lumped_3layer":
        nm = spec.masses_per_plane
        planes = [(R_u - h, b / 3.0), (R_u - h, -b / 3.0), (R_u, 0.0)]
        radii_y = [(r, y, 2 * math.pi * a / nm) for r, y in planes for a in range(nm)]
        mass = np.full(3 * nm, spec.tire_mass_kg / (3 * nm))
    else:
        # rigid wheel: rows across the width, optional lugs as extra radius at lug angles
        nm = spec.masses_per_plane
        rows = spec.nodes_across
        # each row stands for an equal strip b / rows of the tread, at the strip's centre
        # (midpoint rule): the strips tile the width, so the rows' Bekker memory covers
        # every column under the tread (edge rows on the edges left strips unwritten)
        ys = list((np.arange(rows) + 0.5 - rows / 2) * (b / rows))
        radii_y = []
        for y in ys:
            for a in range(nm):
                th = 2 * math.pi * a / nm
                r = R_u
                if spec.lug_count:
                    phase = (th * spec.lug_count / (2 * math.pi)) % 1.0
                    half = spec.lug_width_m / (2 * math.pi * R_u) * spec.lug_count / 2
                    if phase < half or phase > 1 - half:
                        r = R_u + spec.lug_height_m
                radii_y.append((r, y, th))
        mass = np.zeros(len(radii_y))
    u, ec, er = [], [], []
    for r, y, th in radii_y:
        e_r = np.array([-math.sin(th), 0.0, -math.cos(th)])     # a = 0 points down
        e_c = np.cross([0.0, 1.0, 0.0], e_r)
        u.append(r * e_r + np.array([0.0, y, 0.0]))
        ec.append(e_c)
        er.append(e_r)
    return np.array(u), np.array(ec), np.array(er), mass


def stable_time_step(spec: TireSpec, ground: Optional[GroundContact] = None) -> float:
    """Largest stable and energy-consistent time step of the tire (s).

    The elastic limit, 0.9 x 2 / omega_max with a Gershgorin bound on K / m of the
    elements integrated explicitly (the ground's explicit penalty damping shortens it by
    sqrt(1 + zeta^2) - zeta).  The ring's bending k3 and stretch k4 springs and its damper
    c4 are integrated implicitly (kernels.tire_dynamics.func_ring_implicit: stable for any
    dt), the rim and sidewall-belt dampers by backward Euler
    (kernels.tire_dynamics.func_implicit_local_damping): none of them sets a limit.  The
    explicit ones left are the rim-sidewall springs k1 k2 k7, the sidewall-belt springs
    k5 k6 k8 and the ground.  (Before the ring was implicit, the LTX's limit was 1.2e-4 s,
    set by the ring damper c4, with the bending spring k3 next at 1.5e-4 s.)
    """
    g = ground or GroundContact()
    if spec.model == "rigid":
        # the wheel bounces on every node in contact: take an eighth of the circumference
        rim_mass = spec.rim_mass_kg + spec.tire_mass_kg
        in_contact = max(4, spec.nodes_across * spec.masses_per_plane // 8)
        return 0.9 * 2.0 / math.sqrt(g.stiffness_n_m * in_contact / rim_mass)
    k1, k2, k3, k4, k5, k6, k7, k8 = element_values(spec)[0]
    m = spec.tire_mass_kg / (3 * spec.masses_per_plane)
    side = max(k1 + 2 * k6, k2 + 2 * k8, k7 + 2 * k5)
    belt = max(4 * k6, 4 * k8, 4 * k5)
    w = math.sqrt((max(side, belt) + g.stiffness_n_m) / m)
    zeta = g.damping_n_s_m / (2.0 * m * w)
    return 0.9 * 2.0 / w * (math.sqrt(1 + zeta ** 2) - zeta)


class Tire(backend.StateBlock):
    """A tire (lumped 3-layer or rigid) and its rim, as Taichi fields.

    Attributes:
        n_nodes: all nodes; nm_kernel: nodes per plane as the kernel sees them (rigid: padded to 3 planes).
        pos, vel: (N,) vec3 node state (world); f_contact: (N,) vec3 ground force per node.
        X, V, W, R: rim position, velocity, angular velocity (world), orientation matrix.
        rim_force, rim_torque: applied on the rim (world).  dof_held / dof_target: drivers.
        prm: 0-d struct of the run-time parameters (kernels.tire_dynamics.params_type, filled
            from :func:`tire_parameters` by :meth:`set_params`).
    """

    def __new__(cls, spec: TireSpec, ground: Optional[GroundContact] = GroundContact(),
                global_damping: float = 0.0, step_kernel: str = "auto"):
        # a built Tire of these arguments that nothing references any more is taken again,
        # with its fields and compiled kernels (engine.backend.taken_or_new); the whole spec
        # is the signature, so set_spec's element values need no check here
        return backend.taken_or_new(cls, (spec.model_dump_json(), None if ground is None else ground.model_dump_json(),
                                          float(global_damping), step_kernel))

    def __init__(self, spec: TireSpec, ground: Optional[GroundContact] = GroundContact(),
                 global_damping: float = 0.0, step_kernel: str = "auto"):
        if self._renew:                       # a built Tire of these arguments (see __new__)
            self._renew = False
            self.spec = spec                  # set_spec may have changed the old one's
            self.renew(global_damping)
            return
        self.info = backend.ensure()
        self.generation = self.info.generation
        # the sub-steps: one CPU thread (serial) or one GPU block (kernels.tire_dynamics
        # kernel_tire_substeps_block, CUDA only); auto takes the block on CUDA
        if step_kernel not in ("auto", "serial", "block"):
            raise ValueError(f"step_kernel must be auto, serial or block, not {step_kernel!r}")
        if step_kernel == "block" and self.info.arch != "cuda":
            raise ValueError("step_kernel 'block' needs arch=cuda (block barriers and shared memory)")
        self.block_step = step_kernel == "block" or (step_kernel == "auto" and self.info.arch == "cuda")
        self.spec = spec
        self.rigid = spec.model == "rigid"
        u, ec, er, mass = node_geometry(spec)
        self.n_nodes = len(u)
        self.nm_kernel = self.n_nodes // 3 if not self.rigid else (self.n_nodes + 2) // 3
        n_alloc = 3 * self.nm_kernel
        real = self.info.real_np
        pad = lambda a: np.concatenate([a, np.zeros((n_alloc - len(a),) + a.shape[1:])]).astype(real)  # noqa
        self.u_np = u
        self.mass_np = mass
        vec = lambda: ti.Vector.field(3, float, n_alloc)  # noqa: E731
        self.u, self.ec, self.er = vec(), vec(), vec()
        self.pos, self.vel, self.d, self.dd, self.f_elem, self.f_contact = vec(), vec(), vec(), vec(), vec(), vec()
        self.axis_c, self.axis_r = vec(), vec()      # nodes' world axes (work, per sub-step)
        # the ring's implicit step (kernels.tire_dynamics.func_ring_implicit): each node's
        # explicit velocity change of the sub-step, and the solve's work
        self.ring_dv, self.ring_work = vec(), vec()
        self.node_mass = ti.field(float, n_alloc)
        self.u.from_numpy(pad(u))
        self.ec.from_numpy(pad(ec))
        self.er.from_numpy(pad(er))
        self.node_mass.from_numpy(np.where(pad(mass) > 0, pad(mass), 1.0).astype(real))
        self.params_type = kt.params_type()          # after ti.init: its floats take the run's precision
        self.prm = self.params_type.field(shape=())
        self.X, self.V, self.W = (ti.Vector.field(3, float, ()) for _ in range(3))
        self.R = ti.Matrix.field(3, 3, float, ())
        self.inertia = ti.Matrix.field(3, 3, float, ())
        self.gravity = ti.Vector.field(3, float, ())
        self.rim_force, self.rim_torque = ti.Vector.field(3, float, ()), ti.Vector.field(3, float, ())
        self.dof_held = ti.Vector.field(6, ti.i32, ())
        self.dof_target = ti.Vector.field(6, float, ())
        self.drive_frame = ti.Matrix.field(3, 3, float, ())
        self.contact_total = ti.Vector.field(6, float, ())
        self.energy_out = ti.Vector.field(3, float, ())
        self.rim_mass = float(spec.rim_mass_kg + (spec.tire_mass_kg if self.rigid else 0.0))
        self.total_mass_kg = float(spec.rim_mass_kg + spec.tire_mass_kg)
        r_in = spec.unloaded_radius_m - spec.tread_height_m
        ixx = self.rim_mass * (3 * r_in ** 2 + spec.width_m ** 2) / 12.0
        self.inertia[None] = np.diag([ixx, 0.5 * self.rim_mass * r_in ** 2, ixx]).astype(real)
        self.ground = ground
        self.set_params(global_damping=global_damping)
        self.gravity[None] = [0.0, 0.0, -G]
        # a placeholder contact: rigid-ground and free-flight runs compile without soil
        from .contact import SoilContact

        self._no_soil = SoilContact(spec, n_alloc)
        self.soil_contact = self._no_soil
        self.place(height=spec.unloaded_radius_m + 0.01)
        self._built()

    # ------------------------------------------------------------------ set-up
    def renew(self, global_damping: float = 0.0) -> None:
        """The state of a new Tire of this spec, field for field: a reused Tire
        (engine.backend.taken_or_new; tests/test_tire.py compares every field with a new
        Tire's).  The soil is detached: WheelRun.rewind attaches its own again."""
        for f in (self.pos, self.vel, self.d, self.dd, self.f_elem, self.f_contact, self.axis_c, self.axis_r,
                  self.ring_dv, self.ring_work, self.contact_total, self.energy_out):
            f.fill(0.0)
        self.set_params(global_damping=global_damping)
        self.gravity[None] = [0.0, 0.0, -G]
        self._no_soil.reset_nodes()
        self.soil_contact = self._no_soil
        self.place(height=self.spec.unloaded_radius_m + 0.01)

    def set_params(self, global_damping: float = 0.0, ground_z: float = 0.0, servo_speed: float = 0.05) -> None:
        """Fill ``prm`` (kernels.tire_dynamics.params_type) from the spec, the ground and the
        arguments; see :func:`tire_parameters`."""
        real = self.info.real_np
        # floats rounded to the runtime's precision here, as NumPy rounds them
        values = {name: np.asarray(v, dtype=np.float64).astype(real).tolist()
                  for name, v in tire_parameters(self.spec, self.ground, global_damping, ground_z,
                                                 servo_speed).items()}
        self.prm[None] = self.params_type(**values)

    def set_spec(self, spec: TireSpec) -> None:
        """Change element values (same geometry and masses) without new fields or kernels."""
        if (spec.model, spec.masses_per_plane, spec.unloaded_radius_m, spec.width_m, spec.tread_height_m) != (
                self.spec.model, self.spec.masses_per_plane, self.spec.unloaded_radius_m, self.spec.width_m,
                self.spec.tread_height_m):
            raise ValueError("set_spec changes element values only; build a new Tire for a new geometry")
        self.spec = spec
        self.set_params()

    def place(self, height: float, x: float = 0.0, velocity=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0),
              orientation=None, y: float = 0.0) -> None:
        """Put the undeformed tire with its axle at (x, y, height), moving rigidly.

        ``orientation`` (3x3, rim frame to world; default identity) also becomes the
        drive frame of :meth:`hold`.  A rigid wheel's nodes are kept on the rim at the
        end of every sub-step; set its rim state through this method so the nodes start
        consistent with it.
        """
        X = np.array([x, y, height])
        Rm = np.eye(3) if orientation is None else np.asarray(orientation, float)
        V, W = np.array(velocity, float), np.array(omega, float)
        n_alloc = self.pos.shape[0]
        pos = np.zeros((n_alloc, 3))
        vel = np.zeros((n_alloc, 3))
        rel = self.u_np @ Rm.T
        pos[: self.n_nodes] = X + rel
        vel[: self.n_nodes] = V + np.cross(W, rel)
        real = self.info.real_np
        self.pos.from_numpy(pos.astype(real))
        self.vel.from_numpy(vel.astype(real))
        self.X[None], self.V[None], self.W[None] = X.astype(real), V.astype(real), W.astype(real)
        self.R[None] = Rm.astype(real)
        self.drive_frame[None] = Rm.astype(real)
        self.rim_force[None] = [0.0, 0.0, 0.0]
        self.rim_torque[None] = [0.0, 0.0, 0.0]
        self.dof_held[None] = [0, 0, 0, 0, 0, 0]
        self.dof_target[None] = [0.0] * 6

    def hold(self, held, target=None) -> None:
        """Drivers: held[c] = 1 holds DOF c at target[c] (m/s, rad/s): world x, y, z velocity,
        then the angular velocity about the drive frame's x (heading), y (spin), z axes."""
        self.dof_held[None] = [int(h) for h in held]
        self.dof_target[None] = list(target) if target is not None else [0.0] * 6

    def stable_dt(self) -> float:
        return stable_time_step(self.spec, self.ground)

    # ------------------------------------------------------------------ stepping
    def attach_soil(self, contact) -> None:
        """Make :meth:`step` use soil contact (an engine.contact.SoilContact) as the ground."""
        self.soil_contact = contact

    def ground_mode(self, ground: bool) -> int:
        if not ground:
            return kt.GROUND_NONE
        return kt.GROUND_SOIL if self.soil_contact is not self._no_soil else kt.GROUND_RIGID

    def step(self, n_sub: int, dt: float, ground: bool = True) -> None:
        """Advance ``n_sub`` sub-steps of ``dt`` in one launch; ``ground`` False: free flight."""
        kernel = kt.kernel_tire_substeps_block if self.block_step else kt.kernel_tire_substeps
        kernel(*self.substep_args(n_sub, dt, ground))

    def substep_args(self, n_sub: int, dt: float, ground: bool = True) -> tuple:
        """The arguments of the sub-step kernels (kernel_tire_substeps and its block and
        wheel-interval forms, kernels.wheel_interval, which start with the same ones)."""
        backend.require_generation(self.generation, "Tire")
        return (int(n_sub), float(dt), self.rim_mass, self.rigid, self.ground_mode(ground), self.soil_contact.law,
                self, self.soil_contact)

    def energy(self, dt: float = 0.0, ground: bool = True) -> Dict[str, float]:
        """Kinetic, elastic and ground-penalty energy (J); pass the run's ``dt`` to measure
        at the positions' time (see kernels.tire_dynamics.kernel_tire_energy)."""
        mode = kt.GROUND_RIGID if ground and self.ground_mode(True) == kt.GROUND_RIGID else kt.GROUND_NONE
        kt.kernel_tire_energy(0.5 * float(dt), self.nm_kernel, self.rigid, mode, self.prm, self.node_mass,
                              self.u, self.ec, self.er, self.rim_mass, self.inertia, self.X, self.V, self.W,
                              self.R, self.pos, self.vel, self.d, self.dd, self.axis_c, self.axis_r, self.f_elem,
                              self.energy_out)
        e = self.energy_out.to_numpy().astype(np.float64)
        return {"kinetic_j": e[0], "elastic_j": e[1], "ground_j": e[2], "total_j": float(e.sum())}

    def deformations(self) -> np.ndarray:
        """(N, 3) local deformations (c, y, r) of the last sub-step."""
        return self.d.to_numpy()[: self.n_nodes].astype(np.float64)

    def state(self) -> Dict[str, np.ndarray]:
        return {"X": self.X.to_numpy().astype(np.float64), "V": self.V.to_numpy().astype(np.float64),
                "W": self.W.to_numpy().astype(np.float64), "R": self.R.to_numpy().astype(np.float64),
                "pos": self.pos.to_numpy()[: self.n_nodes].astype(np.float64),
                "vel": self.vel.to_numpy()[: self.n_nodes].astype(np.float64),
                "f_contact": self.f_contact.to_numpy()[: self.n_nodes].astype(np.float64),
                "contact_total": self.contact_total.to_numpy().astype(np.float64)}


def static_load(tire: Tire, load_n: float, max_time_s: float = 3.0, tol_m: float = 1e-7,
                mass_scale: float = 100.0, dt: Optional[float] = None) -> Dict:
    """Press the rim vertically onto rigid ground (z = 0) until at rest (dynamic relaxation).

    The rim may move only vertically and carries the whole load (gravity off: the
    quarter-car rig of the thesis loads the tire through the hub), so the ground
    reaction at rest equals ``load_n``.  The static answer does not depend on the
    masses, so they are scaled by ``mass_scale`` during the solve (dt grows with its
    square root) and restored afterwards.  Returns load, deflection (rim-centre drop
    from first contact: R_u - z_rim, lugs included), contact length along x (span of
    the loaded nodes plus one node spacing), and the node state.  ``dt`` is the step
    at the true masses (default half the stable limit).
    """
    spec = tire.spec
    r_contact = spec.unloaded_radius_m + (spec.lug_height_m if spec.lug_count else 0.0)
    real = tire.info.real_np
    mass0, rim0, inertia0 = tire.node_mass.to_numpy(), tire.rim_mass, tire.inertia.to_numpy()
    tire.node_mass.from_numpy((mass0 * mass_scale).astype(real))
    tire.rim_mass, tire.inertia[None] = rim0 * mass_scale, (inertia0 * mass_scale).astype(real)
    tire.gravity[None] = [0.0, 0.0, 0.0]
    try:
        dt = (dt or 0.5 * tire.stable_dt()) * math.sqrt(mass_scale)
        w_vertical = math.sqrt(RELAXATION_STIFFNESS_N_M / tire.rim_mass)
        tire.set_params(global_damping=1.5 * w_vertical)
        tire.place(height=r_contact + 1e-4)
        tire.rim_force[None] = [0.0, 0.0, -float(load_n)]
        tire.hold([1, 1, 0, 1, 1, 1])
        block = max(1, int(0.2 / w_vertical / dt))
        last, t = None, 0.0
        while t < max_time_s * math.sqrt(mass_scale):
            tire.step(block, dt)
            t += block * dt
            z = float(tire.X.to_numpy()[2])
            if last is not None and abs(z - last) < tol_m:
                break
            last = z
        st = tire.state()
    finally:
        tire.node_mass.from_numpy(mass0)
        tire.rim_mass, tire.inertia[None] = rim0, inertia0
        tire.gravity[None] = [0.0, 0.0, -G]
        tire.set_params(global_damping=0.0)
    contact = st["f_contact"][:, 2] > 1e-6 * max(load_n, 1.0)
    xs = st["pos"][contact, 0]
    arc = 2 * math.pi * spec.unloaded_radius_m / spec.masses_per_plane
    length = float(xs.max() - xs.min() + arc) if contact.any() else 0.0
    return {"load_n": float(load_n), "ground_reaction_n": float(st["contact_total"][2]),
            "deflection_m": float(r_contact - st["X"][2]), "contact_length_m": length,
            "nodes_in_contact": int(contact.sum()), "state": st}


STATIC_COLUMNS = ["load_n", "deflection_m", "contact_length_m", "ground_reaction_n", "nodes_in_contact"]


def refuse_dt_above_limit(source: str, key: str, dt: float, spec: TireSpec, limit: float) -> None:
    """ConfigError naming the file, the key and the limit when ``dt`` exceeds the tire's limit."""
    if dt > limit:
        from .config import ConfigError

        raise ConfigError(f"{source}: {key}: {dt:.4g} s is above the stability limit of tire {spec.name} "
                          f"with {spec.masses_per_plane} masses per plane (expected <= {limit:.4g} s)")


def check_static_dt(sc, source: str = "<scenario>") -> float:
    """The tire's stability limit on the scenario's ground; a larger ``dt_s`` is a ConfigError."""
    limit = stable_time_step(sc.tire, sc.ground)
    if sc.dt_s is not None:
        refuse_dt_above_limit(source, "dt_s", sc.dt_s, sc.tire, limit)
    return limit


def run_static_load(sc, source: str = "<scenario>") -> Dict:
    """The ``static_load`` scenario: one static solve per load on rigid ground."""
    import time

    limit = check_static_dt(sc, source)
    tire = Tire(sc.tire, ground=sc.ground)
    wall0 = time.perf_counter()
    rows, loads = [], []
    fields = {"undeformed": tire.u_np + np.array([0.0, 0.0, sc.tire.unloaded_radius_m])}
    for k, f in enumerate(sc.loads_n):
        r = static_load(tire, f, dt=sc.dt_s)
        st = r.pop("state")
        rows.append([r[c] for c in STATIC_COLUMNS])
        loads.append(r)
        fields[f"deformed_{k}"] = st["pos"] - np.array([st["X"][0], st["X"][1], 0.0])
        fields[f"contact_force_{k}"] = st["f_contact"]
    fields["node_plane"] = np.arange(tire.n_nodes) // sc.tire.masses_per_plane    # plane (or row across)
    defl = np.array([r["deflection_m"] for r in loads])
    loads_arr = np.array(sc.loads_n, float)
    fit = np.polyfit(defl, loads_arr, 1) if len(loads_arr) > 1 else [loads_arr[0] / defl[0], 0.0]
    summary = {"scenario": "static_load", "tire": sc.tire.name, "masses_per_plane": sc.tire.masses_per_plane,
               "load_n": loads[-1]["load_n"], "deflection_m": loads[-1]["deflection_m"],
               "contact_length_m": loads[-1]["contact_length_m"], "loads": loads,
               "vertical_stiffness_n_m": float(fit[0]), "line_offset_n": float(fit[1]),
               "stable_dt_s": limit}
    if sc.measured_deflection_m:
        summary["measured_deflection_m"] = list(sc.measured_deflection_m)
        summary["relative_error"] = (defl / np.array(sc.measured_deflection_m) - 1.0).tolist()
    return {"timeseries": np.array(rows, float), "fields": fields, "summary": summary,
            "wall_time_s": time.perf_counter() - wall0, "sim_time_s": 0.0, "n_steps": len(rows)}
