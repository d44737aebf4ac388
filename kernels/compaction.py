"""Visco-elastic-plastic bulk density, cell heights, surface, energy and power per cell.

Two density laws, chosen per layer (``law_in[k]``: LAW_LARSON, LAW_OSULLIVAN_ROBERTSON);
the state (rho, the plastic density rho_p, the yield-stress cache), the rate, heights and
energy are shared.  The Larson law (MODEL.md section 5), per cell, with sigma the
compressive vertical stress (tensile totals are clipped to zero before the law):

* Virgin compression line  rho_vcl(sigma) = rho_kS + C log10(sigma / sigma_k), with
  rho_kS = rho_k + S_T (S_1 - S_k) the reference density at the cell's saturation.
* Elastic (recompression) part  e(sigma) = C_s log10(1 + sigma / sigma_s): a stiff,
  recoverable line, finite at zero stress.  sigma_s is a small regularising stress.
* The cell's memory is its *plastic density* rho_p, the density it returns to when
  fully unloaded; it starts at the initial density rho_0 and never decreases.
* Equilibrium: rho = rho_p + e(sigma).  The plastic target is
  max(rho_p, rho_vcl(sigma) - e(sigma)): it rises only when the state would lie
  beyond the virgin line, so loading past the largest earlier stress follows the
  virgin line, unloading and reloading below it follow the recompression line and
  reloading to the earlier maximum returns to the same density.
* Rate: the elastic part is instantaneous; the plastic part relaxes to its target
  with time constant tau in the exact incremental form
  rho_p <- target - (target - rho_p) exp(-dt / tau)  (tau = 0: instantaneous).
  The seed's absolute-time (1 - exp(-t/tau)) form breaks when the stress changes
  during contact; this one is exact however the time is split.
* The equivalent precompression stress of the MODEL, sigma_pc, is where the virgin
  line meets rho_0; with the elastic part the first yield is where rho_0 + e(sigma)
  meets the virgin line, slightly above sigma_pc (see engine.terrain.first_yield_stress).

The O'Sullivan & Robertson (1996) law (MODEL section 5b; tests/test_osullivan.py), driven by
the mean normal stress p = sigma (1 + 2 K) / 3 (K the layer's horizontal-to-vertical ratio),
with L = ln(max(p, 1 kPa) / 1 kPa) (the published lines are in ln p, p in kPa, and
undefined below 1 kPa: they are flat there, so an unloaded cell has rho = rho_p):

* Specific volume v = rho_s / rho.  Under stress the cell lies on its recompression line
  v = v_u - kappa L, v_u = rho_s / rho_p its unloaded specific volume.
* First loading from the initial v_i follows the minimum of the recompression line
  v_i - kappa L, the transitional line of slope kappa2 from the yield point (L_y, where
  the recompression line meets the yield line N - lambda m - lambda L) and the VCL
  N - lambda L; its unloaded counterpart (v + kappa L, the rebound of MODEL 5b) is
  min(v_i, v_y + kappa2 L_y - (kappa2 - kappa) L, N - (lambda - kappa) L).
* The plastic target is max(rho_p, rho_s / that unloaded volume): the memory is rho_p,
  equivalently the largest p seen beyond first yield (the yield cache holds it as a vertical
  stress), so reloading below it is elastic and beyond it the first-loading line takes over
  again.  The rate is the Larson law's (tau = 0: at once, the published law).
* Plastic height change dh_p = m (1 / rho_p,old - 1 / rho_p,new) (= m dv_u / rho_s); the
  elastic rest, m kappa dL / rho_s, depends on p alone, so a load-unload cycle over the same
  stresses returns its recoverable work exactly: its work is the plastic work.

Consequences that the tests check: rho >= rho_0 always; mass per column
sum(rho h) is conserved exactly because h = m / rho with m = rho_0 h_0 fixed.

Energy (MODEL section 6): the work of the vertical stress on the cell over the
update, by the trapezoid rule dE = (sigma_old + sigma_new)/2 * A * (h_old - h_new).
The plastic part uses the plastic height change
dh_p = m (rho_p,new - rho_p,old) / (rho_old rho_new), which with the elastic part adds
up exactly to the total dh; recoverable = total - plastic.  Power = dE / dt.
The elastic strain of a density step is taken at the current density, which is higher
on unloading than it was on loading, so a full load-unload cycle leaves a residual
"recoverable" energy of a few per cent of the elastic work (2.3 % in the tests).
"""
import taichi as ti

