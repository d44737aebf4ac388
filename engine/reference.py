"""The reference: every law of the model once, in float64 NumPy.

The kernels are tested against this module on the same inputs (tests/test_laws.py), as
MuJoCo Warp is tested against MuJoCo C, and the Python side of the engine (drivers,
configs, validation, figures) calls it instead of writing a law again.  It is written
for clarity, not speed: every function is vectorised over NumPy broadcasting, takes and
returns SI quantities (m, s, N, Pa, kg/m^3, rad), never imports Taichi, and names the
MODEL.md section (``/work/shared/design/MODEL.md``, "the MODEL") it restates.

Where a kernel guards a law numerically (a floor under a logarithm, a minimum
horizontal speed), the guard is reproduced here and said so, so that the two agree to
round-off; the law itself is the MODEL's.

Sign conventions: compression and pressure are positive; sinkage and depth are positive
downwards; a force *on the soil* has its downward part along -z (MODEL section 4).
"""
from __future__ import annotations

import math

import numpy as np

G = 9.80665
"""Standard gravity, m/s^2 (the one definition in the engine)."""


def _f(x):
    return np.asarray(x, dtype=np.float64)


# Scalars (the configs' numbers) go through Python's math, arrays through NumPy: the two
# libraries may round a power or a tangent differently in the last bit, and the engine's
# host-side numbers (soil parameters, closed forms) were computed with math before this
# module existed.  Basic arithmetic (+ - * / sqrt) is correctly rounded in both.
def _pow(a, b):
    if np.ndim(a) == 0 and np.ndim(b) == 0:
        return float(a) ** float(b)
    return np.power(_f(a), _f(b))


def _tan(x):
    return math.tan(float(x)) if np.ndim(x) == 0 else np.tan(_f(x))


# --------------------------------------------------------------------------- 2.3 slip
def slip_ratio(omega, r_e, vx):
    """SAE slip ratio s = (omega R_e - V_x) / max(|omega R_e|, |V_x|), bounded to [-1, 1] (-).

    MODEL section 2.3: driving s > 0 equals Wong's i = 1 - V_x / (omega R_e), braking
    s < 0 equals (omega R_e - V_x) / V_x.  omega in rad/s, R_e in m, V_x in m/s.  The
    denominator is kept above 1e-12 m/s so that a wheel at rest has s = 0 (as the
    wheel diagnostics kernel does).
    """
    u = _f(omega) * _f(r_e)
    v = _f(vx)
    denom = np.maximum(np.maximum(np.abs(u), np.abs(v)), 1e-12)
    return np.clip((u - v) / denom, -1.0, 1.0)


def spin_from_slip(s, r_e, vx):
    """The inverse of :func:`slip_ratio` for V_x >= 0: omega (rad/s) that holds slip s.

    s >= 0: omega = V_x / (R_e (1 - s)) (s < 1); s < 0: omega = V_x (1 + s) / R_e.
    """
    s, r_e, vx = _f(s), _f(r_e), _f(vx)
    driving = s >= 0.0
    return np.where(driving, vx / (r_e * (1.0 - np.where(driving, s, 0.0))), vx * (1.0 + s) / r_e)


# --------------------------------------------------------------------------- 3 normal laws
def bekker_modulus(k_c, k_phi, b):
    """k = k_c / b + k_phi (Pa / m^n): Bekker's modulus of a contact of width b (m).

    k_c in N/m^(n+1), k_phi in N/m^(n+2) (MODEL section 3, ``bekker``).
    """
    return k_c / b + k_phi


def bekker_pressure(z, k, n):
    """Bekker pressure-sinkage p = k z^n (Pa) at sinkage z >= 0 (m); 0 above the surface."""
    z = _f(z)
    return np.where(z > 0.0, _f(k) * _pow(np.maximum(z, 0.0), n), 0.0)


def bekker_sinkage(p, k, n):
    """The inverse of :func:`bekker_pressure`: z = (p / k)^(1/n) (m) at pressure p >= 0 (Pa)."""
    return _pow(np.maximum(_f(p), 0.0) / _f(k), 1.0 / _f(n))


