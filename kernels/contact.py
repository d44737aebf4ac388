"""Tire-soil contact per node (MODEL.md section 3) and the hand-off of its reactions to the terrain.

``func_soil_force`` is called for every node inside the tire's sub-step loop
(kernels.tire_dynamics), so contact is as fine in time as the tire.  ``soil`` is an
``engine.contact.SoilContact`` object passed as a template: its fields are

    prm            0-d struct of the soil's parameters, see params_type
    surface        (nx, ny) column surface height (m): the compacted terrain when
                   terrain feedback is on, zeros otherwise
    lowest         (nx, ny) lowest elevation the tread surface has reached at the column
                   centre (m): the Bekker law's memory of its largest sinkage (Wong's
                   unloading line), written by func_remember_tread over the node's strip
                   of the tread, read back over the same strip (func_memory_at)
    node_next      (N) i32 the next node of the node's ring (the tread runs between them)
    node_area, node_arc, node_side   (N) contact area, circumferential length, and
                   +1 / -1 for a left / right sidewall node (0 otherwise)
    shear_disp     (N) vec2 Janosi shear displacement (circumferential, lateral), m
    pressure, tau (N)                outputs of the last sub-step
    normal_work    (N) vec2 work of the node's normal stress on the soil since the last
                   record (done, returned), J; normal_work_total (0-d) vec2 their sums
    acc_force, acc_xy, acc_dir, acc_weight (N), acc_steps (0-d), acc_pressure_max (0-d)
                   reactions on the soil accumulated since the last terrain update
                   (acc_dir: the weighted horizontal part of the node's e_c)

Normal laws (static ``law``): 0 penalty sigma = k_n delta + c_n d(delta)/dt into the
current surface; 1 Bekker p = k z^n, k = k_c / b + k_phi, z below the surface, with
Wong's unloading/reloading line p = p_u - k_u (z_u - z), k_u = k0 + A_u z_u under the
largest sinkage z_u the column has seen (k_u = 0, or ``unloading: plastic``, means
no rebound: the pressure drops to zero as soon as the node rises); 2 Grahn: Bekker with k (dz/dt / v_ref)^a on
the virgin branch when the penetration speed exceeds v_ref.  The normal force sigma A
acts towards the axle (-e_r).

Shear (Janosi-Hanamoto): j accumulates the node's velocity relative to the (resting)
soil along its circumferential and lateral axes while the node bears on the soil and
resets when it bears no more.
tau = tau_max (1 - exp(-jhat)), jhat = |(j_c / K_x, j_y / K_y)|, opposite to j,
tau_max = c + sigma tan(phi): |tau| never exceeds the Mohr-Coulomb envelope, and under
combined slip the two directions share it (the thesis' elliptic constraint with equal
strength in both directions is this circle).

Bulldozing (Wong's passive earth pressure, thesis 3.3.3): a sidewall node moving
towards its own outer side by the lateral part of its sliding velocity pushes soil:
F = l (1/2 gamma Z^2 N_phi + 2 c Z sqrt(N_phi)) sin(beta) along -e_y, with l the node's
circumferential length, Z its sinkage and beta the angle of its horizontal motion to
the wheel plane.  Only the outer sidewall bulldozes, and it is zero at zero slip angle.
"""
import taichi as ti

from .grid import func_bilinear, func_corner_weight

