"""Every law's Taichi function against the float64 reference (engine.reference) on random inputs.

A small test kernel evaluates one @ti.func over an ndarray of random inputs; the same
inputs (rounded to the runtime's precision first, so that both sides see the same
numbers) go through the reference in float64.

Tolerances.  f64: 1e-12 relative.  f32: 1e-5 relative, about 84 ulps (eps = 1.19e-7):
each law is at most a dozen roundings plus one pow/exp/log (correctly rounded to about
one ulp), and the inputs are the rounded ones, so the f32 error is a few 1e-7; 1e-5
leaves room for the amplification of pow (n ln z of order 10) and is still 1000 times
smaller than any error that would matter against soil data (a few per cent).
Where a law subtracts terms of similar size (Wong's line near zero pressure, the slip
ratio near free rolling, Cerruti's tensile and compressive halves, 1 - exp(-j/K) at
small j, k_n delta - c_n v_z) the error is measured against the size of the terms
(``scale``), which is what round-off is proportional to; that scale is named in each test.
"""
import math

import numpy as np
import pytest
import taichi as ti

from terratire.engine import reference as ref
from terratire.kernels import compaction as kcomp
from terratire.kernels import contact as ct
from terratire.kernels import diagnostics as kd
from terratire.kernels import subsoil_stress as ks

N = 2000
TOL = {"f64": 1e-12, "f32": 1e-5}


@pytest.fixture(params=["f64", "f32"])
def prec(request):
    """(info, tolerance) for a fresh runtime in each precision."""
    info = request.getfixturevalue("ti64" if request.param == "f64" else "ti32")
    return info, TOL[request.param]


def rounded(info, *arrays):
    """The inputs as the kernel sees them: in the runtime's dtype (float64 copies for the reference)."""
    out = [np.ascontiguousarray(np.asarray(a, dtype=np.float64).astype(info.real_np)) for a in arrays]
    return out


def assert_close(got, want, tol, scale=None, what=""):
    """|got - want| <= tol * max(|want|, scale) elementwise; reports the worst element."""
    got, want = np.asarray(got, np.float64), np.asarray(want, np.float64)
    bound = tol * np.maximum(np.abs(want), 0.0 if scale is None else np.abs(scale))
    err = np.abs(got - want)
    assert np.all(np.isfinite(got)), what
    worst = int(np.argmax(err - bound))
    assert np.all(err <= bound), (f"{what}: worst element {worst}: got {got.flat[worst]!r}, reference "
                                  f"{want.flat[worst]!r}, error {err.flat[worst]:.3g} > {bound.flat[worst]:.3g}")


def loguniform(rng, lo, hi, n=N):
    return np.exp(rng.uniform(math.log(lo), math.log(hi), n))


# --------------------------------------------------------------------------- test kernels
@ti.kernel
def eval_penalty(x: ti.types.ndarray(), out: ti.types.ndarray()):
    for i in range(x.shape[0]):
        out[i] = ct.func_penalty_normal(x[i, 0], x[i, 1], x[i, 2], x[i, 3])


@ti.kernel
def eval_bekker_normal(x: ti.types.ndarray(), grahn: ti.template(), out: ti.types.ndarray()):
    for i in range(x.shape[0]):
        out[i, 0] = ct.func_bekker_normal(x[i, 0], x[i, 1], x[i, 2], x[i, 3], x[i, 4], x[i, 5], x[i, 6], x[i, 7],
                                          x[i, 8], x[i, 9], grahn)
        out[i, 1] = ct.func_wong_rebound(x[i, 1], x[i, 3], x[i, 4], x[i, 5], x[i, 6], x[i, 7])
        out[i, 2] = ct.func_grahn_modulus(x[i, 3], x[i, 2], x[i, 8], x[i, 9])
        out[i, 3] = kd.func_bekker_rut(0.0, -x[i, 1], x[i, 3], x[i, 4], x[i, 5], x[i, 6], x[i, 7], ti.static(1))


@ti.kernel
def eval_janosi(x: ti.types.ndarray(), out: ti.types.ndarray()):
    for i in range(x.shape[0]):
        tau = ct.func_janosi_shear(ti.Vector([x[i, 0], x[i, 1]]), x[i, 2], x[i, 3], x[i, 4], x[i, 5], x[i, 6])
        out[i, 0] = tau[0]
        out[i, 1] = tau[1]