def wong_unloading_modulus(z_u, k0, a_u):
    """Wong's unloading/reloading modulus k_u = k_0 + A_u z_u (Pa/m) after a largest sinkage z_u (m).

    k_0 in Pa/m, A_u in Pa/m^2 (MODEL section 3).
    """
    return _f(k0) + _f(a_u) * _f(z_u)


def wong_pressure(z, z_u, k, n, k0, a_u, plastic=False):
    """Pressure on Wong's unloading/reloading line, p = p_u - k_u (z_u - z) >= 0 (Pa).

    z <= z_u is the sinkage now, z_u the largest the soil has seen, p_u = k z_u^n the
    pressure reached there.  With k_u <= 0 or ``plastic`` the line is vertical: no
    rebound, zero pressure below z_u.
    """
    k_u = wong_unloading_modulus(z_u, k0, a_u)
    elastic = (k_u > 0.0) & ~np.asarray(plastic, dtype=bool)
    p_u = bekker_pressure(z_u, k, n)
    return np.where(elastic, np.maximum(0.0, p_u - k_u * (_f(z_u) - _f(z))), 0.0)


def wong_rebound(z_u, k, n, k0, a_u, plastic=False):
    """Elastic rebound of a surface unloaded from z_u: where Wong's line reaches zero
    pressure, z_u - z = p_u / k_u (m; not capped at z_u); 0 when the line is vertical."""
    k_u = wong_unloading_modulus(z_u, k0, a_u)
    elastic = (k_u > 0.0) & ~np.asarray(plastic, dtype=bool)
    p_u = bekker_pressure(z_u, k, n)
    return np.where(elastic, p_u / np.where(elastic, k_u, 1.0), 0.0)


def bekker_rut(z_u, k, n, k0, a_u, plastic=False):
    """Rut depth left after unloading from the largest sinkage z_u (m): z_u less Wong's
    rebound, never below the undisturbed surface."""
    z_u = _f(z_u)
    return z_u - np.minimum(z_u, wong_rebound(z_u, k, n, k0, a_u, plastic))


def bekker_work(z_u, k, n):
    """Work per unit area (J/m^2) of Bekker's pressure on a column sunk from 0 to z_u on the
    virgin branch: k z_u^(n+1) / (n + 1)."""
    z_u = np.maximum(_f(z_u), 0.0)
    return k * _pow(z_u, n + 1.0) / (n + 1.0)


def wong_elastic_energy(z_u, k, n, k0, a_u, plastic=False):
    """Energy per unit area (J/m^2) a column unloaded from z_u returns along Wong's line up
    to the surface: 0.5 p_u r for a rebound r = p_u / k_u <= z_u, and the trapezoid
    0.5 (p_u + p_u - k_u z_u) z_u when the line still bears at the surface; 0 on a vertical line."""
    z_u = np.maximum(_f(z_u), 0.0)
    k_u = wong_unloading_modulus(z_u, k0, a_u)
    elastic = (k_u > 0.0) & ~np.asarray(plastic, dtype=bool)
    p_u = bekker_pressure(z_u, k, n)
    r = wong_rebound(z_u, k, n, k0, a_u, plastic)
    full = 0.5 * p_u * r
    capped = 0.5 * (2.0 * p_u - k_u * z_u) * z_u
    return np.where(elastic, np.where(r <= z_u, full, capped), 0.0)


def displaced_depth(z_u, settlement, k, n, k0, a_u, plastic=False):
    """One soil (MODEL 5c): the depth of soil displaced out of a column, max(0, r_b - s_c),
    with r_b the Bekker rut after Wong's rebound from z_u and s_c the grid's plastic
    settlement of the column (m)."""
    return np.maximum(0.0, bekker_rut(z_u, k, n, k0, a_u, plastic) - _f(settlement))