def params_type():
    """The soil's contact parameters as one typed struct (``SoilContact.prm`` is a 0-d field of it).

    Made after ``ti.init``: a struct's ``float`` members take the runtime's default float
    when the type is built, so a type built at import would be f32 in an f64 run.
    """
    vec2 = ti.types.vector(2, float)
    return ti.types.struct(
        k=float,             # Bekker modulus k_c / b + k_phi, Pa / m^n
        n=float,             # Bekker exponent
        k0=float,            # Wong unloading modulus k_u = k0 + A_u z_u: k0 Pa/m,
        a_u=float,           #   A_u Pa/m^2
        cohesion=float,      # Pa
        tan_phi=float,
        k_x=float,           # Janosi moduli, circumferential and lateral, m
        k_y=float,
        gamma=float,         # soil unit weight, N/m^3
        n_phi=float,         # tan^2(45 deg + phi / 2)
        k_pen=float,         # penalty stiffness, Pa/m
        c_pen=float,         # penalty damping, Pa s/m
        grahn_a=float,       # Grahn exponent
        grahn_v0=float,      # Grahn reference speed, m/s
        origin=vec2,         # grid origin (x, y), m
        dx=float,            # column spacing, m
        shear=ti.i32,        # 1: Janosi shear on
        bulldoze=ti.i32,     # 1: bulldozing on
        plastic=ti.i32,      # 1: no rebound (vertical unloading line), as Bekker's closed forms assume
    )


@ti.func
def func_column(x, y, prm, nx: ti.i32, ny: ti.i32):
    """(i, j, inside) of the column holding (x, y)."""
    i = ti.cast(ti.floor((x - prm.origin[0]) / prm.dx), ti.i32)
    j = ti.cast(ti.floor((y - prm.origin[1]) / prm.dx), ti.i32)
    inside = 0 <= i < nx and 0 <= j < ny
    return i, j, inside


@ti.func
def func_column_value(x, y, prm, column_field):
    """A per-column elevation (the surface, or the Bekker memory) at (x, y): bilinear
    between column centres, 0 (undisturbed) off the grid."""
    nx, ny = column_field.shape[0], column_field.shape[1]
    i0, j0, tx, ty = func_bilinear(x, y, prm.origin[0], prm.origin[1], prm.dx)
    h = 0.0
    for a, b in ti.static(ti.ndrange(2, 2)):
        i = i0 + a
        j = j0 + b
        if 0 <= i < nx and 0 <= j < ny:
            h += func_corner_weight(tx, ty, a, b) * column_field[i, j]
    return h


@ti.func
def func_strip_columns(across, half, origin, spacing):
    """(k_lo, k_hi): the columns of a node's strip across the tread, [across - half,
    across + half], on one horizontal axis: those whose centres lie in it, or, for a strip
    narrower than a column, the column it lies on (not clamped to the grid)."""
    k_lo = ti.cast(ti.ceil((across - half - origin) / spacing - 0.5), ti.i32)
    k_hi = ti.cast(ti.floor((across + half - origin) / spacing - 0.5), ti.i32)
    if k_hi < k_lo:
        k_lo = ti.cast(ti.floor((across - origin) / spacing), ti.i32)
        k_hi = k_lo
    return k_lo, k_hi


@ti.func
def func_memory_at(p, q, half, prm, lowest):
    """The Bekker memory under node p (elevation, m), read over the columns it writes.

    Along the main horizontal axis of the tread p-q (as func_remember_tread chooses it):
    linear between the two column centres around p. Across it: the mean over the node's
    strip (func_strip_columns), the very columns the node's ring writes. A bilinear read
    across mixed in the column beyond an edge row's strip, which no row writes, so the
    edge rows of a rigid wheel with 11 or more rows found virgin soil on the rear arc
    and pulled 10-70 % more. Off the grid the soil is undisturbed (0).
    """
    d = q - p
    value = 0.0
    if ti.abs(d[0]) >= ti.abs(d[1]):
        value = func_memory_along(p, 0, half, prm, lowest)
    else:
        value = func_memory_along(p, 1, half, prm, lowest)
    return value


@ti.func
def func_memory_along(p, axis: ti.template(), half, prm, lowest):
    """func_memory_at with the tread along horizontal axis ``axis`` (0: x, 1: y)."""
    a, b = ti.static(axis, 1 - axis)
    n_a, n_b = ti.static(lowest.shape[a], lowest.shape[b])
    s = (p[a] - prm.origin[a]) / prm.dx - 0.5
    c0 = ti.cast(ti.floor(s), ti.i32)
    t = s - c0
    k_lo, k_hi = func_strip_columns(p[b], half, prm.origin[b], prm.dx)
    value = 0.0
    for e in ti.static(range(2)):
        c = c0 + e
        w = t if e == 1 else 1.0 - t
        if 0 <= c < n_a:
            for k in range(ti.max(0, k_lo), ti.min(n_b - 1, k_hi) + 1):
                i, j = c, k
                if ti.static(axis == 1):
                    i, j = k, c
                value += w * lowest[i, j]
    return value / (k_hi - k_lo + 1)


