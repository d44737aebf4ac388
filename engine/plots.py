"""Matplotlib figures: curves, energy bars, vertical sections and plan-view maps.

Every figure has units on its axes, a colour bar where colour carries a value and a
title that says what and when.  The Agg backend is used so that runs work headless.
Functions take host arrays (from ``fields.npz`` / ``timeseries.csv``), so
``terratire plot RUN_DIR`` can redraw any run without re-running it.
"""
from __future__ import annotations

from pathlib import Path
from typing import Dict, Optional, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _section_axes(fields: Dict[str, np.ndarray], axis: str = "x"):
    """Coordinates of a vertical section through the grid centre (initial cell depths)."""
    ox, oy, base = fields["grid_origin"]
    dx, _, h0 = fields["grid_spacing"]
    nx, ny, nz = fields["density"].shape
    along = (ox + (np.arange(nx) + 0.5) * dx) if axis == "x" else (oy + (np.arange(ny) + 0.5) * dx)
    depth = (np.arange(nz) + 0.5) * h0
    return along, depth


def section(fields: Dict[str, np.ndarray], name: str, axis: str = "x", index: Optional[int] = None) -> np.ndarray:
    """(n_along, nz) slice of a per-cell field through the grid centre (or ``index``)."""
    arr = fields[name]
    if axis == "x":
        j = arr.shape[1] // 2 if index is None else index
        return arr[:, j, :]
    i = arr.shape[0] // 2 if index is None else index
    return arr[i, :, :]


def figure_sections(fields: Dict[str, np.ndarray], title: str, axis: str = "x",
                    names: Sequence[str] = ("density_change", "sigma_z_max", "energy")):
    """Vertical sections (along x or y through the centre) of the named cell fields."""
    labels = {"density_change": ("density change", "kg/m$^3$", "viridis"),
              "sigma_z_max": ("peak vertical stress", "kPa", "magma"),
              "energy": ("deformation energy density", "J/m$^3$", "inferno"),
              "energy_plastic": ("plastic energy density", "J/m$^3$", "inferno")}
    along, depth = _section_axes(fields, axis)
    dx, _, h0 = fields["grid_spacing"]
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.4 * len(names) + 0.6), sharex=True,
                             constrained_layout=True)
    axes = np.atleast_1d(axes)
    for ax, name in zip(axes, names):
        data = section(fields, name, axis)
        label, unit, cmap = labels.get(name, (name, "", "viridis"))
        if name == "sigma_z_max":
            data = data / 1e3
        if name.startswith("energy"):
            data = data / (dx * dx * h0)
        im = ax.pcolormesh(along, depth, data.T, shading="nearest", cmap=cmap)
        ax.invert_yaxis()
        ax.set_ylabel("depth below initial surface [m]")
        ax.set_title(label)
        fig.colorbar(im, ax=ax, label=f"{label} [{unit}]")
    axes[-1].set_xlabel(f"{axis} [m]")
    fig.suptitle(title)
    return fig


def figure_pressure_sinkage(curves: Sequence[Dict], fit: Optional[Dict], title: str):
    """Pressure-sinkage curves with hysteresis and, if given, the fitted Bekker law."""
    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    for c in curves:
        line, = ax.plot(c["sinkage_m"] * 1e3, c["pressure_pa"] / 1e3, lw=1.4, label=c["label"])
        if fit is not None:
            b = c["size_m"]
            z = np.linspace(1e-6, np.max(c["sinkage_m"]), 100)
            p = (fit["k_c"] / b + fit["k_phi"]) * z ** fit["n"]
            ax.plot(z * 1e3, p / 1e3, "--", color=line.get_color(), lw=1.0,
                    label=f"Bekker fit, b = {b * 1e3:.0f} mm")
    ax.set_xlabel("plate sinkage [mm]")
    ax.set_ylabel("plate pressure [kPa]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if fit is not None:
        ax.text(0.02, 0.97, f"fit: n = {fit['n']:.3f}, k_c = {fit['k_c'] / 1e3:.3g} kN/m$^{{n+1}}$, "
                f"k_phi = {fit['k_phi'] / 1e3:.4g} kN/m$^{{n+2}}$", transform=ax.transAxes, va="top", fontsize=8)
    ax.set_title(title)
    return fig


def figure_energy_per_cycle(plates: Sequence[Dict], title: str):
    """Soil deformation energy and plate work per load cycle, per plate."""
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    width = 0.8 / (2 * len(plates))
    for k, pl in enumerate(plates):
        cyc = np.array([c["cycle"] for c in pl["cycles"]]) + 1
        ax.bar(cyc + (2 * k) * width - 0.4 + width / 2, [c["soil_energy_j"] for c in pl["cycles"]], width,
               label=f"soil energy, plate {pl['plate_size_m'] * 1e3:.0f} mm")
        ax.bar(cyc + (2 * k + 1) * width - 0.4 + width / 2, [c["plate_work_j"] for c in pl["cycles"]], width,
               label=f"plate work, plate {pl['plate_size_m'] * 1e3:.0f} mm", alpha=0.6)
    ax.set_xlabel("load cycle")
    ax.set_ylabel("energy per cycle [J]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    ax.set_title(title)
    return fig


def figure_map(fields: Dict[str, np.ndarray], data: np.ndarray, label: str, unit: str, title: str,
               cmap: str = "viridis"):
    """Plan-view map (x, y) of a per-column quantity."""
    ox, oy, _ = fields["grid_origin"]
    dx = fields["grid_spacing"][0]
    nx, ny = data.shape
    x = ox + (np.arange(nx) + 0.5) * dx
    y = oy + (np.arange(ny) + 0.5) * dx
    fig, ax = plt.subplots(figsize=(8, max(3.0, 8 * ny / nx * 0.9)), constrained_layout=True)
    im = ax.pcolormesh(x, y, data.T, shading="nearest", cmap=cmap)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    fig.colorbar(im, ax=ax, label=f"{label} [{unit}]")
    ax.set_title(title)
    return fig


def plot_plate_run(run_dir: Path, summary: Dict, timeseries: np.ndarray, fields: Dict[str, np.ndarray],
                   save) -> None:
    """All plate-test figures of a run; ``save(fig, name)`` writes each."""
    curves = []
    for k, pl in enumerate(summary["plates"]):
        t = timeseries[timeseries[:, 0] == k]
        curves.append({"sinkage_m": t[:, 6], "pressure_pa": t[:, 4], "size_m": pl["plate_size_m"],
                       "label": f"plate {pl['plate_size_m'] * 1e3:.0f} mm"})
    soil = summary.get("soil", "")
    save(figure_pressure_sinkage(curves, summary.get("bekker_fit"),
                                 f"Plate test on {soil}: pressure-sinkage, all cycles"), "pressure_sinkage.png")
    save(figure_energy_per_cycle(summary["plates"], f"Plate test on {soil}: energy per load cycle"),
         "energy_per_cycle.png")
    save(figure_sections(fields, f"Plate {summary['plates'][0]['plate_size_m'] * 1e3:.0f} mm on {soil}: "
                                 "section y = 0 after the last cycle"), "section_x.png")
    drop = -fields["surface_height"] * 1e3
    save(figure_map(fields, drop, "surface drop", "mm", f"Plate imprint on {soil} after the last cycle"),
         "map_surface_drop.png")
    plt.close("all")