@ti.kernel
def eval_bulldozing(x: ti.types.ndarray(), out: ti.types.ndarray()):
    for i in range(x.shape[0]):
        out[i] = ct.func_bulldozing(x[i, 0], x[i, 1], x[i, 2], x[i, 3], x[i, 4], x[i, 5], x[i, 6], x[i, 7])


@ti.kernel
def eval_slip(x: ti.types.ndarray(), out: ti.types.ndarray()):
    for i in range(x.shape[0]):
        out[i] = kd.func_slip_ratio(x[i, 0], x[i, 1], x[i, 2])


@ti.kernel
def eval_compaction(x: ti.types.ndarray(), out: ti.types.ndarray()):
    """x = (sigma, rho, rho_ks, C, sigma_k, C_s, sigma_s)."""
    for i in range(x.shape[0]):
        out[i, 0] = kcomp.func_virgin(x[i, 0], x[i, 2], x[i, 3], x[i, 4])
        out[i, 1] = kcomp.func_virgin_stress(x[i, 1], x[i, 2], x[i, 3], x[i, 4])
        out[i, 2] = kcomp.func_elastic(x[i, 0], x[i, 5], x[i, 6])


def run(kernel, x, shape_out, *static):
    out = np.zeros(shape_out, dtype=x.dtype)
    kernel(x, *static, out) if static else kernel(x, out)
    return out.astype(np.float64)


# --------------------------------------------------------------------------- normal laws
def test_penalty_law(prec):
    info, tol = prec
    rng = np.random.default_rng(1)
    depth, vz, k, c = rounded(info, loguniform(rng, 1e-5, 0.2), rng.uniform(-0.5, 0.5, N),
                              loguniform(rng, 1e5, 1e8), loguniform(rng, 1e2, 1e6))
    got = run(eval_penalty, np.stack([depth, vz, k, c], axis=1), N)
    d, v, kk, cc = (a.astype(np.float64) for a in (depth, vz, k, c))
    want = ref.penalty_normal_stress(d, -v, kk, cc)
    assert (want == 0).any() and (want > 0).any()          # both sides of the clip are exercised
    assert_close(got, want, tol, scale=kk * d + cc * np.abs(v), what="penalty (scale: k_n delta + c_n |v_z|)")


def _bekker_inputs(info, rng, grahn_rate=False):
    """depth, z_u (half below, half above depth), rate, k, n, k0, A_u, plastic, v_ref, a."""
    depth = loguniform(rng, 1e-4, 0.3)
    z_u = depth * np.where(rng.random(N) < 0.5, rng.uniform(0.2, 1.0, N), rng.uniform(1.0, 3.0, N))
    z_u[::7] = depth[::7]                                  # exactly on the virgin branch's edge
    k = loguniform(rng, 1e5, 1e7)
    n = rng.uniform(0.3, 1.5, N)
    k0 = np.where(rng.random(N) < 0.2, 0.0, loguniform(rng, 1e5, 1e8))
    a_u = np.where(rng.random(N) < 0.2, 0.0, loguniform(rng, 1e7, 1e10))
    plastic = (rng.random(N) < 0.15).astype(float)
    rate = loguniform(rng, 1e-5, 2.0)
    v_ref = loguniform(rng, 1e-4, 1e-2)
    a = rng.uniform(0.0, 0.5, N)
    return rounded(info, depth, z_u, rate, k, n, k0, a_u, plastic, v_ref, a)


@pytest.mark.parametrize("law", ["bekker", "grahn"])
def test_bekker_wong_and_grahn_normal_laws(prec, law):
    """Virgin loading, Wong's unloading/reloading line (elastic and plastic), Grahn's modulus,
    Wong's rebound and the rut the diagnostics report."""
    info, tol = prec
    rng = np.random.default_rng(2 if law == "bekker" else 3)
    x = _bekker_inputs(info, rng)
    got = run(eval_bekker_normal, np.stack(x, axis=1), (N, 4), law == "grahn")
    depth, z_u, rate, k, n, k0, a_u, plastic, v_ref, a = (v.astype(np.float64) for v in x)
    plastic = plastic > 0
    want = ref.bekker_normal_stress(depth, z_u, k, n, k0, a_u, plastic, rate=rate,
                                    v_ref=v_ref if law == "grahn" else None, a=a)
    virgin = depth >= z_u
    unloading = ~virgin & ~plastic & (k0 + a_u * z_u > 0)
    assert virgin.sum() > 100 and unloading.sum() > 100 and (unloading & (want == 0)).sum() > 10
    if law == "grahn":
        assert (virgin & (rate > v_ref)).sum() > 100 and (virgin & (rate <= v_ref)).sum() > 20
    # scale: the pressure p_u = k z_u^n the unloading line starts from (the line subtracts from it)
    p_u = ref.bekker_pressure(z_u, k, n)
    assert_close(got[:, 0], want, tol, scale=np.where(virgin, 0.0, p_u), what=f"{law} normal stress")
    assert_close(got[:, 1], ref.wong_rebound(z_u, k, n, k0, a_u, plastic), tol, what="Wong rebound")
    assert_close(got[:, 2], ref.grahn_modulus(k, rate, v_ref, a), tol, what="Grahn modulus")
    assert_close(got[:, 3], ref.bekker_rut(z_u, k, n, k0, a_u, plastic), tol, scale=z_u, what="rut (scale z_u)")