from . import subsoil_stress as ss

LOG10_E = 0.4342944819032518
LAW_LARSON = 0
LAW_OSULLIVAN_ROBERTSON = 1


@ti.func
def func_log10(x):
    return ti.log(x) * LOG10_E


@ti.func
def func_elastic(sigma, cs, sigma_s):
    """Recoverable density gain at compressive stress sigma >= 0."""
    return cs * func_log10(1.0 + sigma / sigma_s)


@ti.func
def func_virgin(sigma, rho_ks, c_index, sigma_k):
    """Virgin-line density; very low stress maps far below any real density."""
    return rho_ks + c_index * func_log10(ti.max(sigma, 1e-6 * sigma_k) / sigma_k)


@ti.func
def func_virgin_stress(rho_p, rho_ks, c_index, sigma_k):
    """Stress at which the virgin line reaches density rho_p (inverse of func_virgin)."""
    return sigma_k * ti.exp((rho_p - rho_ks) / c_index / LOG10_E)


@ti.func
def func_osr_log_stress(sigma, p_per_sigma):
    """L = ln(max(p, 1 kPa) / 1 kPa) of the mean normal stress p = p_per_sigma sigma (p_per_sigma
    = (1 + 2 K) / 3 / 1000: sigma in Pa, p in kPa)."""
    return ti.log(ti.max(sigma * p_per_sigma, 1.0))


@ti.func
def func_osr_unloaded_volume(lp, v_i, l_y, n_vcl, lam, kappa, kappa2):
    """Unloaded specific volume v_u after first loading from v_i to L = lp (yield at L = l_y)."""
    v_t = v_i - kappa * l_y + kappa2 * l_y          # transitional line v = v_t - kappa2 L
    return ti.min(ti.min(v_i, v_t - (kappa2 - kappa) * lp), n_vcl - (lam - kappa) * lp)


@ti.func
def func_osr_yield_stress(rho_p, rho_s, v_i, l_y, n_vcl, lam, kappa, kappa2, p_per_sigma):
    """The vertical stress at which a cell of plastic density rho_p meets its first-loading line
    again (inverse of func_osr_unloaded_volume): first yield for rho_p = rho_0."""
    v_u = rho_s / rho_p
    v_t = v_i - kappa * l_y + kappa2 * l_y
    lp = ti.max(l_y, ti.min((v_t - v_u) / (kappa2 - kappa), (n_vcl - v_u) / (lam - kappa)))
    return ti.exp(lp) / p_per_sigma


