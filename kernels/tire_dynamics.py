"""Tire dynamics: the 3-layer lumped-mass tire (or a rigid wheel) on a rigid rim, a block
of sub-steps per launch.

Nodes ``n = plane * Nm + a``; planes 0 left sidewall (+y), 1 right sidewall (-y),
2 belt/tread (centre); ``a`` is the angular index.  Each node has an undeformed place
``u`` in the rim frame and a local frame (circumferential e_c, lateral e_y, radial e_r)
fixed in the rim.  Its deformation is ``d = A^T (R^T (p - X)) - A^T u`` and its rate
``A^T R^T (v - V - w x (p - X))`` (zero under any rigid motion: frame invariance).

Elements (thesis Table 3-1; scalar measures s with force -(k s + c ds/dt) ds/dp):

    rim-sidewall  radial k1 c1, circumferential k2 c2, lateral k7 c7       s = d_m
    in-plane      radial difference k3, circumferential difference k4 c4   s = d_m(a+1) - d_m(a)
    side-belt     lateral k5 c3, radial k6 c5, circumferential k8 c6       s = d_m(belt) - d_m(side)

(each damper beside its own spring: engine.tire.element_values).

Every element is the gradient of a potential (or a Rayleigh dissipation function) of the
relative positions (velocities), so the rim receives exactly the reaction: force
``-sum f`` and torque ``-sum (p - X) x f``; momentum is conserved and an undamped tire
keeps its energy (up to the integrator's bounded oscillation).

Ground (static choice): none, a rigid plane z = ground_z with penalty stiffness/damping
per node and regularised Coulomb friction, or the soil (kernels.contact.func_soil_force,
evaluated every sub-step).  Integration: symplectic Euler for nodes and rim; the ring's
stiff linear elements (bending k3, stretch k4 and its damper c4) implicitly by one cyclic
tridiagonal solve per plane and component (func_ring_implicit), so that they set no
limit on the step (the LTX's was 1.2e-4 s, from c4, and 1.5e-4 s from k3; now 7e-4 s on
sandy loam, from the sidewall-belt springs); the rim-sidewall and sidewall-belt dampers
by backward Euler (func_implicit_local_damping); rim orientation by the exact rotation
of w dt (Rodrigues) and re-orthonormalisation.
Rim DOFs (world x, y, z; rotations about the drive frame's heading, spin and vertical
axes) may each be free or held at a prescribed velocity (drivers, engine.drivers).
``rigid`` (static) makes the nodes follow the rim: a rigid wheel, whose contact forces
act on the rim directly.

Parameters ``prm`` (a 0-d field of the struct params_type: element stiffness ``k`` and
damping ``c``, the rigid ground, the global damping, the servo speed) hold every run-time
number, so that changing one never recompiles.
"""
import taichi as ti

from . import contact as ct


def params_type():
    """The tire's run-time parameters as one typed struct (``Tire.prm`` is a 0-d field of it).

    ``k[0..7]`` are k1..k8 and ``c[0..6]`` c1..c7 (module docstring; a rigid wheel's are 0).
    Made after ``ti.init``: a struct's ``float`` members take the runtime's default float
    when the type is built, so a type built at import would be f32 in an f64 run.
    """
    return ti.types.struct(
        k=ti.types.vector(8, float),    # element stiffness k1..k8, N/m
        c=ti.types.vector(7, float),    # element damping c1..c7, N s/m
        ground_k=float,                 # rigid-ground penalty stiffness per node, N/m
        ground_c=float,                 # rigid-ground damping per node, N s/m
        mu=float,                       # rigid-ground Coulomb friction coefficient
        friction_reg=float,             # velocity (m/s) below which friction is viscous
        global_damp=float,              # 1/s, dynamic-relaxation damping on every mass
        ground_z=float,                 # rigid-ground height, m
        servo_speed=float,              # m/s, largest axle speed of the height servo
    )


# rim DOF drivers (dof_held): free, held at a target speed, axle height servo (z only)
HOLD_FREE = 0
HOLD_SPEED = 1
HOLD_HEIGHT = 2
HEIGHT_SERVO_TIME_S = 0.02

# ground (static): none, the rigid plane z = ground_z, or the soil (kernels.contact)
GROUND_NONE = 0
GROUND_RIGID = 1
GROUND_SOIL = 2


@ti.func
def func_node_world_axes(n, R, ec, er, axis_c, axis_r):
    """World-frame circumferential and radial axes of node n, once per sub-step: the
    elements, the dampers and the contact all use them."""
    axis_c[n] = R @ ec[n]
    axis_r[n] = R @ er[n]


@ti.func
def func_world_axes(n_nodes, R, ec, er, axis_c, axis_r):
    for n in range(n_nodes):
        func_node_world_axes(n, R, ec, er, axis_c, axis_r)


@ti.func
def func_axes(R, axis_c, axis_r, n):
    """Node n's local axes (c, y, r) in world frame; y is the rim's spin axis."""
    return axis_c[n], ti.Vector([R[0, 1], R[1, 1], R[2, 1]]), axis_r[n]