def test_bekker_sinkage_inverts_the_pressure_and_the_size_effect():
    """z(p(z)) = z; a wider plate sinks more under the same pressure when k_c > 0 (Bekker's
    size effect: k = k_c / b + k_phi falls with b), by (k(b1) / k(b2))^(1/n)."""
    rng = np.random.default_rng(9)
    z, n = loguniform(rng, 1e-4, 0.3), rng.uniform(0.3, 1.5, N)
    k_c, k_phi = loguniform(rng, 1e3, 1e5), loguniform(rng, 1e5, 1e7)
    k = ref.bekker_modulus(k_c, k_phi, 0.2)
    assert np.allclose(ref.bekker_sinkage(ref.bekker_pressure(z, k, n), k, n), z, rtol=1e-13, atol=0)
    p = ref.bekker_pressure(z, k, n)
    wide = ref.bekker_sinkage(p, ref.bekker_modulus(k_c, k_phi, 0.4), n)
    assert np.all(wide > z)
    assert np.allclose(wide / z, (k / (k_c / 0.4 + k_phi)) ** (1.0 / n), rtol=1e-13)


def test_wong_line_is_continuous_with_the_virgin_curve_and_stiffer():
    """Reference: at z = z_u the unloading line meets p_u; below, it falls with slope k_u."""
    rng = np.random.default_rng(4)
    z_u, k, n = loguniform(rng, 1e-3, 0.2), loguniform(rng, 1e5, 1e7), rng.uniform(0.5, 1.2, N)
    k0, a_u = loguniform(rng, 1e6, 1e8), loguniform(rng, 1e8, 1e10)
    p_u = ref.bekker_pressure(z_u, k, n)
    assert np.allclose(ref.wong_pressure(z_u, z_u, k, n, k0, a_u), p_u, rtol=1e-14)
    dz = 1e-6 * z_u
    p = ref.wong_pressure(z_u - dz, z_u, k, n, k0, a_u)
    live = p > 0
    assert np.allclose((p_u - p)[live] / dz[live], (k0 + a_u * z_u)[live], rtol=1e-6)
    assert np.all(ref.wong_pressure(0.5 * z_u, z_u, k, n, k0, a_u, plastic=True) == 0.0)


# --------------------------------------------------------------------------- shear, bulldozing
def test_janosi_shear_with_combined_slip(prec):
    info, tol = prec
    rng = np.random.default_rng(5)
    j = rng.normal(0.0, 1.0, (N, 2)) * loguniform(rng, 1e-4, 0.3)[:, None]
    j[::50] = 0.0                                        # no displacement: no stress
    x = rounded(info, j[:, 0], j[:, 1], loguniform(rng, 1e3, 3e5), rng.uniform(0.0, 20e3, N),
                np.tan(rng.uniform(0.0, 0.8, N)), loguniform(rng, 5e-3, 0.05), loguniform(rng, 5e-3, 0.05))
    got = run(eval_janosi, np.stack(x, axis=1), (N, 2))
    jx, jy, sigma, c, tan_phi, kx, ky = (v.astype(np.float64) for v in x)
    want = ref.janosi_shear_stress(np.stack([jx, jy], axis=1), sigma, c, tan_phi, kx, ky)
    tau_max = ref.shear_strength(sigma, c, tan_phi)
    # scale: the envelope tau_max (1 - exp(-jhat) loses digits at small jhat)
    assert_close(got, want, tol, scale=tau_max[:, None], what="Janosi shear (scale tau_max)")
    assert np.all(np.linalg.norm(want, axis=1) <= tau_max * (1 + 1e-15))
    moving = np.hypot(jx, jy) > 0
    assert np.all(np.einsum("ij,ij->i", want, np.stack([jx, jy], axis=1))[moving] < 0)   # opposes the slip