@ti.func
def func_compact_cell(
    # Model, per layer index k (as func_compact):
    rho_ks_in: ti.template(), c_index_in: ti.template(), cs_index_in: ti.template(),
    sigma_k_in: ti.template(), sigma_s_in: ti.template(), decay_in: ti.template(),
    with_osr: ti.template(), law_in: ti.template(), rho_s_in: ti.template(), v_i_in: ti.template(),
    l_y_in: ti.template(), n_vcl_in: ti.template(), lambda_in: ti.template(), kappa_in: ti.template(),
    kappa2_in: ti.template(), p_per_sigma_in: ti.template(),
    # Grid, the cell and the rate:
    cell_area: float, i, j, k, inv_dt,
    # Cell state in:
    sigma_in: ti.template(), mass_in: ti.template(),
    # Cell state in/out:
    rho_io: ti.template(), rho_p_io: ti.template(), yield_io: ti.template(), sigma_prev_io: ti.template(),
    sigma_peak_io: ti.template(), energy_io: ti.template(), energy_plastic_io: ti.template(),
    # Out:
    power_out: ti.template(),
):
    """The density law of one cell over one update under ``sigma_in[i, j, k]`` (module
    docstring): returns (work of the update, its plastic part, J; the cell's new height, m).
    ``decay_in[k]`` is exp(-dt / tau) of the update's dt, ``inv_dt`` = 1 / dt."""
    s_new = ti.max(sigma_in[i, j, k], 0.0)
    s_old = sigma_prev_io[i, j, k]
    m = mass_in[i, j, k]
    rho_old = rho_io[i, j, k]
    de = 0.0
    de_p = 0.0
    h = m / rho_old
    if s_new == 0.0 and s_old == 0.0:
        # quiet cell (e.g. shallow, beyond its depth's reach): rho = rho_p, nothing
        # changes but its depth below the compressing cells above
        power_out[i, j, k] = 0.0
    else:
        rp_old = rho_p_io[i, j, k]
        osr = False
        if ti.static(with_osr):
            osr = law_in[k] == LAW_OSULLIVAN_ROBERTSON
        el = 0.0
        lp = 0.0
        if osr:
            lp = func_osr_log_stress(s_new, p_per_sigma_in[k])
        else:
            el = func_elastic(s_new, cs_index_in[k], sigma_s_in[k])
        # below the stress at which the loading line reaches rho_p (the yield cache) the
        # target is rho_p (the elastic part only lowers it): no logarithm needed
        target = rp_old
        if s_new > yield_io[i, j, k]:
            if osr:
                target = ti.max(rp_old, rho_s_in[k] / func_osr_unloaded_volume(
                    lp, v_i_in[k], l_y_in[k], n_vcl_in[k], lambda_in[k], kappa_in[k], kappa2_in[k]))
            else:
                target = ti.max(rp_old, func_virgin(s_new, rho_ks_in[k], c_index_in[k], sigma_k_in[k]) - el)
        decay = decay_in[k]                  # exp(-dt / tau) of the layer, 0 for tau = 0
        rp_new = target - (target - rp_old) * decay
        if rp_new != rp_old:
            if osr:
                yield_io[i, j, k] = func_osr_yield_stress(rp_new, rho_s_in[k], v_i_in[k], l_y_in[k], n_vcl_in[k],
                                                          lambda_in[k], kappa_in[k], kappa2_in[k],
                                                          p_per_sigma_in[k])
            else:
                yield_io[i, j, k] = func_virgin_stress(rp_new, rho_ks_in[k], c_index_in[k], sigma_k_in[k])
        rho_new = rp_new + el
        dh_p = m * (rp_new - rp_old) / (rho_old * rho_new)
        if osr:                              # on the recompression line; plastic part of dh in v
            rho_new = rho_s_in[k] / (rho_s_in[k] / rp_new - kappa_in[k] * lp)
            dh_p = m * (1.0 / rp_old - 1.0 / rp_new)
        dh = m / rho_old - m / rho_new                      # compression positive
        s_avg = 0.5 * (s_old + s_new)
        de = s_avg * cell_area * dh
        rho_io[i, j, k] = rho_new
        sigma_prev_io[i, j, k] = s_new
        if s_new > sigma_peak_io[i, j, k]:
            sigma_peak_io[i, j, k] = s_new
        de_p = s_avg * cell_area * dh_p
        # a load and a store, not +=: a cell has one writer (its column's iteration), and in a
        # parallel task Taichi makes += on a field an atomic add (kernels/soil_flow.py says more)
        energy_io[i, j, k] = energy_io[i, j, k] + de
        if rp_new != rp_old:              # plastic state moved (else nothing to store)
            rho_p_io[i, j, k] = rp_new
            energy_plastic_io[i, j, k] = energy_plastic_io[i, j, k] + de_p
        power_out[i, j, k] = de * inv_dt
        h = m / rho_new
    return de, de_p, h