def displacement_work_history(z_u_steps, settlement_steps, k, n, k0, a_u, cell_area, plastic=False):
    """One soil (kernels.soil_flow): the work of displacing a column's soil (J), after each
    visit of a history of its largest sinkage z_u (m, never decreasing) and its plastic
    settlement (m). At each visit d = displaced_depth(z_u, settlement); growth of d by delta
    is pushed out at the contact's pressure on Bekker's virgin line, bekker_pressure(z_u)
    delta cell_area; when d shrinks (the compaction catches up) the work shrinks in
    proportion to d. A visit at z_u <= 0 (a column the tread never pressed) keeps d and the
    work, as the kernel passes such a column by. Returns (d, work) per visit."""
    d_old, work = 0.0, 0.0
    ds, works = [], []
    for z_u, s_c in zip(z_u_steps, settlement_steps):
        d_new = float(displaced_depth(z_u, s_c, k, n, k0, a_u, plastic)) if z_u > 0.0 else d_old
        delta = d_new - d_old
        if delta > 0.0:
            work += float(bekker_pressure(z_u, k, n)) * delta * cell_area
        elif delta < 0.0:
            work *= d_new / d_old
        d_old = d_new
        ds.append(d_new)
        works.append(work)
    return np.array(ds), np.array(works)


def grahn_modulus(k, rate, v_ref, a):
    """Grahn's rate-dependent modulus: k (dz/dt / v_ref)^a above the reference penetration
    speed v_ref (m/s), k below it (Bekker; MODEL section 3, ``grahn``)."""
    k, rate, v_ref = _f(k), _f(rate), _f(v_ref)
    fast = rate > v_ref
    return np.where(fast, k * _pow(np.where(fast, rate, v_ref) / v_ref, a), k)


def bekker_normal_stress(z, z_u, k, n, k0, a_u, plastic=False, rate=0.0, v_ref=None, a=0.0):
    """The ``bekker`` normal law (``grahn`` when v_ref is given), Pa.

    z >= z_u: virgin loading, k z^n (Grahn's modulus at penetration speed ``rate``, m/s);
    z < z_u: Wong's unloading/reloading line under the largest sinkage z_u.  z <= 0: 0.
    """
    z, z_u = _f(z), _f(z_u)
    kv = _f(k) if v_ref is None else grahn_modulus(k, rate, v_ref, a)
    virgin = bekker_pressure(z, kv, n)
    unload = wong_pressure(z, z_u, k, n, k0, a_u, plastic)
    return np.where(z > 0.0, np.where(z >= z_u, virgin, unload), 0.0)


def penalty_normal_stress(delta, delta_rate, k_n, c_n):
    """The ``penalty`` normal law sigma = max(0, k_n delta + c_n d(delta)/dt) (Pa) for a
    penetration delta > 0 (m), stiffness k_n (Pa/m), damping c_n (Pa s/m); 0 when delta <= 0."""
    delta = _f(delta)
    s = np.maximum(0.0, _f(k_n) * delta + _f(c_n) * _f(delta_rate))
    return np.where(delta > 0.0, s, 0.0)


# --------------------------------------------------------------------------- 3 shear, bulldozing
def shear_strength(sigma, cohesion, tan_phi):
    """Mohr-Coulomb envelope tau_max = c + sigma tan(phi) (Pa)."""
    return _f(cohesion) + _f(sigma) * _f(tan_phi)


def janosi_shear_stress(j, sigma, cohesion, tan_phi, k_x, k_y):
    """Janosi-Hanamoto shear stress with combined slip, shape (..., 2), Pa.

    ``j`` (..., 2) is the shear displacement (circumferential, lateral), m; K_x, K_y (m)
    the shear moduli.  tau = -tau_max (1 - exp(-jhat)) j / |j| with
    jhat = |(j_x / K_x, j_y / K_y)|: opposite to the displacement, never outside the
    Mohr-Coulomb circle tau_max (MODEL section 3; the elliptic constraint of the thesis
    with equal strength in both directions); 0 at j = 0.
    """
    j = _f(j)
    jhat = np.sqrt((j[..., 0] / _f(k_x)) ** 2 + (j[..., 1] / _f(k_y)) ** 2)
    jn = np.linalg.norm(j, axis=-1)
    mag = shear_strength(sigma, cohesion, tan_phi) * (1.0 - np.exp(-jhat))
    unit = j / np.where(jn > 0.0, jn, 1.0)[..., None]
    return np.where((jn > 0.0)[..., None], -mag[..., None] * unit, 0.0)