def test_bulldozing(prec):
    info, tol = prec
    rng = np.random.default_rng(6)
    x = rounded(info, loguniform(rng, 1e-4, 0.2), rng.choice([-1.0, 0.0, 1.0], N), rng.uniform(-1, 1, N),
                loguniform(rng, 1e-3, 3.0), loguniform(rng, 1e-3, 0.1), rng.uniform(1e4, 2e4, N),
                rng.uniform(0.0, 20e3, N), ref.passive_earth_coefficient(rng.uniform(0.0, 0.8, N)))
    x[3][::11] = np.abs(x[2][::11]) * 0.5               # sin(beta) capped at 1
    got = run(eval_bulldozing, np.stack(x, axis=1), N)
    z, side, v_lat, v_hor, arc, gamma, c, n_phi = (v.astype(np.float64) for v in x)
    want = ref.bulldozing_lateral_force(z, side, v_lat, v_hor, arc, gamma, c, n_phi)
    assert (want != 0).sum() > 300 and (want == 0).sum() > 300
    assert np.all(want * side <= 0)                      # the soil pushes the sidewall back inwards
    assert_close(got, want, tol, what="bulldozing")


def test_passive_earth_pressure_matches_rankine():
    """N_phi = tan^2(45 + phi/2) = (1 + sin phi) / (1 - sin phi) (Rankine's passive coefficient)."""
    phi = np.linspace(0.0, 1.2, 50)
    assert np.allclose(ref.passive_earth_coefficient(phi), (1 + np.sin(phi)) / (1 - np.sin(phi)), rtol=1e-13)


# --------------------------------------------------------------------------- slip
def test_slip_ratio_kernel_reference_and_inverse(prec):
    info, tol = prec
    rng = np.random.default_rng(7)
    x = rounded(info, rng.uniform(-30, 30, N), rng.uniform(0.2, 1.0, N), rng.uniform(-10, 10, N))
    x[0][:5] = 0.0
    x[2][:5] = 0.0                                       # a wheel at rest: s = 0
    got = run(eval_slip, np.stack(x, axis=1), N)
    want = ref.slip_ratio(*(v.astype(np.float64) for v in x))
    assert np.all(want[:5] == 0.0) and np.all(np.abs(want) <= 1.0)
    assert_close(got, want, tol, scale=1.0, what="slip ratio (scale 1: s is bounded by 1)")
    # round trip through the inverse, driving and braking, at forward speed V_x >= 0
    s = rng.uniform(-1.0, 0.95, N)
    r_e, vx = rng.uniform(0.2, 1.0, N), rng.uniform(0.0, 10.0, N)
    omega = ref.spin_from_slip(s, r_e, vx)
    moving = vx > 0
    assert np.allclose(ref.slip_ratio(omega, r_e, vx)[moving], s[moving], rtol=0, atol=1e-12)
    x = rounded(info, omega, r_e, vx)
    back = run(eval_slip, np.stack(x, axis=1), N)
    assert_close(back[moving], s[moving], 10 * tol, scale=1.0, what="slip round trip through the kernel")


def test_slip_matches_wong_and_braking_definitions():
    """MODEL 2.3: driving s = Wong's i = 1 - V/(omega R), braking s = (omega R - V) / V."""
    rng = np.random.default_rng(8)
    r, v = rng.uniform(0.3, 0.7, 100), rng.uniform(0.5, 5.0, 100)
    w_drive = v / r * rng.uniform(1.0, 5.0, 100)
    w_brake = v / r * rng.uniform(0.0, 1.0, 100)
    assert np.allclose(ref.slip_ratio(w_drive, r, v), 1 - v / (w_drive * r), rtol=0, atol=1e-14)
    assert np.allclose(ref.slip_ratio(w_brake, r, v), (w_brake * r - v) / v, rtol=0, atol=1e-14)


# --------------------------------------------------------------------------- subsoil stress
def _stress_kernel(info, nu, points, xy, force):
    n, m = len(xy), len(points)
    load_xy, load_force = ks.load_fields(n)
    load_xy.from_numpy(xy.astype(info.real_np))
    load_force.from_numpy(force.astype(info.real_np))
    pts = ti.Vector.field(3, float, m)
    pts.from_numpy(points.astype(info.real_np))
    out = ti.field(float, m)
    ks.kernel_stress_points(nu, ks.nu_quarters(nu), load_xy, load_force, n, pts, out)
    return out.to_numpy().astype(np.float64)