@ti.func
def func_remember_tread(p, q, half, prm, lowest, surface, nodes_parallel: ti.template()):
    """The Bekker memory of the tread between two neighbouring nodes of a ring, p and q.

    The memory is a point value at each column centre: the lowest elevation the tread
    surface has reached there. The tread between the nodes is taken as straight, so
    every column centre that the segment p-q spans along its main horizontal axis gets
    the interpolated elevation; so do the columns within ``half`` (the node's half
    width) across it. Only points below the column's surface are recorded.

    Sampling the tread at column centres, and reading the memory back at a node over the
    same columns (func_memory_at), is what makes the memory independent of how nodes and
    columns happen to line up. Before this, a node wrote its own elevation
    over its whole column. A 40 mm column then carried the sinkage of the node behind
    to the node ahead, which took it for reloading and lost its pressure. On 5 mm
    columns, the centres between two node tracks were never written, so rear nodes
    found virgin soil behind the wheel and pushed it forward.
    """
    if ti.min(p[2], q[2]) < 0.0:
        d = q - p
        if ti.abs(d[0]) >= ti.abs(d[1]):
            func_remember_along(p, d, 0, half, prm, lowest, surface, nodes_parallel)
        else:
            func_remember_along(p, d, 1, half, prm, lowest, surface, nodes_parallel)


@ti.func
def func_remember_along(p, d, axis: ti.template(), half, prm, lowest, surface, nodes_parallel: ti.template()):
    """func_remember_tread along horizontal axis ``axis`` (0: x, 1: y) of segment p + t d."""
    a, b = ti.static(axis, 1 - axis)
    spacing = prm.dx
    o_a = prm.origin[a]
    o_b = prm.origin[b]
    n_a, n_b = ti.static(lowest.shape[a], lowest.shape[b])
    lo = ti.min(p[a], p[a] + d[a])
    hi = ti.max(p[a], p[a] + d[a])
    c_lo = ti.max(0, ti.cast(ti.ceil((lo - o_a) / spacing - 0.5), ti.i32))
    c_hi = ti.min(n_a - 1, ti.cast(ti.floor((hi - o_a) / spacing - 0.5), ti.i32))
    for c in range(c_lo, c_hi + 1):
        t = 0.5
        if ti.abs(d[a]) > 1e-12:
            t = (o_a + (c + 0.5) * spacing - p[a]) / d[a]
        z = p[2] + t * d[2]
        if z < 0.0:         # (surfaces only sink: above z = 0 nothing is ever recorded)
            k_lo, k_hi = func_strip_columns(p[b] + t * d[b], half, o_b, spacing)
            for k in range(ti.max(0, k_lo), ti.min(n_b - 1, k_hi) + 1):
                i, j = c, k
                if ti.static(axis == 1):
                    i, j = k, c
                if z < surface[i, j]:
                    if ti.static(nodes_parallel):
                        ti.atomic_min(lowest[i, j], z)
                    else:
                        lowest[i, j] = ti.min(lowest[i, j], z)


# --------------------------------------------------------------------------- the laws
# One @ti.func per law, on scalars, each the Taichi twin of a function of engine.reference
# (tests/test_laws.py holds them to it on random inputs).  func_soil_force composes them.

@ti.func
def func_penalty_normal(depth, v_z, k_pen, c_pen):
    """Penalty law sigma = max(0, k_n delta + c_n d(delta)/dt), Pa, with d(delta)/dt = -v_z
    (the surface is at rest during a tire step); reference.penalty_normal_stress."""
    return ti.max(0.0, k_pen * depth - c_pen * v_z)