@ti.func
def func_project(Ec, Ey, Er, w):
    """Components (c, y, r) of world vector w on a node's local axes."""
    return ti.Vector([w.dot(Ec), w.dot(Ey), w.dot(Er)])


@ti.func
def func_world(Ec, Ey, Er, w):
    """World vector of local components w = (c, y, r) (the inverse of func_project)."""
    return w[0] * Ec + w[1] * Ey + w[2] * Er


@ti.func
def func_rodrigues(phi):
    ang = phi.norm()
    M = ti.Matrix.identity(float, 3)
    if ang > 1e-12:
        k = phi / ang
        K = ti.Matrix([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
        M = M + ti.sin(ang) * K + (1.0 - ti.cos(ang)) * (K @ K)
    return M


@ti.func
def func_orthonormalize(R):
    c0 = ti.Vector([R[0, 0], R[1, 0], R[2, 0]]).normalized()
    c1 = ti.Vector([R[0, 1], R[1, 1], R[2, 1]])
    c1 = (c1 - c0 * c0.dot(c1)).normalized()
    c2 = c0.cross(c1)
    return ti.Matrix.cols([c0, c1, c2])


@ti.func
def func_node_deformation(n, X, V, W, R, pos, vel, u, ec, er, axis_c, axis_r, d_out, dd_out):
    """Node n's local deformation d and its rate dd (module docstring)."""
    rel = pos[n] - X
    Ec, Ey, Er = func_axes(R, axis_c, axis_r, n)
    rest = ti.Vector([u[n].dot(ec[n]), u[n][1], u[n].dot(er[n])])     # in the rim frame
    d_out[n] = func_project(Ec, Ey, Er, rel) - rest
    dd_out[n] = func_project(Ec, Ey, Er, vel[n] - V - W.cross(rel))


@ti.func
def func_deformations(nm: ti.i32, X, V, W, R, pos, vel, u, ec, er, axis_c, axis_r, d_out, dd_out):
    for n in range(3 * nm):
        func_node_deformation(n, X, V, W, R, pos, vel, u, ec, er, axis_c, axis_r, d_out, dd_out)


@ti.func
def func_element_forces(nm: ti.i32, R, prm, axis_c, axis_r, d, dd, f_out, with_energy: ti.template()):
    """Element forces on every node into f_out (world frame); returns the elastic energy
    (``with_energy``, static; 0 otherwise, so the stepper does not pay for it).

    The springs k1..k8 and the ring's circumferential damper c4; the rim-sidewall and
    sidewall-belt dampers are integrated by the stepper (func_implicit_local_damping).
    One enumeration of the elements serves the forces and the energy, so the two can
    never disagree about which elements exist.
    """
    pe = 0.0
    for n in range(3 * nm):
        f_out[n] = ti.Vector([0.0, 0.0, 0.0])
    # rim - sidewall springs (planes 0 and 1): radial k1, circumferential k2, lateral k7
    for n in range(2 * nm):
        Ec, Ey, Er = func_axes(R, axis_c, axis_r, n)
        f_out[n] = f_out[n] + (-(prm.k[0] * d[n][2]) * Er - (prm.k[1] * d[n][0]) * Ec - (prm.k[6] * d[n][1]) * Ey)
        if ti.static(with_energy):
            pe += 0.5 * (prm.k[0] * d[n][2] ** 2 + prm.k[1] * d[n][0] ** 2 + prm.k[6] * d[n][1] ** 2)
    # in-plane neighbours: radial difference k3, circumferential difference k4 c4
    for n in range(3 * nm):
        plane = n // nm
        m = plane * nm + (n % nm + 1) % nm
        Ec_n, _, Er_n = func_axes(R, axis_c, axis_r, n)
        Ec_m, _, Er_m = func_axes(R, axis_c, axis_r, m)
        dr, dc = d[m][2] - d[n][2], d[m][0] - d[n][0]
        sr = prm.k[2] * dr
        sc = prm.k[3] * dc + prm.c[3] * (dd[m][0] - dd[n][0])
        f_out[n] = f_out[n] + (sr * Er_n + sc * Ec_n)
        f_out[m] = f_out[m] + (-sr * Er_m - sc * Ec_m)
        if ti.static(with_energy):
            pe += 0.5 * (prm.k[2] * dr * dr + prm.k[3] * dc * dc)
    # sidewall - belt at the same angle: lateral k5, radial k6, circumferential k8
    for n in range(2 * nm):
        b = 2 * nm + n % nm
        Ec, Ey, Er = func_axes(R, axis_c, axis_r, n)
        dy, dr, dc = d[b][1] - d[n][1], d[b][2] - d[n][2], d[b][0] - d[n][0]
        g = prm.k[4] * dy * Ey + prm.k[5] * dr * Er + prm.k[7] * dc * Ec
        f_out[n] = f_out[n] + g
        f_out[b] = f_out[b] + (-g)
        if ti.static(with_energy):
            pe += 0.5 * (prm.k[4] * dy * dy + prm.k[5] * dr * dr + prm.k[7] * dc * dc)
    return pe


@ti.func
def func_node_element_force(n, nm: ti.i32, R, prm, axis_c, axis_r, d, dd):
    """The element force on node n alone (world frame): func_element_forces gathered by the
    node instead of scattered by the element, for a step that runs the nodes in parallel
    (kernel_tire_substeps_block).  Each element is evaluated by both of its nodes, so it
    costs twice the scatter, but no two threads write the same node."""
    plane = n // nm
    a = n % nm
    Ec, Ey, Er = func_axes(R, axis_c, axis_r, n)
    f = ti.Vector([0.0, 0.0, 0.0])
    if plane < 2:           # rim - sidewall
        f += -(prm.k[0] * d[n][2]) * Er - (prm.k[1] * d[n][0]) * Ec - (prm.k[6] * d[n][1]) * Ey
    # in-plane: node n is the first node of the element to its successor, the second of
    # the element from its predecessor
    nxt = plane * nm + (a + 1) % nm
    prv = plane * nm + (a + nm - 1) % nm
    sr = prm.k[2] * (d[nxt][2] - d[n][2])
    sc = prm.k[3] * (d[nxt][0] - d[n][0]) + prm.c[3] * (dd[nxt][0] - dd[n][0])
    f += sr * Er + sc * Ec
    sr = prm.k[2] * (d[n][2] - d[prv][2])
    sc = prm.k[3] * (d[n][0] - d[prv][0]) + prm.c[3] * (dd[n][0] - dd[prv][0])
    f += -sr * Er - sc * Ec
    # sidewall - belt, in the sidewall node's frame
    if plane < 2:
        b = 2 * nm + a
        f += prm.k[4] * (d[b][1] - d[n][1]) * Ey + prm.k[5] * (d[b][2] - d[n][2]) * Er \
            + prm.k[7] * (d[b][0] - d[n][0]) * Ec
    else:
        for side in ti.static(range(2)):
            m = side * nm + a
            Ec_m, _, Er_m = func_axes(R, axis_c, axis_r, m)
            f -= prm.k[4] * (d[n][1] - d[m][1]) * Ey + prm.k[5] * (d[n][2] - d[m][2]) * Er_m \
                + prm.k[7] * (d[n][0] - d[m][0]) * Ec_m
    return f


# the ring's stiff linear parts, integrated implicitly (kernel_tire_substeps): the spring
# filter (M + RING_BETA dt^2 K) dv = dt F is symplectic Euler with a heavier mass for the
# stiff modes only; stable for any dt when RING_BETA >= 1/4 (1/2: a margin), its frequency
# error RING_BETA (omega dt)^2 / 2 on the slow modes (0.4 % for the LTX's first bending mode)
RING_BETA = 0.5


@ti.func
def func_ring_coefficients(nm: ti.i32, dt, prm, m):
    """Per unit node mass, the coupling a of the ring's implicit system on each plane,
    ((1 + 2 a) I - a (S + S^T)) x = b (S: the cyclic shift along the ring), for the
    circumferential components (the ring damper c4 by backward Euler and the stretch
    spring k4 by the filter) and the radial ones (the bending spring k3 by the filter)."""
    a_c = (dt * prm.c[3] + RING_BETA * dt * dt * prm.k[3]) / m
    a_r = RING_BETA * dt * dt * prm.k[2] / m
    return a_c, a_r


@ti.func
def func_ring_solve(nm: ti.i32, base, comp: ti.template(), a, work):
    """Solve ((1 + 2 a) I - a (S + S^T)) x = b in place on component ``comp`` of
    work[base .. base + nm), b on entry, x (times a / lam) on return; returns lam / a, the
    factor that completes x (1 when a = 0: x = b).

    The cyclic matrix factors as (a / lam) (I - lam S)(I - lam S^T), lam + 1 / lam = (1 + 2 a) / a,
    0 < lam < 1: two first-order cyclic recursions, each started from its exact periodic
    value sum_j lam^j b_(i-j) / (1 - lam^nm).  O(nm), no division in the loops.
    """
    scale = 1.0
    if a > 0.0:
        diag = 1.0 + 2.0 * a
        lam = 2.0 * a / (diag + ti.sqrt(diag * diag - 4.0 * a * a))     # the root below 1, no cancellation
        lam_n = ti.pow(lam, ti.cast(nm, float))
        inv = 1.0 / (1.0 - lam_n)
        s = work[base][comp] * 0.0
        p = s + 1.0
        for j in range(nm):                        # z_0 = sum_j lam^j b_(-j)
            s += p * work[base + (nm - j) % nm][comp]
            p *= lam
        z = s * inv
        work[base][comp] = z
        for i in range(1, nm):                     # z_i = b_i + lam z_(i-1)
            z = work[base + i][comp] + lam * z
            work[base + i][comp] = z
        s = z * 0.0
        p = s + 1.0
        for j in range(nm):                        # w_(nm-1) = sum_j lam^j z_(nm-1+j)
            s += p * work[base + (nm - 1 + j) % nm][comp]
            p *= lam
        w = s * inv
        work[base + nm - 1][comp] = w
        for k in range(1, nm):                     # w_i = z_i + lam w_(i+1)
            i = nm - 1 - k
            w = work[base + i][comp] + lam * w
            work[base + i][comp] = w
        scale = lam / a
    return scale


@ti.func
def func_ring_implicit(nm: ti.i32, dt, Xs, Rs, prm, node_mass, axis_c, axis_r, pos, vel, dv_in, work):
    """The ring's implicit step on the sub-step's velocity changes: ``dv_in[n]`` holds node
    n's explicit change (local c, y, r) from every force at the sub-step's start; the
    circumferential and radial parts are replaced by the solution of the ring system of
    each plane (func_ring_coefficients), and the rim takes the reaction of the change
    (the element forces the nodes felt).  Returns (force, torque) on the rim."""
    F = ti.Vector([0.0, 0.0, 0.0])
    T = ti.Vector([0.0, 0.0, 0.0])
    m = node_mass[0]
    a_c, a_r = func_ring_coefficients(nm, dt, prm, m)
    for n in range(3 * nm):
        work[n] = dv_in[n]
    sc = work[0][0] * 0.0
    sr = sc
    for plane in range(3):
        sc = func_ring_solve(nm, plane * nm, 0, a_c, work)
        sr = func_ring_solve(nm, plane * nm, 2, a_r, work)
    for n in range(3 * nm):
        Ec, Ey, Er = func_axes(Rs, axis_c, axis_r, n)
        change = (sc * work[n][0] - dv_in[n][0]) * Ec + (sr * work[n][2] - dv_in[n][2]) * Er
        vel[n] = vel[n] + change
        f = node_mass[n] / dt * change
        F -= f
        T -= (pos[n] - Xs).cross(f)
    return F, T


@ti.func
def func_implicit_local_damping(nm: ti.i32, dt, Xs, Vs, Ws, Rs, prm, node_mass, axis_c, axis_r, pos, vel):
    """Backward-Euler step of the rim-sidewall and sidewall-belt dampers; returns the rim's
    reaction (force, torque).

    At each angle the left and right sidewall nodes and the belt node share one local
    frame, and these dampers couple them only to each other and to the rim: per local
    component, a 3 x 3 system on the velocities relative to the rim point,
        (m_s + dt (c_r + c_s)) u_s - dt c_s u_b = m_s u_s*        (s = left, right)
        (m_b + 2 dt c_s) u_b - dt c_s (u_l + u_r) = m_b u_b*,
    solved in closed form (c_r, c_s: c2 c6 circumferential, c7 c3 lateral, c1 c5 radial).
    Backward Euler is dissipative for any dt, which removes the damping limit on the step
    (the thesis' c = 0.01-0.05 k gives c dt / m >> 1 at the elastic limit).  The rim
    moves explicitly, so it takes the reaction of the rim dampers at their new rates.
    """
    F = ti.Vector([0.0, 0.0, 0.0])
    T = ti.Vector([0.0, 0.0, 0.0])
    for a in range(nm):
        Fa, Ta = func_angle_implicit_damping(a, nm, dt, Xs, Vs, Ws, Rs, prm, node_mass, axis_c, axis_r, pos, vel)
        F += Fa
        T += Ta
    return F, T


@ti.func
def func_angle_implicit_damping(a, nm: ti.i32, dt, Xs, Vs, Ws, Rs, prm, node_mass, axis_c, axis_r, pos, vel):
    """func_implicit_local_damping at angle a (its three nodes); returns the rim's part."""
    c_rim = ti.Vector([prm.c[1], prm.c[6], prm.c[0]])
    c_side = ti.Vector([prm.c[5], prm.c[2], prm.c[4]])
    L, Rn, B = a, nm + a, 2 * nm + a
    Ec, Ey, Er = func_axes(Rs, axis_c, axis_r, a)
    relL, relR, relB = pos[L] - Xs, pos[Rn] - Xs, pos[B] - Xs
    uL = func_project(Ec, Ey, Er, vel[L] - Vs - Ws.cross(relL))
    uR = func_project(Ec, Ey, Er, vel[Rn] - Vs - Ws.cross(relR))
    uB = func_project(Ec, Ey, Er, vel[B] - Vs - Ws.cross(relB))
    mL, mR, mB = node_mass[L], node_mass[Rn], node_mass[B]
    aL = mL + dt * (c_rim + c_side)
    aR = mR + dt * (c_rim + c_side)
    e = dt * c_side
    b = mB + 2.0 * dt * c_side
    uB_new = (mB * uB + e * mL * uL / aL + e * mR * uR / aR) / (b - e * e / aL - e * e / aR)
    uL_new = (mL * uL + e * uB_new) / aL
    uR_new = (mR * uR + e * uB_new) / aR
    vel[L] = vel[L] + func_world(Ec, Ey, Er, uL_new - uL)
    vel[Rn] = vel[Rn] + func_world(Ec, Ey, Er, uR_new - uR)
    vel[B] = vel[B] + func_world(Ec, Ey, Er, uB_new - uB)
    # the rim dampers pull the rim along the nodes' rates
    fLw = func_world(Ec, Ey, Er, c_rim * uL_new)
    fRw = func_world(Ec, Ey, Er, c_rim * uR_new)
    return fLw + fRw, relL.cross(fLw) + relR.cross(fRw)


@ti.func
def func_ground_force(p, v, prm):
    f = ti.Vector([0.0, 0.0, 0.0])
    pen = prm.ground_z - p[2]
    if pen > 0.0:
        fn = ti.max(0.0, prm.ground_k * pen - prm.ground_c * v[2])
        vt = ti.Vector([v[0], v[1]])
        speed = vt.norm()
        ft = -vt * (prm.mu * fn / ti.max(speed, prm.friction_reg))
        f = ti.Vector([ft[0], ft[1], fn])
    return f


@ti.func
def func_node_contact_step(n, fe, dt, Xs, Rs, g, rigid: ti.template(), ground: ti.template(), soil: ti.template(),
                           law: ti.template(), nodes_parallel: ti.template(), prm, node_mass, axis_c, axis_r, pos,
                           vel, f_contact, dv_out):
    """Node n's ground force and, for a deformable tire, its explicit velocity update under
    the element force ``fe``, also written to ``dv_out[n]`` (local c, y, r) for the ring's
    implicit step that follows (func_ring_implicit); returns (ground force and its moment
    about the rim centre, the rim's force, the rim's torque) for the sums of the sub-step."""
    fc = ti.Vector([0.0, 0.0, 0.0])
    if ti.static(ground == GROUND_RIGID):
        fc = func_ground_force(pos[n], vel[n], prm)
    if ti.static(ground == GROUND_SOIL):
        Ec, Ey, Er = func_axes(Rs, axis_c, axis_r, n)
        fc = ct.func_soil_force(n, pos[n], vel[n], pos[soil.node_next[n]], Ec, Ey, Er, dt, soil, law,
                                nodes_parallel)
    f_contact[n] = fc
    rel = pos[n] - Xs
    mc = rel.cross(fc)
    F = fc
    T = mc
    if ti.static(not rigid):
        m = node_mass[n]
        acc = (fe + fc) / m + g - prm.global_damp * vel[n]
        Ec, Ey, Er = func_axes(Rs, axis_c, axis_r, n)
        dv = dt * func_project(Ec, Ey, Er, acc)
        dv_out[n] = dv
        vel[n] = vel[n] + func_world(Ec, Ey, Er, dv)
        # the rim takes the reaction of the element force (the ring's implicit step adds
        # the reaction of its change)
        F = -fe
        T = -rel.cross(fe)
    return ti.Vector([fc[0], fc[1], fc[2], mc[0], mc[1], mc[2]]), F, T


@ti.func
def func_rim_applied(Vs, g, rim_mass, prm, rim_force_in, rim_torque_in):
    """The rim's own force and torque of a sub-step, before the nodes' reactions: the
    applied load, gravity and the dynamic-relaxation damping of its translation."""
    return rim_force_in[None] + rim_mass * g - prm.global_damp * rim_mass * Vs, rim_torque_in[None]


@ti.func
def func_rim_step(F, T, dt, Xs, Vs, Ws, Rs, rim_mass, rim_inertia_body, prm, dof_held, dof_target, drive_frame,
                  X, V, W, R):
    """Rim translation and rotation under the sub-step's force F and torque T (the
    applied load, gravity and every node's reaction); held DOFs take their target."""
    Vn = Vs + dt * F / rim_mass
    Iw = Rs @ rim_inertia_body[None] @ Rs.transpose()
    Wn = Ws + dt * (Iw.inverse() @ (T - Ws.cross(Iw @ Ws) - prm.global_damp * (Iw @ Ws)))
    # translations held in world axes, rotations in the drive frame Q (wheel heading
    # and camber: x heading, y spin axis), so the spin can be held or left free
    Q = drive_frame[None]
    Wq = Q.transpose() @ Wn
    for c in ti.static(range(3)):
        if dof_held[None][c] == HOLD_SPEED:
            Vn[c] = dof_target[None][c]
        if dof_held[None][3 + c] == HOLD_SPEED:
            Wq[c] = dof_target[None][3 + c]
    if dof_held[None][2] == HOLD_HEIGHT:      # axle height servo: target is a height
        vmax = prm.servo_speed
        Vn[2] = ti.max(-vmax, ti.min(vmax, (dof_target[None][2] - Xs[2]) / HEIGHT_SERVO_TIME_S))
    Wn = Q @ Wq
    V[None] = Vn
    W[None] = Wn
    X[None] = Xs + dt * Vn
    R[None] = func_orthonormalize(func_rodrigues(Wn * dt) @ Rs)


@ti.func
def func_rigid_node_place(n, u, X, V, W, R, pos, vel):
    """A rigid wheel's node n rides on the rim: at its new pose."""
    rel = R[None] @ u[n]
    pos[n] = X[None] + rel
    vel[n] = V[None] + W[None].cross(rel)


def tire_fields(tire):
    """The fields of a tire state block (engine.tire.Tire), bound at compile time by
    ``ti.static(tire_fields(tire))``: model (parameters, node masses, undeformed places and
    local axes, rim inertia, gravity), drivers (applied rim force and torque, held DOFs
    and their targets, drive frame), state (rim X V W R, node pos vel) and work / output
    fields (deformations and rates, world axes, element and contact forces, totals)."""
    return (tire.prm, tire.node_mass, tire.u, tire.ec, tire.er, tire.inertia, tire.gravity,
                     tire.rim_force, tire.rim_torque, tire.dof_held, tire.dof_target, tire.drive_frame,
                     tire.X, tire.V, tire.W, tire.R, tire.pos, tire.vel, tire.d, tire.dd, tire.axis_c, tire.axis_r,
                     tire.f_elem, tire.f_contact, tire.contact_total)


@ti.kernel
def kernel_tire_substeps(n_sub: ti.i32, dt: float, rim_mass: float, rigid: ti.template(), ground: ti.template(),
                         law: ti.template(), tire: ti.template(), soil: ti.template()):
    """Advance ``n_sub`` sub-steps of ``dt`` (func_tire_substeps)."""
    func_tire_substeps(n_sub, dt, rim_mass, rigid, ground, law, tire, soil)


@ti.func
def func_tire_substeps(n_sub, dt, rim_mass, rigid: ti.template(), ground: ti.template(), law: ti.template(),
                       tire: ti.template(), soil: ti.template()):
    """Advance ``n_sub`` sub-steps of ``dt``, one serial task.  Serial on purpose: hundreds of
    nodes (a CPU thread does them in tens of microseconds; see kernel_tire_substeps_block
    for GPUs).  A function, so that a wheel run's interval can be one launch
    (kernels.wheel_interval).

    ``tire``: the state block of an engine.tire.Tire (see tire_fields); ``soil``:
    its kernels.contact soil block (used when ``ground`` is GROUND_SOIL)."""
    ti.loop_config(serialize=True)
    for _ in range(n_sub):
        func_tire_substep(dt, rim_mass, rigid, ground, law, tire, soil)


@ti.func
def func_tire_substep(dt, rim_mass, rigid: ti.template(), ground: ti.template(), law: ti.template(),
                      tire: ti.template(), soil: ti.template()):
    """One sub-step of func_tire_substeps.  Its field updates are loads and stores, never
    ``+=``: inside a parallel task (kernels.wheel_interval's pipelined interval, where the
    sub-steps run as one thread's work item) Taichi compiles ``+=`` on a field into an
    atomic operation, a compare-and-swap loop for a float on the CPU, though one thread
    writes each element (docs/performance.md)."""
    nm = ti.static(tire.nm_kernel)
    (prm, node_mass, u, ec, er, rim_inertia_body, gravity, rim_force_in, rim_torque_in, dof_held, dof_target,
     drive_frame, X, V, W, R, pos, vel, d, dd, axis_c, axis_r, f_elem, f_contact,
     contact_total_out) = ti.static(tire_fields(tire))
    Xs, Vs, Ws, Rs = X[None], V[None], W[None], R[None]
    g = gravity[None]
    n_nodes = 3 * nm
    if ti.static(not rigid or ground == GROUND_SOIL):      # the elements and the soil use them
        func_world_axes(n_nodes, Rs, ec, er, axis_c, axis_r)
    if ti.static(not rigid):       # a rigid wheel's nodes were placed at the end of the last step
        func_deformations(nm, Xs, Vs, Ws, Rs, pos, vel, u, ec, er, axis_c, axis_r, d, dd)
        func_element_forces(nm, Rs, prm[None], axis_c, axis_r, d, dd, f_elem, False)
    F, T = func_rim_applied(Vs, g, rim_mass, prm[None], rim_force_in, rim_torque_in)
    ctot = ti.Vector([0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    for n in range(n_nodes):
        c6, Fn, Tn = func_node_contact_step(n, f_elem[n], dt, Xs, Rs, g, rigid, ground, soil, law, False,
                                            prm[None], node_mass, axis_c, axis_r, pos, vel, f_contact,
                                            tire.ring_dv)
        ctot += c6
        F += Fn
        T += Tn
    if ti.static(not rigid):
        Fr, Tr = func_ring_implicit(nm, dt, Xs, Rs, prm[None], node_mass, axis_c, axis_r, pos, vel, tire.ring_dv,
                                    tire.ring_work)
        F += Fr
        T += Tr
        Fd, Td = func_implicit_local_damping(nm, dt, Xs, Vs, Ws, Rs, prm[None], node_mass, axis_c, axis_r, pos,
                                             vel)
        F += Fd
        T += Td
        for n in range(n_nodes):
            pos[n] = pos[n] + dt * vel[n]
    contact_total_out[None] = ctot
    if ti.static(ground == GROUND_SOIL):
        soil.acc_steps[None] = soil.acc_steps[None] + 1
    func_rim_step(F, T, dt, Xs, Vs, Ws, Rs, rim_mass, rim_inertia_body, prm[None], dof_held, dof_target,
                  drive_frame, X, V, W, R)
    if ti.static(rigid):          # nodes ride on the rim: keep them at its new pose
        for n in range(n_nodes):
            func_rigid_node_place(n, u, X, V, W, R, pos, vel)


# threads of the one block of kernel_tire_substeps_block; a power of two (tree reduction)
TIRE_BLOCK = 256
SUMS = 12       # per-thread partial sums of a sub-step: contact force and moment (6), rim F (3), T (3)


@ti.kernel
def kernel_tire_substeps_block(n_sub: ti.i32, dt: float, rim_mass: float, rigid: ti.template(),
                               ground: ti.template(), law: ti.template(), tire: ti.template(), soil: ti.template()):
    """kernel_tire_substeps for a GPU (CUDA): the same sub-steps by one block of
    TIRE_BLOCK threads, the nodes (and angles) strided over the threads, a block barrier
    between the phases that read what another thread wrote, and the rim's sums by a tree
    reduction in shared memory.  One launch per terrain update, as on the CPU; a single
    GPU thread running the serial kernel would be far slower than a CPU core.

    Phases of a sub-step: (1) axes and deformations per node; (2) element force
    (gathered, func_node_element_force), ground force and velocity per node; (3) the
    implicit dampers per angle and the positions of its three nodes; (4) the sums, then
    thread 0 moves the rim; (5) a rigid wheel's nodes follow it.  The soil's per-column
    memory is written with atomic minima, so nodes over one column in the same sub-step
    may see each other's update in any order (the serial kernel: in node order).
    """
    nm = ti.static(tire.nm_kernel)
    (prm, node_mass, u, ec, er, rim_inertia_body, gravity, rim_force_in, rim_torque_in, dof_held, dof_target,
     drive_frame, X, V, W, R, pos, vel, d, dd, axis_c, axis_r, f_elem, f_contact,
     contact_total_out) = ti.static(tire_fields(tire))
    ti.loop_config(block_dim=TIRE_BLOCK)
    for tid in range(TIRE_BLOCK):
        part = ti.simt.block.SharedArray((TIRE_BLOCK, SUMS), float)
        n_nodes = 3 * nm
        for _ in range(n_sub):
            Xs, Vs, Ws, Rs = X[None], V[None], W[None], R[None]
            g = gravity[None]
            p = prm[None]
            n = tid
            while n < n_nodes:
                if ti.static(not rigid or ground == GROUND_SOIL):
                    func_node_world_axes(n, Rs, ec, er, axis_c, axis_r)
                if ti.static(not rigid):
                    func_node_deformation(n, Xs, Vs, Ws, Rs, pos, vel, u, ec, er, axis_c, axis_r, d, dd)
                n += TIRE_BLOCK
            ti.simt.block.sync()
            acc = ti.Vector([0.0] * SUMS)
            n = tid
            while n < n_nodes:
                fe = ti.Vector([0.0, 0.0, 0.0])
                if ti.static(not rigid):
                    fe = func_node_element_force(n, nm, Rs, p, axis_c, axis_r, d, dd)
                    f_elem[n] = fe
                c6, Fn, Tn = func_node_contact_step(n, fe, dt, Xs, Rs, g, rigid, ground, soil, law, True, p,
                                                    node_mass, axis_c, axis_r, pos, vel, f_contact, tire.ring_dv)
                acc += ti.Vector([c6[0], c6[1], c6[2], c6[3], c6[4], c6[5], Fn[0], Fn[1], Fn[2], Tn[0], Tn[1], Tn[2]])
                n += TIRE_BLOCK
            ti.simt.block.sync()
            if ti.static(not rigid):
                if tid == 0:        # the ring's recursions are serial: one thread (not yet timed on a GPU)
                    Fr, Tr = func_ring_implicit(nm, dt, Xs, Rs, p, node_mass, axis_c, axis_r, pos, vel, tire.ring_dv,
                                                tire.ring_work)
                    acc += ti.Vector([0.0] * 6 + [Fr[0], Fr[1], Fr[2], Tr[0], Tr[1], Tr[2]])
                ti.simt.block.sync()
            if ti.static(not rigid):
                a = tid
                while a < nm:
                    Fa, Ta = func_angle_implicit_damping(a, nm, dt, Xs, Vs, Ws, Rs, p, node_mass, axis_c, axis_r, pos,
                                                         vel)
                    for m in ti.static(range(3)):
                        pos[m * nm + a] += dt * vel[m * nm + a]
                    acc += ti.Vector([0.0] * 6 + [Fa[0], Fa[1], Fa[2], Ta[0], Ta[1], Ta[2]])
                    a += TIRE_BLOCK
            for c in ti.static(range(SUMS)):
                part[tid, c] = acc[c]
            ti.simt.block.sync()
            stride = TIRE_BLOCK // 2
            while stride > 0:
                if tid < stride:
                    for c in ti.static(range(SUMS)):
                        part[tid, c] += part[tid + stride, c]
                ti.simt.block.sync()
                stride //= 2
            if tid == 0:
                F, T = func_rim_applied(Vs, g, rim_mass, p, rim_force_in, rim_torque_in)
                F += ti.Vector([part[0, 6], part[0, 7], part[0, 8]])
                T += ti.Vector([part[0, 9], part[0, 10], part[0, 11]])
                contact_total_out[None] = ti.Vector([part[0, c] for c in ti.static(range(6))])
                if ti.static(ground == GROUND_SOIL):
                    soil.acc_steps[None] += 1
                func_rim_step(F, T, dt, Xs, Vs, Ws, Rs, rim_mass, rim_inertia_body, p, dof_held, dof_target,
                              drive_frame, X, V, W, R)
            ti.simt.block.sync()
            if ti.static(rigid):
                n = tid
                while n < n_nodes:
                    func_rigid_node_place(n, u, X, V, W, R, pos, vel)
                    n += TIRE_BLOCK
                ti.simt.block.sync()


@ti.kernel
def kernel_tire_energy(
    half_dt: float, nm: ti.i32, rigid: ti.template(), ground: ti.template(), prm: ti.template(),
    node_mass: ti.template(), u: ti.template(), ec: ti.template(), er: ti.template(), rim_mass: float,
    rim_inertia_body: ti.template(), X: ti.template(), V: ti.template(), W: ti.template(), R: ti.template(),
    pos: ti.template(), vel: ti.template(), d: ti.template(), dd: ti.template(), axis_c: ti.template(),
    axis_r: ti.template(), f_elem: ti.template(), energy_out: ti.template(),
):
    """energy_out = (kinetic, elastic potential, ground potential); gravity excluded.

    The stepper's velocities live half a step behind the positions (symplectic Euler is
    leapfrog); ``half_dt`` = dt / 2 kicks them forward to the positions' time with the
    current forces, which makes the measured energy of an undamped run conserved to
    O(dt^2) instead of oscillating by O(omega dt).  Pass 0 for the raw velocities.
    """
    ti.loop_config(serialize=True)
    for _ in range(1):
        ke = 0.0
        pe = 0.0
        ge = 0.0
        Xs, Vs, Ws, Rs = X[None], V[None], W[None], R[None]
        p = prm[None]
        F = ti.Vector([0.0, 0.0, 0.0])
        T = ti.Vector([0.0, 0.0, 0.0])
        if ti.static(not rigid):
            func_world_axes(3 * nm, Rs, ec, er, axis_c, axis_r)
            func_deformations(nm, Xs, Vs, Ws, Rs, pos, vel, u, ec, er, axis_c, axis_r, d, dd)
            for n in range(3 * nm):      # the kick uses the conservative (spring) forces only
                dd[n] = ti.Vector([0.0, 0.0, 0.0])
            pe = func_element_forces(nm, Rs, p, axis_c, axis_r, d, dd, f_elem, True)
        for n in range(3 * nm):
            fc = ti.Vector([0.0, 0.0, 0.0])
            if ti.static(ground == GROUND_RIGID):
                fc = func_ground_force(pos[n], ti.Vector([0.0, 0.0, 0.0]), p)
            rel = pos[n] - Xs
            if ti.static(rigid):
                F += fc
                T += rel.cross(fc)
            else:
                fe = f_elem[n]
                F -= fe
                T -= rel.cross(fe)
                v = vel[n] + half_dt * (fe + fc) / node_mass[n]
                ke += 0.5 * node_mass[n] * v.dot(v)
        Iw = Rs @ rim_inertia_body[None] @ Rs.transpose()
        Vh = Vs + half_dt * F / rim_mass
        Wh = Ws + half_dt * (Iw.inverse() @ T)
        ke += 0.5 * rim_mass * Vh.dot(Vh) + 0.5 * Wh.dot(Iw @ Wh)
        if ti.static(ground == GROUND_RIGID):
            for n in range(3 * nm):
                pen = p.ground_z - pos[n][2]
                if pen > 0.0:
                    ge += 0.5 * p.ground_k * pen * pen
        energy_out[None] = ti.Vector([ke, pe, ge])
