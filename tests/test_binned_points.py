"""The fast update's column-binned sub-point lists (kernels.subsoil_stress.BinnedSubPoints).

The counting sort against NumPy (every point once, in column order, each column's run
where bin_start says), and the binned sum against a float64 NumPy statement of the
Froehlich-Cerruti sum over every point: equal to the points it keeps, and short of the
full sum by no more than the points beyond its reach (bin_reach_depths) carry.
"""
import math

import numpy as np
import pytest
import taichi as ti

from terratire.kernels import subsoil_stress as ks

NX, NY, DX = 24, 16, 0.02
ORIGIN = (-0.24, -0.16)


def froehlich_np(x, y, z, nu, pts, forces):
    """sigma_z (Pa, compression negative as the kernels) at (x, y, z) of point loads (N;
    force (fx, fy, fz), fz < 0 pressing), float64: -nu/(2 pi) z^nu fz / R^(nu + 2) plus the
    Cerruti part nu (nu - 2)/(2 pi) z^(nu - 1) (f . d) / R^(nu + 2) (func_sum_loads)."""
    dx, dy = x - pts[:, 0], y - pts[:, 1]
    r2 = dx * dx + dy * dy + z * z
    p = (z * z / r2) ** (nu / 2.0) / r2
    sv = np.sum(p * forces[:, 2])
    sh = np.sum(p * (forces[:, 0] * dx + forces[:, 1] * dy))
    return -nu / (2 * math.pi) * sv + nu * (nu - 2.0) / (2 * math.pi) * sh / z


def make_points(rng, n):
    pts = np.column_stack([rng.uniform(-0.15, 0.12, n), rng.uniform(-0.1, 0.09, n)])
    forces = np.column_stack([rng.uniform(-5, 5, n), rng.uniform(-5, 5, n), rng.uniform(-60, -10, n)])
    return pts, forces


@pytest.mark.parametrize("nu", [4.0, 6.0])
def test_binned_points_sort_by_column_and_sum_the_near_columns(ti64, nu):
    rng = np.random.default_rng(7)
    n = 700
    pts, forces = make_points(rng, n)
    depth = 0.0125
    width = ks.bin_half_width(depth, DX, nu)
    # 3 depths at nu 6 (37.5 mm: the own column and 2 a side), 5.5 at nu 4 (69 mm: 3 a side)
    assert width == {6.0: 2, 4.0: 3}[nu]
    sub = ks.BinnedSubPoints(n, 1, 1, (NX, NY), width)
    sub.xy.from_numpy(pts)
    sub.force.from_numpy(forces)
    sub.count[None] = n
    q = int(round(2 * nu))             # t^(nu / 2) as quarter powers (func_pow_t)
    cols = [(i, j) for i in range(4, 20) for j in range(3, 13)]
    at = ti.Vector.field(2, ti.i32, len(cols))
    at.from_numpy(np.array(cols, dtype=np.int32))
    out = ti.field(ti.f64, len(cols))
    n_cols = len(cols)

    @ti.kernel
    def bin_and_sum(nu_v: ti.f64, z: ti.f64):
        ti.loop_config(serialize=True)
        for _ in range(1):
            ks.func_bin_points(ORIGIN[0], ORIGIN[1], DX, sub)
        for m in range(n_cols):
            c = at[m]
            x = ORIGIN[0] + (c[0] + 0.5) * DX
            y = ORIGIN[1] + (c[1] + 0.5) * DX
            out[m] = ks.func_sum_binned(x, y, z, nu_v, q, sub, c[0], c[1])

    bin_and_sum(nu, depth)
    ci = np.clip(np.floor((pts[:, 0] - ORIGIN[0]) / DX).astype(int), 0, NX - 1)
    cj = np.clip(np.floor((pts[:, 1] - ORIGIN[1]) / DX).astype(int), 0, NY - 1)
    key = ci * NY + cj
    order = np.argsort(key, kind="stable")
    np.testing.assert_array_equal(sub.sorted_xy.to_numpy()[:n], pts[order])      # column order, stable
    np.testing.assert_array_equal(sub.sorted_force.to_numpy()[:n], forces[order])
    start = sub.bin_start.to_numpy()
    assert (sub.rows[0], sub.rows[1]) == (ci.min(), ci.max())
    for i in range(ci.min(), ci.max() + 1):
        for j in range(NY):
            assert start[i, j] == np.count_nonzero(key < i * NY + j)
        assert start[i, NY] == np.count_nonzero(key < (i + 1) * NY)
    got = out.to_numpy()
    fulls, bounds = [], []
    for m, (i, j) in enumerate(cols):
        x, y = ORIGIN[0] + (i + 0.5) * DX, ORIGIN[1] + (j + 0.5) * DX
        near = (np.abs(ci - i) <= width) & (np.abs(cj - j) <= width)
        want = froehlich_np(x, y, depth, nu, pts[near], forces[near])
        assert got[m] == pytest.approx(want, rel=1e-9, abs=1e-9 * abs(want) + 1e-12)
        full = froehlich_np(x, y, depth, nu, pts, forces)
        # every point left out lies beyond (2 + 1/2) columns = 4 depths from the cell
        far = ~near
        assert np.all(np.hypot(x - pts[far, 0], y - pts[far, 1]) >= (width + 0.5) * DX - 1e-12)
        # and what they add is bounded point by point (the triangle inequality on both parts)
        big_r = np.sqrt((x - pts[far, 0]) ** 2 + (y - pts[far, 1]) ** 2 + depth ** 2)
        bound = np.sum(nu / (2 * math.pi) * np.abs(forces[far, 2]) * depth ** nu / big_r ** (nu + 2)
                       + nu * (nu - 2.0) / (2 * math.pi) * np.hypot(forces[far, 0], forces[far, 1])
                       * depth ** (nu - 1) / big_r ** (nu + 1))
        assert abs(full - got[m]) <= bound + 1e-9 * abs(full)
        fulls.append(full)
        bounds.append(bound)
    # against the field's largest value, the fast update's contract's measure (2 %): beyond
    # the reach the points of a uniform load carry kernels.subsoil_stress.BIN_TOLERANCE (1e-3)
    # of its stress; this bound is of their absolute values, and the points are random
    assert max(bounds) <= 3 * ks.BIN_TOLERANCE * max(abs(f) for f in fulls)