def passive_earth_coefficient(phi):
    """N_phi = tan^2(45 deg + phi / 2) (-), phi the friction angle in rad."""
    return _tan(math.pi / 4 + phi / 2) ** 2


def bulldozing_per_width(z, gamma, cohesion, n_phi):
    """Wong's passive earth pressure per unit width, F/b = 1/2 gamma Z^2 N_phi + 2 c Z sqrt(N_phi)
    (N/m), Z the sinkage (m), gamma the soil unit weight (N/m^3), c in Pa (MODEL section 3)."""
    z = _f(z)
    return 0.5 * _f(gamma) * z * z * _f(n_phi) + 2.0 * _f(cohesion) * z * np.sqrt(_f(n_phi))


def bulldozing_lateral_force(z, side, v_lat, v_hor, arc, gamma, cohesion, n_phi):
    """Lateral bulldozing force on a sidewall node along the wheel's lateral axis e_y, N.

    A node on side ``side`` (+1 left, -1 right, 0 not a sidewall) moving towards that
    side (side * v_lat > 0, v_lat the lateral speed, v_hor the horizontal speed, m/s)
    pushes the soil in front of its circumferential length ``arc`` (m):
    F = -side arc (F/b) sin(beta), sin(beta) = min(1, |v_lat| / v_hor).  The kernel's
    guard v_hor > 1e-9 m/s is kept.
    """
    side, v_lat, v_hor = _f(side), _f(v_lat), _f(v_hor)
    pushing = (side != 0.0) & (side * v_lat > 0.0) & (v_hor > 1e-9)
    sin_beta = np.minimum(1.0, np.abs(v_lat) / np.where(pushing, v_hor, 1.0))
    f = -side * _f(arc) * bulldozing_per_width(z, gamma, cohesion, n_phi) * sin_beta
    return np.where(pushing, f, 0.0)


# --------------------------------------------------------------------------- 4 subsoil stress
def point_load_kernels(dx, dy, z, nu):
    """(K_z, K_x, K_y): sigma_z (Pa) at depth z (m) and horizontal offset (dx, dy) = cell - load
    (m) per unit force (N): downward W, horizontal H_x, H_y (MODEL section 4).

    K_z = nu z^nu / (2 pi R^(nu+2)) (Froehlich-Boussinesq, Froehlich's concentration
    factor nu; nu = 3 is Boussinesq's elastic solution) and
    K_x = nu (nu - 2) dx z^(nu-1) / (2 pi R^(nu+2)) (Cerruti, nu-generalised so that its
    first moment is H z for every nu), R^2 = dx^2 + dy^2 + z^2.
    """
    dx, dy = _f(dx), _f(dy)
    r2 = dx * dx + dy * dy + z * z
    base = _pow(z, nu) / (2.0 * math.pi * r2 ** (0.5 * nu + 1.0))
    return nu * base, nu * (nu - 2.0) * dx / z * base, nu * (nu - 2.0) * dy / z * base


def point_load_stress(force, dx, dy, z, nu):
    """sigma_z (Pa, compression positive) of one surface point force ``force`` (..., 3) on the
    soil (N; its downward part along -z) at offsets (dx, dy) = cell - load and depth z (m)."""
    force = _f(force)
    kz, kx, ky = point_load_kernels(dx, dy, z, nu)
    return -force[..., 2] * kz + force[..., 0] * kx + force[..., 1] * ky


def superposed_stress(points, load_xy, load_force, nu):
    """sigma_z (Pa) at ``points`` (M, 3: x, y, depth > 0) of every load (K, 2) / (K, 3), summed
    (MODEL section 4: contributions superpose linearly); shape (M,)."""
    points, load_xy, load_force = _f(points), _f(load_xy), _f(load_force)
    dx = points[:, None, 0] - load_xy[None, :, 0]
    dy = points[:, None, 1] - load_xy[None, :, 1]
    return point_load_stress(load_force[None, :, :], dx, dy, points[:, None, 2], nu).sum(axis=1)