@pytest.mark.parametrize("nu", [3.0, 4.0, 5.0, 3.5, 4.3])      # 4.3: the run-time pow path
def test_stress_point_kernel(prec, nu):
    """Froehlich-Boussinesq + Cerruti of random loads at random cells (scale: the sum of the
    pairs' magnitudes, since Cerruti's halves cancel), and the axis closed form."""
    info, tol = prec
    rng = np.random.default_rng(int(10 * nu))
    k, m = 37, 500
    xy, points = rng.uniform(-0.3, 0.3, (k, 2)), np.column_stack([rng.uniform(-0.5, 0.5, (m, 2)),
                                                                   loguniform(rng, 0.02, 0.8, m)])
    force = np.column_stack([rng.uniform(-200, 200, (k, 2)), rng.uniform(-2000, 0, k)])
    xy, points, force = (v.astype(np.float64) for v in rounded(info, xy, points, force))
    got = _stress_kernel(info, nu, points, xy, force)
    want = ref.superposed_stress(points, xy, force, nu)
    dx = points[:, None, 0] - xy[None, :, 0]
    dy = points[:, None, 1] - xy[None, :, 1]
    kz, kx, ky = ref.point_load_kernels(dx, dy, points[:, None, 2], nu)
    scale = (np.abs(force[None, :, 2] * kz) + np.abs(force[None, :, 0] * kx) + np.abs(force[None, :, 1] * ky)).sum(1)
    assert_close(got, want, tol, scale=scale, what=f"stress nu={nu}")
    # on the axis of a vertical point load: sigma_z = nu F / (2 pi z^2), Cerruti zero
    z = loguniform(rng, 0.01, 1.0, 50)
    w = 1234.5
    axis = np.column_stack([np.full(50, 0.1), np.full(50, -0.2), z])
    closed = nu * w / (2 * math.pi * z ** 2)
    assert_close(ref.superposed_stress(axis, [[0.1, -0.2]], [[300.0, -70.0, -w]], nu), closed, 1e-13)
    axis, = rounded(info, axis)
    got = _stress_kernel(info, nu, axis.astype(np.float64), np.array([[0.1, -0.2]]), np.array([[300.0, -70.0, -w]]))
    assert_close(got, closed, tol, what="stress on the axis")


def test_reference_stress_is_boussinesq_and_cerruti_at_nu_3():
    """At nu = 3: sigma_z = 3 W z^3 / (2 pi R^5) + 3 H x z^2 / (2 pi R^5) (MODEL section 4's
    elastic forms, x the distance along H), written independently of the reference."""
    rng = np.random.default_rng(11)
    dx, dy, z = rng.uniform(-1, 1, N), rng.uniform(-1, 1, N), loguniform(rng, 0.01, 1.0)
    f = np.column_stack([rng.uniform(-100, 100, (N, 2)), rng.uniform(-1000, 0, N)])
    r5 = (dx ** 2 + dy ** 2 + z ** 2) ** 2.5
    classic = (3 * -f[:, 2] * z ** 3 + 3 * (f[:, 0] * dx + f[:, 1] * dy) * z ** 2) / (2 * math.pi * r5)
    scale = ((3 * np.abs(f[:, 2]) * z ** 3 + 3 * np.hypot(f[:, 0], f[:, 1]) * np.hypot(dx, dy) * z ** 2)
             / (2 * math.pi * r5))
    assert_close(ref.point_load_stress(f, dx, dy, z, 3.0), classic, 1e-13, scale=scale)
    # the circular-load closed form is the point kernel integrated over the disc (nu = 5)
    q, a, zz = 1e5, 0.3, 0.5
    g, wg = np.polynomial.legendre.leggauss(200)
    rr = 0.5 * a * (g + 1)
    disc = (q * 2 * math.pi * rr * ref.point_load_kernels(rr, 0.0, zz, 5.0)[0] * 0.5 * a * wg).sum()
    assert disc == pytest.approx(float(ref.circular_load_axis_stress(q, a, zz, 5.0)), rel=1e-12)