@ti.func
def func_bekker_pressure(z, k, n):
    """Bekker p = k z^n (Pa) at sinkage z > 0; reference.bekker_pressure."""
    return k * ti.pow(z, n)


@ti.func
def func_wong_line(z_u, k, n, k0, a_u, plastic):
    """Wong's unloading/reloading line under the largest sinkage z_u: (p_u, k_u), the pressure
    reached at z_u and the modulus k_u = k0 + A_u z_u.  k_u = 0 (as given, or ``plastic``
    nonzero) is a vertical line: no rebound, p_u is then not needed and is 0."""
    k_u = k0 + a_u * z_u
    p_u = 0.0
    if k_u > 0.0 and plastic == 0.0:
        p_u = func_bekker_pressure(z_u, k, n)
    else:
        k_u = 0.0
    return p_u, k_u


@ti.func
def func_wong_pressure(depth, z_u, k, n, k0, a_u, plastic):
    """Pressure on Wong's line, max(0, p_u - k_u (z_u - depth)) for depth < z_u (0 on a vertical
    line); reference.wong_pressure."""
    sigma = 0.0
    p_u, k_u = func_wong_line(z_u, k, n, k0, a_u, plastic)
    if k_u > 0.0:
        sigma = ti.max(0.0, p_u - k_u * (z_u - depth))
    return sigma


@ti.func
def func_wong_rebound(z_u, k, n, k0, a_u, plastic):
    """Elastic rebound p_u / k_u of a surface unloaded from z_u along Wong's line (0 on a vertical
    line; not capped at z_u); reference.wong_rebound."""
    rebound = 0.0
    p_u, k_u = func_wong_line(z_u, k, n, k0, a_u, plastic)
    if k_u > 0.0:
        rebound = p_u / k_u
    return rebound


@ti.func
def func_wong_rut(z_u, k, n, k0, a_u, plastic):
    """The rut a Bekker column keeps after Wong's rebound from its largest sinkage z_u,
    z_u - min(z_u, rebound) (m, >= 0); reference.bekker_rut."""
    return z_u - ti.min(z_u, func_wong_rebound(z_u, k, n, k0, a_u, plastic))


@ti.func
def func_grahn_modulus(k, rate, v_ref, a):
    """Grahn's modulus k (rate / v_ref)^a above the reference penetration speed v_ref, k below;
    reference.grahn_modulus."""
    k_g = k
    if rate > v_ref:
        k_g = k * ti.pow(rate / v_ref, a)
    return k_g


@ti.func
def func_bekker_normal(depth, z_u, rate, k, n, k0, a_u, plastic, v_ref, a, grahn: ti.template()):
    """The ``bekker`` normal law (``grahn`` when static ``grahn``) at depth > 0 below the surface:
    virgin loading k z^n (Grahn's modulus at penetration speed ``rate``) from the largest
    sinkage z_u on, Wong's unloading/reloading line above it; reference.bekker_normal_stress."""
    sigma = 0.0
    if depth >= z_u:                            # virgin loading
        k_v = k
        if ti.static(grahn):
            k_v = func_grahn_modulus(k, rate, v_ref, a)
        sigma = func_bekker_pressure(depth, k_v, n)
    else:                                       # Wong's unloading / reloading line
        sigma = func_wong_pressure(depth, z_u, k, n, k0, a_u, plastic)
    return sigma


@ti.func
def func_janosi_shear(jd, sigma, cohesion, tan_phi, k_x, k_y):
    """Janosi-Hanamoto shear stress (circumferential, lateral), Pa, at shear displacement jd (m):
    -(c + sigma tan phi)(1 - exp(-jhat)) jd / |jd|, jhat = |(jd_c / K_x, jd_y / K_y)|; zero at
    jd = 0; reference.janosi_shear_stress."""
    tau = ti.Vector([0.0, 0.0])
    jhat = ti.sqrt((jd[0] / k_x) ** 2 + (jd[1] / k_y) ** 2)
    jn = jd.norm()
    if jn > 0.0:
        tau_mag = (cohesion + sigma * tan_phi) * (1.0 - ti.exp(-jhat))
        tau = -tau_mag * jd / jn
    return tau