def circular_load_axis_stress(q, a, z, nu):
    """sigma_z (Pa) on the axis of a uniform circular load q (Pa) of radius a (m) at depth z (m):
    q [1 - (z^2 / (a^2 + z^2))^(nu/2)] (MODEL section 4, exact checks)."""
    z2 = _f(z) ** 2
    return _f(q) * (1.0 - _pow(z2 / (_f(a) ** 2 + z2), 0.5 * _f(nu)))


# --------------------------------------------------------------------------- 5 compaction
LOG10_E = math.log10(math.e)


def reference_density(rho_k, saturation_slope, saturation, saturation_ref):
    """rho_kS = rho_k + S_T (S_1 - S_k) (kg/m^3): the virgin line's density at sigma_k at the
    cell's degree of saturation S_1 (MODEL section 5)."""
    return rho_k + saturation_slope * (saturation - saturation_ref)


def virgin_density(sigma, rho_ks, c_index, sigma_k):
    """Virgin compression line rho_vcl = rho_kS + C log10(sigma / sigma_k) (kg/m^3), C in kg/m^3
    per tenfold stress, sigma and sigma_k in Pa.  As in the kernel, sigma is floored at
    1e-6 sigma_k (the line is meaningless at zero stress)."""
    s = np.maximum(_f(sigma), 1e-6 * _f(sigma_k))
    return _f(rho_ks) + _f(c_index) * np.log10(s / _f(sigma_k))


def virgin_stress(rho, rho_ks, c_index, sigma_k):
    """The inverse of :func:`virgin_density`: sigma_k 10^((rho - rho_kS) / C) (Pa)."""
    return sigma_k * _pow(10.0, (rho - rho_ks) / c_index)


def precompression_stress(rho0, rho_ks, c_index, sigma_k):
    """Equivalent precompression stress sigma_pc = sigma_k 10^((rho_0 - rho_kS) / C) (Pa): where
    the virgin line meets the initial density rho_0 (MODEL section 5)."""
    return virgin_stress(rho0, rho_ks, c_index, sigma_k)


def elastic_density(sigma, cs_index, sigma_s):
    """Recompression (elastic) line: recoverable density gain C_s log10(1 + sigma / sigma_s)
    (kg/m^3) at compressive stress sigma >= 0 (Pa); sigma_s a small regularising stress."""
    return _f(cs_index) * np.log10(1.0 + _f(sigma) / _f(sigma_s))


def first_yield_stress(rho0, rho_ks, c_index, cs_index, sigma_k, sigma_s, iterations=200):
    """First yield (Pa): where the recompression line from rho_0, rho_0 + e(sigma), meets the
    virgin line; slightly above sigma_pc.  Bisection in log stress over [1e-3, 1e12] Pa
    (the gap rises monotonically with stress since C_s < C), vectorised."""
    rho0, rho_ks, c, cs, sk, ss = np.broadcast_arrays(*(_f(v) for v in (rho0, rho_ks, c_index, cs_index,
                                                                         sigma_k, sigma_s)))
    lo = np.full(rho0.shape, 1e-3)
    hi = np.full(rho0.shape, 1e12)
    for _ in range(iterations):
        mid = np.sqrt(lo * hi)
        gap = rho_ks + c * np.log10(mid / sk) - (rho0 + cs * np.log10(1.0 + mid / ss))
        lo, hi = np.where(gap < 0, mid, lo), np.where(gap < 0, hi, mid)
    return np.sqrt(lo * hi)


def plastic_target(sigma, rho_p, rho_ks, c_index, sigma_k, cs_index, sigma_s):
    """Equilibrium plastic density max(rho_p, rho_vcl(sigma) - e(sigma)) (kg/m^3) under sigma >= 0:
    it rises only where the state would lie beyond the virgin line (MODEL section 5)."""
    return np.maximum(_f(rho_p), virgin_density(sigma, rho_ks, c_index, sigma_k)
                      - elastic_density(sigma, cs_index, sigma_s))