# --------------------------------------------------------------------------- compaction
def test_compaction_lines_kernel_against_reference(prec):
    """The compaction kernel's virgin line, its inverse and the recompression line."""
    info, tol = prec
    rng = np.random.default_rng(12)
    rho_ks = rng.uniform(1100, 1600, N)
    c = rng.uniform(30, 290, N)
    rho = rho_ks + rng.uniform(-150, 150, N)
    x = rounded(info, loguniform(rng, 1e2, 1e7), rho, rho_ks, c, rng.uniform(5e4, 2e5, N),
                c * rng.uniform(0.02, 0.3, N),
                rng.uniform(5e3, 2e4, N))
    got = run(eval_compaction, np.stack(x, axis=1), (N, 3))
    sigma, rho, rho_ks, c, sigma_k, cs, sigma_s = (v.astype(np.float64) for v in x)
    assert_close(got[:, 0], ref.virgin_density(sigma, rho_ks, c, sigma_k), tol, what="virgin line")
    assert_close(got[:, 1], ref.virgin_stress(rho, rho_ks, c, sigma_k), tol, what="virgin stress")
    # scale: C_s log10(2), the gain at sigma = sigma_s (1 + sigma/sigma_s rounds at small stress)
    assert_close(got[:, 2], ref.elastic_density(sigma, cs, sigma_s), tol, scale=cs * math.log10(2.0),
                 what="recompression line")


def test_precompression_and_first_yield():
    """sigma_pc puts rho_0 on the virgin line; first yield is where rho_0 + e(sigma) meets it,
    above sigma_pc; rho_kS moves with saturation by S_T."""
    rng = np.random.default_rng(13)
    n = 200
    rho0, c = rng.uniform(1200, 1500, n), rng.uniform(30, 290, n)
    rho_k = rho0 + rng.uniform(-80, 80, n)          # sigma_pc within 1e-6 .. 1e6 sigma_k (at C = 30, S_T below)
    cs, sk, ss = c * rng.uniform(0.02, 0.3, n), rng.uniform(5e4, 2e5, n), rng.uniform(5e3, 2e4, n)
    s1, s_k, s_t = rng.uniform(0, 1, n), rng.uniform(0, 1, n), rng.uniform(-50, 50, n)
    rho_ks = ref.reference_density(rho_k, s_t, s1, s_k)
    assert np.allclose(rho_ks - rho_k, s_t * (s1 - s_k), rtol=1e-9, atol=1e-10)
    pc = ref.precompression_stress(rho0, rho_ks, c, sk)
    assert np.allclose(ref.virgin_density(pc, rho_ks, c, sk), rho0, rtol=1e-13)
    sy = ref.first_yield_stress(rho0, rho_ks, c, cs, sk, ss)
    assert np.all(sy > pc)
    assert np.allclose(ref.virgin_density(sy, rho_ks, c, sk), rho0 + ref.elastic_density(sy, cs, ss), rtol=1e-13)
    # the engine's soil-config entry point gives the reference's number
    from terratire.engine.config import precompression_stress, load_soil
    layer = load_soil("sandy_loam_11").layers[0]
    cmp = layer.compression
    assert precompression_stress(layer) == pytest.approx(float(ref.precompression_stress(
        layer.density_kg_m3, ref.reference_density(cmp.rho_k_kg_m3, cmp.saturation_slope_kg_m3, layer.saturation,
                                                   cmp.saturation_ref), cmp.index_c_kg_m3, cmp.sigma_k_pa)), rel=1e-15)


# --------------------------------------------------------------------------- closed forms
def _rigid_wheel_quadrature(z0, diameter, width, k, n, m=100):
    """Vertical load and horizontal resistance of Bekker pressure k z^n acting radially on the
    front arc of a circular rim sunk z0 (rear unloaded), by Gauss-Legendre over the angle
    theta = theta_1 (1 - u^2), which smooths the z^n edge at theta_1 (converged to 1e-14)."""
    r = 0.5 * diameter
    theta1 = math.acos(1.0 - z0 / r)
    g, w = np.polynomial.legendre.leggauss(m)
    u = 0.5 * (g + 1.0)
    th = theta1 * (1.0 - u * u)
    p = k * (r * (np.cos(th) - math.cos(theta1))) ** n
    wt = theta1 * u * w * width * r
    return (wt * p * np.cos(th)).sum(), (wt * p * np.sin(th)).sum()


