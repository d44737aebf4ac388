"""Column-grid geometry shared by the kernels: bilinear weights between column centres.

Column (i, j) has its centre at ``origin + (i + 1/2, j + 1/2) * spacing``.  Both the
contact's surface lookup (kernels.contact) and the FFT path's load rasterisation
(kernels.stress_fft) weight the 2 x 2 column centres around a point this way.

This module holds Taichi funcs only; it never imports ``engine``.
"""
import taichi as ti


@ti.func
def func_bilinear(x, y, origin_x, origin_y, spacing):
    """(i0, j0, tx, ty): the lower-left of the 2 x 2 column centres around (x, y) and the
    fractions of the way to the next ones; corner (i0 + a, j0 + b) weighs
    func_corner_weight(tx, ty, a, b)."""
    fx = (x - origin_x) / spacing - 0.5
    fy = (y - origin_y) / spacing - 0.5
    i0 = ti.cast(ti.floor(fx), ti.i32)
    j0 = ti.cast(ti.floor(fy), ti.i32)
    return i0, j0, fx - i0, fy - j0


@ti.func
def func_corner_weight(tx, ty, a: ti.template(), b: ti.template()):
    """Bilinear weight of corner (a, b) in {0, 1}^2 (static); the four add up to 1."""
    return (tx if a == 1 else 1.0 - tx) * (ty if b == 1 else 1.0 - ty)