def relax(target, rho, dt, tau):
    """rho <- target - (target - rho) exp(-dt / tau) (kg/m^3), exact however time is split
    (MODEL section 5); tau = 0 jumps to the target."""
    tau = _f(tau)
    decay = np.where(tau > 0.0, np.exp(-_f(dt) / np.where(tau > 0.0, tau, 1.0)), 0.0)
    return _f(target) - (_f(target) - _f(rho)) * decay


# --------------------------------------------------------------------------- closed forms
def bekker_rigid_wheel_sinkage(load, diameter, width, n, k_c, k_phi):
    """Bekker's rigid-wheel sinkage z0 = [3 W / ((3 - n)(k_c + b k_phi) sqrt(D))]^(2 / (2n + 1)) (m).

    W the wheel load (N), D the diameter, b the width (m).  It replaces the rim by a
    parabola and Bekker's integral of k z^n over the front arc by its series to the
    second term (exact at n = 1; the beta function differs by 2 % at n = 0.9).
    """
    sqrt_d = math.sqrt(diameter) if np.ndim(diameter) == 0 else np.sqrt(_f(diameter))
    return _pow(3.0 * load / ((3.0 - n) * (k_c + width * k_phi) * sqrt_d), 2.0 / (2.0 * n + 1.0))


def bekker_compaction_resistance(z0, width, n, k_c, k_phi):
    """Compaction (motion) resistance of a rigid wheel sunk z0 (m): the horizontal part of the
    Bekker pressure on the front arc, R_c = b k z0^(n+1) / (n + 1) with k = k_c / b + k_phi (N).
    Exact for any rim shape when the whole front arc is on virgin soil and the rear
    carries nothing."""
    return width * bekker_modulus(k_c, k_phi, width) * _pow(z0, n + 1.0) / (n + 1.0)


# --------------------------------------------------------------------------- 6a risk
RISK_BOUNDS = (0.5, 1.1)
"""Terranimo's class bounds on sigma / sigma_pc: low below 0.5, moderate 0.5 to 1.1, high above."""
RISK_LABELS = ("low (< 0.5 sigma_pc)", "moderate (0.5-1.1 sigma_pc)", "high (> 1.1 sigma_pc)")


def risk_ratio(sigma, sigma_pc):
    """Stress over precompression stress (-), the quantity Terranimo classifies (MODEL 6a)."""
    return _f(sigma) / _f(sigma_pc)


def risk_class(ratio):
    """Terranimo class of a stress ratio: 0 green (< 0.5), 1 yellow (0.5 <= r < 1.1), 2 red (>= 1.1)."""
    return np.digitize(_f(ratio), RISK_BOUNDS)


# --------------------------------------------------------------------------- 5b mean-stress compaction
# O'Sullivan & Robertson (1996), the law of SoilFlex and COMPSOIL, as MODEL section 5b states it
# (and the R package soilphysics, function soilDeformation, computes it).  Specific volume
# v = rho_s / rho; the lines are in ln p with p in kPa.  The published lines are undefined
# below 1 kPa (soilDeformation returns nothing there): the engine floors p at 1 kPa, so an
# unloaded cell sits at its unloaded specific volume v_u, the value of its recompression line
# at 1 kPa, and rho >= rho_0 always.  The kernel (kernels.compaction) does the same.
OSR_P_REF_PA = 1e3
"""p_ref of the published lines, Pa: ln p is ln(p / 1 kPa), floored at 0."""


def mean_normal_stress(sigma_z, k_ratio):
    """p = sigma_z (1 + 2 K) / 3 (the unit of sigma_z): the mean of sigma_z and two horizontal
    stresses K sigma_z, K the ratio of horizontal to vertical stress (MODEL section 5b)."""
    return _f(sigma_z) * (1.0 + 2.0 * _f(k_ratio)) / 3.0