@ti.func
def func_compact(
    # Model, per layer index k:
    rho_ks_in: ti.template(), c_index_in: ti.template(), cs_index_in: ti.template(),
    sigma_k_in: ti.template(), sigma_s_in: ti.template(), decay_in: ti.template(),
    # Model, O'Sullivan-Robertson layers (with_osr: compiled in only when a layer has the law):
    with_osr: ti.template(), law_in: ti.template(), rho_s_in: ti.template(), v_i_in: ti.template(),
    l_y_in: ti.template(), n_vcl_in: ti.template(), lambda_in: ti.template(), kappa_in: ti.template(),
    kappa2_in: ti.template(), p_per_sigma_in: ti.template(),
    # Grid:
    cell_area: float, base_z: float, dt: float,
    # Cell state in (offset_in: the column's surface above its cells, berm - displaced soil, m):
    sigma_in: ti.template(), mass_in: ti.template(), region_in: ti.template(), offset_in: ti.template(),
    # Cell state in/out:
    rho_io: ti.template(), rho_p_io: ti.template(), yield_io: ti.template(), sigma_prev_io: ti.template(),
    sigma_peak_io: ti.template(), energy_io: ti.template(), energy_plastic_io: ti.template(),
    # Out:
    power_out: ti.template(), depth_out: ti.template(), surface_out: ti.template(),
    surface_change_out: ti.template(), totals_out: ti.template(),
):
    """Advance the cells by dt under ``sigma_in`` and rebuild heights, depths, surface.

    Only the columns of the union of ``region_in[0..2]`` (the loads' reach now and at the
    two updates before, see kernels.subsoil_stress.func_box_region) are visited:
    every other column has had zero stress for two updates and nothing left to change.

    ``surface_change_out[i, j]`` is the column's surface rise over this update (0 for the
    columns not visited), which the wheel diagnostics turn into the loads' surface work.
    ``totals_out[None]`` holds (energy of this update, energy total, plastic total,
    power total) over the grid; the totals are running sums of the updates' increments
    (so that untouched columns can be skipped; reset them with the fields).
    """
    nz = rho_io.shape[2]
    inv_dt = 1.0 / dt
    before = totals_out[None]
    totals_out[None] = ti.Vector([0.0, before[1], before[2], 0.0])
    u = ss.func_union(ss.func_union(region_in[0], region_in[1]), region_in[2])
    for i, j in ti.ndrange((u[0], u[1]), (u[2], u[3])):
        # a column with no stress now and none at the last update has nothing to do: its
        # density sits on the (relaxed) elastic line at zero stress, rho = rho_p
        active = False
        for k in range(nz):
            if sigma_in[i, j, k] > 0.0 or sigma_prev_io[i, j, k] > 0.0:
                active = True
        if not active:
            for k in range(nz):
                power_out[i, j, k] = 0.0
            surface_change_out[i, j] = 0.0
            continue
        col_height = 0.0
        step_e = 0.0
        step_p = 0.0
        for k in range(nz):
            de, de_p, h = func_compact_cell(
                rho_ks_in, c_index_in, cs_index_in, sigma_k_in, sigma_s_in, decay_in, with_osr, law_in, rho_s_in,
                v_i_in, l_y_in, n_vcl_in, lambda_in, kappa_in, kappa2_in, p_per_sigma_in, cell_area, i, j, k,
                inv_dt, sigma_in, mass_in, rho_io, rho_p_io, yield_io, sigma_prev_io, sigma_peak_io, energy_io,
                energy_plastic_io, power_out)
            step_e += de
            step_p += de_p
            depth_out[i, j, k] = col_height + 0.5 * h            # from the top, fixed below
            col_height += h
        surface_change_out[i, j] = base_z + col_height + offset_in[i, j] - surface_out[i, j]
        surface_out[i, j] = base_z + col_height + offset_in[i, j]
        totals_out[None] += ti.Vector([step_e, step_e, step_p, step_e * inv_dt])