def test_an_empty_binned_list_sums_to_zero(ti64):
    sub = ks.BinnedSubPoints(4, 1, 1, (NX, NY), 2)
    sub.count[None] = 0
    out = ti.field(ti.f64, ())

    @ti.kernel
    def run():
        ti.loop_config(serialize=True)
        for _ in range(1):
            ks.func_bin_points(ORIGIN[0], ORIGIN[1], DX, sub)
            out[None] = ks.func_sum_binned(0.0, 0.0, 0.01, 4.0, 4, sub, 12, 8)

    run()
    assert out[None] == 0.0


@pytest.mark.parametrize("nu", [2.0, 3.0, 4.0, 6.0])
def test_the_reach_leaves_out_the_tolerance_of_a_uniform_load_and_wide_reaches_are_not_binned(ti32, nu):
    """Beyond f depths a uniform load's points carry (1 + f^2)^(-nu / 2) of a cell's stress:
    the reach puts that at BIN_TOLERANCE for each nu (3 depths at nu 6, 31.6 at nu 2), and a
    band's list is binned only where its cells' points span at most FAST_BIN_MAX_COLUMNS
    columns (the main job's top cell, 12.5 mm deep on 20 mm columns)."""
    from terratire.engine import terrain as tt

    f = ks.bin_reach_depths(nu)
    assert (1.0 + f * f) ** (-nu / 2.0) == pytest.approx(ks.BIN_TOLERANCE, rel=1e-12)
    group = (nu, int(2 * nu), 1.0, 1, 0, 1, 3, 10)       # cell 0 of 25 mm cells, 3 x 10 points a load
    lists, used = tt.sub_point_lists([group], 8, ((NX, NY, 20), DX, 0.025))
    width = ks.bin_half_width(0.0125, DX, nu)
    assert used == (True,)
    assert isinstance(lists[0], ks.BinnedSubPoints) == (2 * width + 1 <= tt.FAST_BIN_MAX_COLUMNS)
    assert isinstance(lists[0], ks.BinnedSubPoints) == (nu >= 4.0)


def test_a_second_binning_reads_none_of_the_firsts_rows_and_points_off_the_grid_go_to_its_edge(ti64):
    rng = np.random.default_rng(3)
    sub = ks.BinnedSubPoints(400, 1, 1, (NX, NY), 1)
    wide, f_wide = make_points(rng, 400)
    narrow = np.column_stack([rng.uniform(-0.05, -0.01, 60), rng.uniform(-0.3, 0.3, 60)])   # rows 9-11, y off the grid
    f_narrow = make_points(rng, 60)[1]
    out = ti.field(ti.f64, (NX, NY))

    @ti.kernel
    def bin_and_sum(z: ti.f64):
        ti.loop_config(serialize=True)
        for _ in range(1):
            ks.func_bin_points(ORIGIN[0], ORIGIN[1], DX, sub)
        for i, j in out:
            x = ORIGIN[0] + (i + 0.5) * DX
            y = ORIGIN[1] + (j + 0.5) * DX
            out[i, j] = ks.func_sum_binned(x, y, z, 6.0, 12, sub, i, j)

    for pts, forces in ((wide, f_wide), (narrow, f_narrow)):
        sub.xy.from_numpy(np.vstack([pts, np.zeros((400 - len(pts), 2))]))
        sub.force.from_numpy(np.vstack([forces, np.zeros((400 - len(pts), 3))]))
        sub.count[None] = len(pts)
        bin_and_sum(0.01)
    ci = np.clip(np.floor((narrow[:, 0] - ORIGIN[0]) / DX).astype(int), 0, NX - 1)
    cj = np.clip(np.floor((narrow[:, 1] - ORIGIN[1]) / DX).astype(int), 0, NY - 1)
    assert (sub.rows[0], sub.rows[1]) == (ci.min(), ci.max()) and ci.max() - ci.min() <= 3
    assert set(cj[np.abs(narrow[:, 1]) > 0.16]) <= {0, NY - 1}              # off the grid: its edge columns
    got = out.to_numpy()
    for i in range(NX):
        for j in range(NY):
            near = (np.abs(ci - i) <= 1) & (np.abs(cj - j) <= 1)
            x, y = ORIGIN[0] + (i + 0.5) * DX, ORIGIN[1] + (j + 0.5) * DX
            want = froehlich_np(x, y, 0.01, 6.0, narrow[near], f_narrow[near])
            assert got[i, j] == pytest.approx(want, rel=1e-9, abs=1e-9), (i, j)
    assert np.count_nonzero(got) > 0 and np.all(got[:ci.min() - 1] == 0.0)  # the first binning's rows: not read