@pytest.mark.parametrize("n", [0.9, 1.0])
def test_bekker_rigid_wheel_closed_forms(n):
    """The sinkage formula against the rim integral: beyond the parabola (whose error is
    measured at -0.3 z0/D here) its only approximation is Bekker's series for the arc
    integral, exact at n = 1, 2 % high at n = 0.9 (the beta function B(n+1, 1/2) / 2 = 0.686
    against (3 - n) / 3 = 0.700).
    The compaction resistance b k z0^(n+1) / (n+1) is exact for a rim on virgin soil."""
    k_c, k_phi, b, d = 52.53e3, 1127.97e3, 0.305, 1.372
    k = float(ref.bekker_modulus(k_c, k_phi, b))
    for load in (50.0, 500.0, 4000.0):
        z0 = float(ref.bekker_rigid_wheel_sinkage(load, d, b, n, k_c, k_phi))
        w, r_c = _rigid_wheel_quadrature(z0, d, b, k, n)
        beta = math.gamma(n + 1) * math.gamma(0.5) / math.gamma(n + 1.5) / 2
        expected = beta / ((3.0 - n) / 3.0)                 # quadrature / closed form at z0/D -> 0
        assert w / load == pytest.approx(expected, rel=0.5 * z0 / d)
        assert r_c == pytest.approx(float(ref.bekker_compaction_resistance(z0, b, n, k_c, k_phi)), rel=1e-12)


def test_risk_classes_follow_terranimo():
    """Terranimo: green below 0.5 sigma_pc, yellow up to 1.1, red above (MODEL 6a)."""
    pc = 40e3
    sigma = pc * np.array([0.0, 0.3, 0.4999, 0.5, 0.8, 1.0999, 1.1, 2.0, 10.0])
    cls = ref.risk_class(ref.risk_ratio(sigma, pc))
    assert cls.tolist() == [0, 0, 0, 1, 1, 1, 2, 2, 2]
    from terratire.engine import plots
    fields = {"sigma_z_max": np.full((2, 2, 3), 30e3), "precompression_stress": np.array([20e3, 40e3, 100e3])}
    assert np.allclose(plots.risk_ratio(fields)[0, 0], [1.5, 0.75, 0.3], rtol=1e-15)


# --------------------------------------------------------------------------- composition
@ti.kernel
def eval_soil_force(soil: ti.template(), law: ti.template(), x: ti.types.ndarray(), dt: float,
                    f_out: ti.types.ndarray()):
    """x[n] = (p, v, Ec, Ey, Er) of node n; the nodes run one after another (as on the CPU)."""
    ti.loop_config(serialize=True)
    for n in range(x.shape[0]):
        p = ti.Vector([x[n, 0], x[n, 1], x[n, 2]])
        v = ti.Vector([x[n, 3], x[n, 4], x[n, 5]])
        ec = ti.Vector([x[n, 6], x[n, 7], x[n, 8]])
        ey = ti.Vector([x[n, 9], x[n, 10], x[n, 11]])
        er = ti.Vector([x[n, 12], x[n, 13], x[n, 14]])
        f = ct.func_soil_force(n, p, v, p, ec, ey, er, dt, soil, law, False)
        for c in ti.static(range(3)):
            f_out[n, c] = f[c]