@ti.func
def func_compact_band_column(
    # Model, per layer index k (as func_compact):
    rho_ks_in: ti.template(), c_index_in: ti.template(), cs_index_in: ti.template(),
    sigma_k_in: ti.template(), sigma_s_in: ti.template(), decay_in: ti.template(),
    with_osr: ti.template(), law_in: ti.template(), rho_s_in: ti.template(), v_i_in: ti.template(),
    l_y_in: ti.template(), n_vcl_in: ti.template(), lambda_in: ti.template(), kappa_in: ti.template(),
    kappa2_in: ti.template(), p_per_sigma_in: ti.template(),
    # The band (static): its cells [k_begin, k_end), its index, its coarse node spacing c (1: none)
    # and the coarse nodes' levels (kernels.subsoil_stress.func_stress_coarse_node):
    k_begin: ti.template(), k_end: ti.template(), band: ti.template(), c: ti.template(), z_first: ti.template(),
    h_level: ti.template(), n_levels: ti.template(),
    # Grid:
    cell_area: float, origin_x: float, origin_y: float, spacing: float, cutoff_in: ti.template(),
    # The band's state, as values (dt: its update interval, s; su: the columns whose stress is
    # interpolated from coarse_in; bb: its loads' box):
    dt, su, bb, coarse_in: ti.template(), mass_in: ti.template(),
    # Cell state in/out, and out:
    sigma_io: ti.template(), rho_io: ti.template(), rho_p_io: ti.template(), yield_io: ti.template(),
    sigma_prev_io: ti.template(), sigma_peak_io: ti.template(), energy_io: ti.template(),
    energy_plastic_io: ti.template(), band_height_io: ti.template(),
    power_out: ti.template(), depth_out: ti.template(),
    # The column:
    i, j,
):
    """func_compact for the cells of one depth band of one column (i, j) (the fast update,
    kernels.terrain_update), over the band's own interval ``dt``.

    The column's height is the sum of its bands' heights (``band_height_io[i, j, b]``, the
    cells of band b): a band's depths start below the current heights of the bands above
    it, and its own height is stored for the surface (func_surface_from_bands).  With
    ``c > 1`` the band's stress is first interpolated from its coarse nodes
    (kernels.subsoil_stress.func_interpolate) where the column lies in ``su``, a cell
    beyond its own reach (``cutoff_in[k]`` x depth from the box) set to zero, as the
    direct sums do.  Returns the band's work on the column over its interval (J: total,
    plastic) and its power (W), which the caller sums (kernels.terrain_update.func_fast_band_sums).

    Why returned, not added to the totals here: in a parallel task an add to a 0-d field is
    an atomic compare-and-swap loop, one per active column and band, all on one cache line
    that the other threads' tasks (and the tire's 0-d state, which taichi lays out beside
    it) also use: the line moved between the cores for every column."""
    inv_dt = 1.0 / dt
    if ti.static(c > 1):
        if su[0] <= i < su[1] and su[2] <= j < su[3]:
            x = origin_x + (i + 0.5) * spacing
            y = origin_y + (j + 0.5) * spacing
            ox = ti.max(0.0, ti.max(bb[0] - x, x - bb[1]))
            oy = ti.max(0.0, ti.max(bb[2] - y, y - bb[3]))
            off2 = ox * ox + oy * oy
            for k in range(k_begin, k_end):
                d = depth_out[i, j, k]
                s = ss.func_interpolate(i, j, d, c, z_first, h_level, n_levels, coarse_in)
                sigma_io[i, j, k] = s if off2 <= (cutoff_in[k] * d) ** 2 else 0.0
    active = False
    for k in range(k_begin, k_end):
        if sigma_io[i, j, k] > 0.0 or sigma_prev_io[i, j, k] > 0.0:
            active = True
    work = ti.Vector([0.0, 0.0, 0.0])
    if active:
        top = 0.0
        for b in ti.static(range(band)):
            top += band_height_io[i, j, b]
        col = 0.0
        step_e = 0.0
        step_p = 0.0
        for k in range(k_begin, k_end):
            de, de_p, h = func_compact_cell(
                rho_ks_in, c_index_in, cs_index_in, sigma_k_in, sigma_s_in, decay_in, with_osr, law_in,
                rho_s_in, v_i_in, l_y_in, n_vcl_in, lambda_in, kappa_in, kappa2_in, p_per_sigma_in, cell_area,
                i, j, k, inv_dt, sigma_io, mass_in, rho_io, rho_p_io, yield_io, sigma_prev_io, sigma_peak_io,
                energy_io, energy_plastic_io, power_out)
            step_e += de
            step_p += de_p
            depth_out[i, j, k] = top + col + 0.5 * h
            col += h
        band_height_io[i, j, band] = col
        work = ti.Vector([step_e, step_p, step_e * inv_dt])
    else:
        for k in range(k_begin, k_end):
            power_out[i, j, k] = 0.0
    return work