@ti.func
def func_bulldozing(depth, side, v_lat, v_hor, arc, gamma, cohesion, n_phi):
    """Bulldozing force along the wheel's lateral axis on a sidewall node (side +1 left, -1 right)
    moving towards its own side: -side arc (1/2 gamma Z^2 N_phi + 2 c Z sqrt(N_phi)) sin(beta),
    sin(beta) = min(1, |v_lat| / v_hor); 0 otherwise; reference.bulldozing_lateral_force."""
    f = 0.0
    if side * v_lat > 0.0 and v_hor > 1e-9:
        per_width = 0.5 * gamma * depth * depth * n_phi + 2.0 * cohesion * depth * ti.sqrt(n_phi)
        f = -side * arc * per_width * ti.min(1.0, ti.abs(v_lat) / v_hor)
    return f


# --------------------------------------------------------------------------- per node
@ti.func
def func_soil_force(n: ti.i32, p, v, q, Ec, Ey, Er, dt, soil: ti.template(), law: ti.template(),
                    nodes_parallel: ti.template()):
    """Force of the soil on node n at p (world); records the reaction for the terrain and
    (Bekker laws) the memory of the tread from p to q, the next node of its ring.

    ``nodes_parallel`` (static): the nodes run in parallel (a GPU block), so the columns'
    sinkage memory and the interval's peak pressure are updated atomically; the serial
    CPU step does without (a float atomic there costs more than the node's whole contact).
    """
    prm = soil.prm[None]
    half = 0.5 * soil.node_area[n] / ti.max(soil.node_arc[n], 1e-12)     # half the node's strip
    sigma = 0.0
    depth = 0.0
    H = 0.0
    if p[2] < 0.0:        # compaction only lowers the surface (H <= 0): nodes above z = 0 are free
        H = func_column_value(p[0], p[1], prm, soil.surface)
        depth = H - p[2]                               # below the current surface
    if depth > 0.0:
        if ti.static(law == 0):
            sigma = func_penalty_normal(depth, v[2], prm.k_pen, prm.c_pen)
        else:
            # the largest sinkage the soil under the node has seen (func_remember_tread)
            z_u = ti.max(0.0, H - func_memory_at(p, q, half, prm, soil.lowest))
            sigma = func_bekker_normal(depth, z_u, -v[2], prm.k, prm.n, prm.k0, prm.a_u, prm.plastic, prm.grahn_v0,
                                       prm.grahn_a, ti.static(law == 2))
    # Janosi's j: the slip accumulated while the node bears on the soil, reset when it bears
    # no more. (Keeping j while a node is below the surface at zero pressure, as Wong's
    # j(theta) from the entry angle would, made drawbar pull depend on the column size:
    # 246.7 against 242.6 N at 40 and 10 mm on the LTX, 655 against 634 N on the rigid
    # wheel at 20 and 5 mm; with the reset they agree within 0.4 %.)
    if sigma > 0.0:
        soil.shear_disp[n] = soil.shear_disp[n] + dt * ti.Vector([v.dot(Ec), v.dot(Ey)])
    else:
        soil.shear_disp[n] = ti.Vector([0.0, 0.0])
    f = ti.Vector([0.0, 0.0, 0.0])
    tau = ti.Vector([0.0, 0.0])
    area = soil.node_area[n]
    if sigma > 0.0:
        f = -sigma * area * Er
        if prm.shear != 0:
            jd = soil.shear_disp[n]             # this sub-step's slip included (below)
            if jd.norm() > 0.0:
                tau = func_janosi_shear(jd, sigma, prm.cohesion, prm.tan_phi, prm.k_x, prm.k_y)
                f += area * (tau[0] * Ec + tau[1] * Ey)
        side = soil.node_side[n]
        if prm.bulldoze != 0 and side != 0.0:
            f_doze = func_bulldozing(depth, side, v.dot(Ey), ti.sqrt(v[0] * v[0] + v[1] * v[1]), soil.node_arc[n],
                                     prm.gamma, prm.cohesion, prm.n_phi)
            if f_doze != 0.0:
                f += f_doze * Ey
        # the work of the normal stress on the soil, whose surface moves with the node (Bekker's
        # and the penalty law's assumption): done while the node presses in, returned while
        # it rises along the unloading line (kernels.diagnostics sums it per interval)
        power = sigma * area * Er.dot(v)
        if power > 0.0:
            soil.normal_work[n][0] = soil.normal_work[n][0] + power * dt
        else:
            soil.normal_work[n][1] = soil.normal_work[n][1] - power * dt
        # the reaction loads the soil at the node's surface point
        soil.acc_force[n] = soil.acc_force[n] - f
        w = ti.abs(f[2]) + 1e-30
        soil.acc_xy[n] = soil.acc_xy[n] + w * ti.Vector([p[0], p[1]])
        soil.acc_dir[n] = soil.acc_dir[n] + w * ti.Vector([Ec[0], Ec[1]])     # the tread's horizontal direction
        soil.acc_weight[n] = soil.acc_weight[n] + w
        if ti.static(nodes_parallel):
            ti.atomic_max(soil.acc_pressure_max[None], sigma)
        else:
            soil.acc_pressure_max[None] = ti.max(soil.acc_pressure_max[None], sigma)
    soil.pressure[n] = sigma
    soil.tau[n] = tau
    if ti.static(law != 0):
        func_remember_tread(p, q, half, prm, soil.lowest, soil.surface, nodes_parallel)
    return f


