"""Small kernels that scale load patterns and record diagnostics on the device.

Diagnostics are written into a device-side buffer (rows x columns) and copied to the
host in chunks by ``engine.outputs.Recorder``, never per step.
"""
import taichi as ti


@ti.kernel
def kernel_scale_loads(unit_force_in: ti.template(), scale: float, count: ti.i32, force_out: ti.template()):
    """force_out[k] = scale * unit_force_in[k] for the first ``count`` loads."""
    for k in range(count):
        force_out[k] = scale * unit_force_in[k]


@ti.kernel
def kernel_record_plate(
    # Record:
    row: ti.i32, t: float, pressure: float, force: float,
    # Terrain in:
    mask_in: ti.template(), mask_sum: float, surface_in: ti.template(), totals_in: ti.template(),
    # Out:
    buffer_out: ti.template(),
):
    """Row = (t, pressure, force, mean sinkage under mask, E_step, E, E_plastic, power)."""
    tot = totals_in[None]
    buffer_out[row, 0] = t
    buffer_out[row, 1] = pressure
    buffer_out[row, 2] = force
    buffer_out[row, 3] = 0.0
    for c in range(4):
        buffer_out[row, 4 + c] = tot[c]
    for i, j in surface_in:
        if mask_in[i, j] > 0.0:
            buffer_out[row, 3] += -surface_in[i, j] * mask_in[i, j] / mask_sum