@ti.func
def func_surface_from_bands(base_z: float, bands_region_in: ti.template(), flow_region_in: ti.template(),
                            band_height_in: ti.template(), offset_in: ti.template(), surface_io: ti.template(),
                            surface_change_out: ti.template()):
    """The fast update's surface: base + the column's band heights + ``offset_in``, and its
    rise over this update, on the columns of ``bands_region_in[1]`` (every column a band
    visited now or at the update before) and of ``flow_region_in[0..1]`` (where the one-soil
    displacement adds its change next, and where it added it at the update before)."""
    u = ss.func_union(ss.func_union(flow_region_in[0], flow_region_in[1]), bands_region_in[1])
    for i, j in ti.ndrange((u[0], u[1]), (u[2], u[3])):
        func_surface_column(base_z, band_height_in, offset_in, surface_io, surface_change_out, i, j)


@ti.func
def func_surface_column(base_z: float, band_height_in: ti.template(), offset_in: ti.template(),
                        surface_io: ti.template(), surface_change_out: ti.template(), i, j):
    """func_surface_from_bands on one column (i, j)."""
    col = 0.0
    for b in ti.static(range(band_height_in.shape[2])):
        col += band_height_in[i, j, b]
    new = base_z + col + offset_in[i, j]
    surface_change_out[i, j] = new - surface_io[i, j]
    surface_io[i, j] = new


@ti.kernel
def kernel_band_heights(mass_in: ti.template(), rho_in: ti.template(), band_of_k: ti.template(),
                        band_height_out: ti.template()):
    """Each column's height per depth band (the fast update) from the current densities."""
    nz = ti.static(rho_in.shape[2])
    for i, j in ti.ndrange(rho_in.shape[0], rho_in.shape[1]):
        for b in range(band_height_out.shape[2]):
            band_height_out[i, j, b] = 0.0
        for k in range(nz):
            band_height_out[i, j, band_of_k[k]] += mass_in[i, j, k] / rho_in[i, j, k]


@ti.kernel
def kernel_update_yield(rho_ks_in: ti.template(), c_index_in: ti.template(), sigma_k_in: ti.template(),
                        with_osr: ti.template(), law_in: ti.template(), rho_s_in: ti.template(),
                        v_i_in: ti.template(), l_y_in: ti.template(), n_vcl_in: ti.template(),
                        lambda_in: ti.template(), kappa_in: ti.template(), kappa2_in: ti.template(),
                        p_per_sigma_in: ti.template(), rho_p_in: ti.template(), yield_out: ti.template()):
    """The yield cache of every cell: the vertical stress at which its law's loading line
    reaches its plastic density (func_compact keeps it up to date for the cells it changes)."""
    for i, j, k in rho_p_in:
        osr = False
        if ti.static(with_osr):
            osr = law_in[k] == LAW_OSULLIVAN_ROBERTSON
        if osr:
            yield_out[i, j, k] = func_osr_yield_stress(rho_p_in[i, j, k], rho_s_in[k], v_i_in[k], l_y_in[k],
                                                       n_vcl_in[k], lambda_in[k], kappa_in[k], kappa2_in[k],
                                                       p_per_sigma_in[k])
        else:
            yield_out[i, j, k] = func_virgin_stress(rho_p_in[i, j, k], rho_ks_in[k], c_index_in[k], sigma_k_in[k])


@ti.kernel
def kernel_reset_depths(mass_in: ti.template(), rho_in: ti.template(), offset_in: ti.template(),
                        depth_out: ti.template(), surface_out: ti.template(), base_z: float):
    """Depths of cell centres and column surfaces from the current densities (and the soil
    moved onto or off each column, ``offset_in``, m)."""
    nz = rho_in.shape[2]
    for i, j in surface_out:
        col = 0.0
        for k in range(nz):
            h = mass_in[i, j, k] / rho_in[i, j, k]
            depth_out[i, j, k] = col + 0.5 * h
            col += h
        surface_out[i, j] = base_z + col + offset_in[i, j]