def osr_log_stress(p):
    """L = ln(max(p, 1 kPa) / 1 kPa) (-), p in Pa: the published ln p, floored at 0."""
    return np.log(np.maximum(_f(p), OSR_P_REF_PA) / OSR_P_REF_PA)


def osr_kappa2(lam, kappa):
    """Default slope of the transitional line, kappa2 = sqrt(lambda kappa) (O'Sullivan & Robertson 1996)."""
    return np.sqrt(_f(lam) * _f(kappa))


def osr_points(v_i, n_vcl, lam, kappa, kappa2, m):
    """(L_y, v_y, L_t, v_t) of a soil first loaded from specific volume v_i: L = ln(p / 1 kPa)
    and v where its recompression line v_i - kappa L meets the yield line
    N - lambda m - lambda L (first yield), and where the transitional line of slope kappa2
    from there meets the virgin compression line N - lambda L."""
    v_i, n_vcl, lam, kappa, kappa2, m = (_f(x) for x in (v_i, n_vcl, lam, kappa, kappa2, m))
    l_y = (n_vcl - lam * m - v_i) / (lam - kappa)
    v_y = v_i - kappa * l_y
    l_t = (n_vcl - v_y - kappa2 * l_y) / (lam - kappa2)
    return l_y, v_y, l_t, n_vcl - lam * l_t


def osr_loading_volume(log_p, v_i, n_vcl, lam, kappa, kappa2, m):
    """Specific volume (-) of a soil first loaded from v_i to L = ln(p / 1 kPa) >= 0: along the
    recompression line to the yield line, the transitional line to the VCL, then the VCL; the
    three lines cross in that order (kappa < kappa2 < lambda, L_y >= 0), so v is their minimum."""
    l_y, v_y, _, _ = osr_points(v_i, n_vcl, lam, kappa, kappa2, m)
    log_p = _f(log_p)
    recompression, transitional = _f(v_i) - _f(kappa) * log_p, v_y - _f(kappa2) * (log_p - l_y)
    return np.minimum(np.minimum(recompression, transitional), _f(n_vcl) - _f(lam) * log_p)


def osr_unloaded_volume(log_p, v_i, n_vcl, lam, kappa, kappa2, m):
    """v_u (-) after first loading to L and full unloading: the rebound v + kappa L (MODEL 5b)."""
    return osr_loading_volume(log_p, v_i, n_vcl, lam, kappa, kappa2, m) + _f(kappa) * _f(log_p)


def osr_memory_log_stress(v_u, v_i, n_vcl, lam, kappa, kappa2, m):
    """The inverse of :func:`osr_unloaded_volume`: L = ln(p / 1 kPa) at which a cell of unloaded
    specific volume v_u <= v_i meets its first-loading line again on reloading (its stress
    memory, the largest p it has seen beyond first yield); L_y for the undisturbed v_u = v_i."""
    l_y, v_y, _, _ = osr_points(v_i, n_vcl, lam, kappa, kappa2, m)
    v_u, kappa, kappa2 = _f(v_u), _f(kappa), _f(kappa2)
    along = np.minimum((v_y + kappa2 * l_y - v_u) / (kappa2 - kappa), (_f(n_vcl) - v_u) / (_f(lam) - kappa))
    return np.maximum(l_y, along)


def osr_final_density(p, rho_s, rho_i, n_vcl, lam, kappa, kappa2, m):
    """Bulk density (kg/m^3, or the unit of rho_s) of a soil of initial density rho_i after it is
    loaded to the mean normal stress p (Pa) and unloaded: soilphysics' soilDeformation fBD,
    unrounded (MODEL 5b regression: 300 kPa gives 1.6385 Mg/m^3)."""
    v_i = _f(rho_s) / _f(rho_i)
    return _f(rho_s) / osr_unloaded_volume(osr_log_stress(p), v_i, n_vcl, lam, kappa, kappa2, m)