@ti.func
def func_loads_to_terrain(n_nodes: ti.i32, soil: ti.template(), cap: ti.template(), load_xy: ti.template(),
                          load_force: ti.template(), load_axis: ti.template(), load_half: ti.template(),
                          load_count: ti.template(), stress_cap: ti.template()):
    """Mean reactions since the last update become the terrain's load list; accumulators reset.

    Each load is its node's footprint, not a point: its share of the tread across (half
    size node_area / node_arc / 2) and its arc along the tread's mean horizontal direction
    (half size node_arc |e_c,h| / 2, the arc's horizontal projection), spread over by the
    stress kernel (kernels.subsoil_stress.func_sum_footprints).
    ``cap`` (static) also sets the terrain's stress cap to the largest contact pressure
    of the interval (see kernels.subsoil_stress.func_stress_grid).
    """
    ti.loop_config(serialize=True)
    for _ in range(1):
        steps = ti.max(1, soil.acc_steps[None])
        k = 0
        for n in range(n_nodes):
            weight = soil.acc_weight[n]
            if weight > 0.0:
                load_xy[k] = soil.acc_xy[n] / weight
                load_force[k] = soil.acc_force[n] / steps
                e = soil.acc_dir[n] / weight
                e_norm = e.norm()
                arc = soil.node_arc[n]
                if e_norm > 1e-9:
                    load_axis[k] = e / e_norm
                else:
                    load_axis[k] = ti.Vector([1.0, 0.0])
                load_half[k] = 0.5 * ti.Vector([arc * ti.min(1.0, e_norm), soil.node_area[n] / ti.max(arc, 1e-12)])
                k += 1
            soil.acc_force[n] = ti.Vector([0.0, 0.0, 0.0])
            soil.acc_xy[n] = ti.Vector([0.0, 0.0])
            soil.acc_dir[n] = ti.Vector([0.0, 0.0])
            soil.acc_weight[n] = 0.0
        load_count[None] = k
        if ti.static(cap):
            stress_cap[None] = soil.acc_pressure_max[None]
        soil.acc_pressure_max[None] = 0.0
        soil.acc_steps[None] = 0