@pytest.mark.parametrize("law", ["penalty", "bekker", "grahn"])
def test_soil_force_composes_the_laws_from_the_soil_parameters(prec, law):
    """func_soil_force through a SoilContact built from the configs, for nodes in separate
    columns of a flat soil whose memory holds a sinkage z_u (so that about half the nodes
    reload along Wong's line): the normal law, Janosi shear and bulldozing of the reference
    with parameters taken from the configs here, not from engine.contact (scale: the
    node's normal force sigma A; for the Wong branch p_u A)."""
    from terratire.engine.config import ContactOptions, TerrainGrid, TireSpec, load_soil
    from terratire.engine.contact import SoilContact

    info, tol = prec
    spec = TireSpec(name="w", model="rigid", unloaded_radius_m=0.5, width_m=0.3, rim_mass_kg=10.0,
                    masses_per_plane=8, nodes_across=3)
    grid = TerrainGrid(length_m=3.0, width_m=1.2, spacing_m=0.02, depth_m=0.5, cells_per_column=4)
    soil = load_soil("sandy_loam_11")
    soil = soil.model_copy(update={"shear": soil.shear.model_copy(update={"janosi_ky_m": 0.04}),   # K_y != K_x
                                   "bekker": soil.bekker.model_copy(update={"k0_pa_m": 2e6})})
    opts = ContactOptions(normal_law=law, penalty_damping_pa_s_m=3e4, shear=True, bulldozing=True)
    contact = SoilContact(spec, 24, soil, opts, grid)
    z_mem = 0.03
    contact.lowest.fill(-z_mem)
    rng = np.random.default_rng({"penalty": 20, "bekker": 21, "grahn": 22}[law])
    n = 24
    xy = np.array([(-1.2 + 0.24 * (i % 10), -0.4 + 0.2 * (i // 10)) for i in range(n)])   # 0.2 m apart
    depth = loguniform(rng, 1e-3, 0.1, n)
    depth[1::3] = z_mem - rng.uniform(0.0, 4e-3, len(depth[1::3]))   # within Wong's rebound (3.3 mm here)
    depth[2::3] = rng.uniform(z_mem, 0.1, len(depth[2::3]))          # virgin loading
    depth[::6] = -0.01                                   # above the surface: no force, shear reset
    v = rng.normal(0.0, 0.5, (n, 3))
    theta = rng.uniform(-0.6, 0.6, n)                    # node angle from the bottom, about the y axis
    ey = np.tile([0.0, 1.0, 0.0], (n, 1))
    er = np.column_stack([np.sin(theta), np.zeros(n), -np.cos(theta)])
    ec = np.cross(ey, er)
    dt = 2e-4
    x, = rounded(info, np.column_stack([xy, -depth, v, ec, ey, er]))
    f = np.zeros((n, 3), dtype=info.real_np)
    eval_soil_force(contact, contact.law, x, dt, f)
    x = x.astype(np.float64)
    p, v, ec, ey, er = x[:, 0:3], x[:, 3:6], x[:, 6:9], x[:, 9:12], x[:, 12:15]

    def real(value):                                     # a parameter as the kernel holds it
        return np.float64(info.real_np(value))

    bk, sh = soil.bekker, soil.shear
    phi = math.radians(sh.friction_angle_deg)
    k = real(ref.bekker_modulus(bk.k_c, bk.k_phi, spec.width_m))
    d, z_u = -p[:, 2], real(z_mem)
    if law == "penalty":
        sigma = ref.penalty_normal_stress(d, -v[:, 2], real(opts.penalty_stiffness_pa_m),
                                          real(opts.penalty_damping_pa_s_m))
        scale = sigma
    else:
        sigma = ref.bekker_normal_stress(d, z_u, k, real(bk.n), real(bk.k0_pa_m), real(bk.au_pa_m2), rate=-v[:, 2],
                                         v_ref=real(opts.grahn_reference_speed_m_s) if law == "grahn" else None,
                                         a=real(opts.grahn_velocity_exponent))
        scale = np.maximum(sigma, np.where(d < z_u, ref.bekker_pressure(z_u, k, real(bk.n)), 0.0))
        assert ((d > 0) & (d < z_u) & (sigma > 0)).sum() >= 3 and (d >= z_u).sum() >= 3
    area = contact.node_area.to_numpy().astype(np.float64)
    arc = contact.node_arc.to_numpy().astype(np.float64)
    side = contact.node_side.to_numpy().astype(np.float64)
    c, tan_phi = real(sh.cohesion_pa), real(math.tan(phi))
    j = real(dt) * np.column_stack([(v * ec).sum(1), (v * ey).sum(1)])
    tau = ref.janosi_shear_stress(j, sigma, c, tan_phi, real(sh.janosi_kx_m), real(sh.janosi_ky_m))
    doze = ref.bulldozing_lateral_force(d, side, (v * ey).sum(1), np.hypot(v[:, 0], v[:, 1]), arc,
                                        real(soil.layers[0].density_kg_m3 * ref.G), c,
                                        real(ref.passive_earth_coefficient(phi)))
    loaded = sigma > 0
    want = np.where(loaded[:, None], -(sigma * area)[:, None] * er + area[:, None] * (tau[:, :1] * ec + tau[:, 1:] * ey)
                    + doze[:, None] * ey, 0.0)
    assert loaded.sum() > 10 and (~loaded).sum() >= 4 and (doze[loaded] != 0).sum() >= 2
    assert_close(f, want, tol, scale=(scale * area)[:, None], what=f"{law}: node force")
    assert_close(contact.pressure.to_numpy(), sigma, tol, scale=scale, what=f"{law}: node pressure")
    assert_close(contact.tau.to_numpy(), np.where(loaded[:, None], tau, 0.0), tol, scale=scale[:, None],
                 what=f"{law}: node shear stress")