def osr_history(p, rho_s, rho_i, n_vcl, lam, kappa, kappa2, m, dt=0.0, tau=0.0):
    """Densities (rho, rho_p) (kg/m^3) of one cell along a history of mean normal stresses
    ``p`` (Pa, first axis the steps; ``dt`` one value or one per step): the cell's memory is
    its plastic density rho_p =
    rho_s / v_u, the density it returns to when unloaded, which only rises, to the plastic
    density of the first-loading line at the current stress (:func:`osr_unloaded_volume`),
    relaxing towards it with time constant tau as the Larson law does (:func:`relax`;
    tau = 0: at once); under stress the cell lies on its recompression line v_u - kappa L.
    Reloading below the largest stress seen is therefore elastic."""
    p = _f(p)
    v_i = _f(rho_s) / _f(rho_i)
    rho_p = np.broadcast_to(_f(rho_i), p.shape[1:]).astype(np.float64)
    rho, plastic = np.empty(p.shape), np.empty(p.shape)
    dt = np.broadcast_to(_f(dt), p.shape[:1])
    for n in range(p.shape[0]):
        log_p = osr_log_stress(p[n])
        target = np.maximum(rho_p, _f(rho_s) / osr_unloaded_volume(log_p, v_i, n_vcl, lam, kappa, kappa2, m))
        rho_p = relax(target, rho_p, dt[n], tau)
        rho[n] = _f(rho_s) / (_f(rho_s) / rho_p - _f(kappa) * log_p)
        plastic[n] = rho_p
    return rho, plastic


def osr_precompression_stress(rho_s, rho_i, n_vcl, lam, kappa, k_ratio):
    """sigma_pc (Pa) as a vertical stress: 3 p_c / (1 + 2 K) with ln(p_c / 1 kPa) =
    (N - v_i) / (lambda - kappa), where the recompression line through the initial state
    meets the VCL.  That is the precompression stress of Casagrande's construction and the
    sigma_pc of Terranimo, whose first yield at 0.5 sigma_pc is the yield line at
    m = ln 2 (1 - kappa / lambda) ~ 0.69 (MODEL 5b); with m = 1.3 the soil first yields at
    exp(-1.3 lambda / (lambda - kappa)) sigma_pc (0.24 sigma_pc in the regression soil)."""
    v_i = _f(rho_s) / _f(rho_i)
    p_c = OSR_P_REF_PA * np.exp((_f(n_vcl) - v_i) / (_f(lam) - _f(kappa)))
    return 3.0 * p_c / (1.0 + 2.0 * _f(k_ratio))


def osr_first_yield_stress(rho_s, rho_i, n_vcl, lam, kappa, m, k_ratio):
    """First yield (Pa) as a vertical stress: 3 p_y / (1 + 2 K), p_y where the recompression line
    from the initial state meets the yield line (12.7 kPa of p in the MODEL 5b regression)."""
    l_y = (_f(n_vcl) - _f(lam) * _f(m) - _f(rho_s) / _f(rho_i)) / (_f(lam) - _f(kappa))
    return 3.0 * OSR_P_REF_PA * np.exp(l_y) / (1.0 + 2.0 * _f(k_ratio))


def osullivan_1999_parameters(water_content_percent, texture):
    """(N, lambda, kappa) of O'Sullivan, Henshall & Dickson (1999), Soil Till. Res. 49: 325-335,
    pedotransfer functions of the gravimetric water content w (%) for ``sandy_loam`` and
    ``clay_loam`` (MODEL 5b; soilphysics' compressive_properties5 states the same)."""
    w = _f(water_content_percent)
    if texture == "sandy_loam":
        n_vcl = 2.430 - 0.0055 * (w - 11.2) ** 2
        lam = (n_vcl - 1.572) / 17.0
        return n_vcl, lam, lam * (0.119 - 0.082 * w / 17.0)
    if texture == "clay_loam":
        n_vcl = 2.813 - 0.0128 * (w - 17.4) ** 2
        lam = (n_vcl - 1.557) / 26.0
        return n_vcl, lam, lam * (0.119 - 0.082 * w / 26.0)
    raise ValueError(f"texture must be 'sandy_loam' or 'clay_loam', got {texture!r}")
