"""Tire calibration: per-element stiffness from a measured rigid-ground load-deflection curve.

The thesis divides whole-tire element values by the number of masses in contact; that
rule depends on the contact patch it is meant to predict.  Here the whole model is
solved statically on rigid ground at the measured loads and the ``rim`` element scale
(k1, k2, k7, with their dampers) is adjusted until the model's deflections match the
measured ones in the least-squares sense of log deflection.  Deflection varies almost
inversely with that scale, so the fixed-point update s <- s * geomean(d_model / d_meas)
converges in a few static solves.  The ``bending`` scale (k3) sets how linear the
model's curve is (a stiffer ring engages more of the rim springs); it is kept as given.
"""
from __future__ import annotations

from typing import Dict, Sequence

import numpy as np

from .tire import Tire, TireSpec, static_load


def points_from_line(slope_n_m: float, offset_n: float, loads_n: Sequence[float]):
    """Deflections of a measured line F = slope d + offset at the given loads."""
    return [(f - offset_n) / slope_n_m for f in loads_n]


def calibrate_tire(spec: TireSpec, loads_n: Sequence[float], deflections_m: Sequence[float],
                   iterations: int = 8, rtol: float = 1e-3) -> Dict:
    """Fit ``element_scale['rim']``; returns the calibrated spec and the fit record."""
    loads, meas = np.asarray(loads_n, float), np.asarray(deflections_m, float)
    data = spec.model_dump()
    scale = dict(data["element_scale"])
    history = []
    tire = Tire(spec)                 # one set of fields: a new Tire per trial would recompile the kernels
    for _ in range(iterations):
        data["element_scale"] = dict(scale)
        tire.set_spec(_fitted_spec(data, history))
        model = np.array([static_load(tire, f)["deflection_m"] for f in loads])
        ratio = float(np.exp(np.mean(np.log(model / meas))))
        history.append({"rim_scale": scale["rim"], "deflections_m": model.tolist(), "ratio": ratio})
        if abs(ratio - 1.0) < rtol:
            break
        scale["rim"] *= ratio
    data["element_scale"] = dict(scale)
    data["calibration"] = {
        "method": "rim element scale fitted to rigid-ground static deflections (terratire calibrate)",
        "loads_n": loads.tolist(), "measured_deflection_m": meas.tolist(),
        "model_deflection_m": history[-1]["deflections_m"],
        "relative_error": (np.array(history[-1]["deflections_m"]) / meas - 1.0).tolist(),
        "iterations": len(history),
    }
    return {"spec": _fitted_spec(data, history), "history": history}


def _fitted_spec(data: Dict, history) -> TireSpec:
    """The tire with the fit's element scales; a fit driven out of the plausible range (by
    points no tire of this build can reach) is a one-line ConfigError, not a traceback."""
    from pydantic import ValidationError

    from .config import ConfigError, _format_validation

    try:
        return TireSpec.model_validate(data)
    except ValidationError as exc:
        tried = ", ".join(f"{h['rim_scale']:.4g}" for h in history) or "none"
        raise ConfigError(_format_validation(exc, data.get("name", "<tire>")) + f" (the fit of the rim scale "
                          f"left its range after trying {tried}: the measured points are beyond what this tire's "
                          f"elements can reach; check their units, N and m)") from None


def write_tire_file(path, spec: TireSpec, source=None) -> None:
    """Write a calibrated tire file atomically, with a header saying where it came from."""
    import datetime as _dt
    from pathlib import Path

    import yaml

    from .outputs import _atomic_bytes, _jsonable

    cal = spec.calibration or {}
    head = [f"# {spec.name}: calibrated by `terratire calibrate` on {_dt.date.today().isoformat()}"
            + (f" from {source}" if source else ""),
            "# Units: SI (m, kg, N/m).  element_scale was fitted to these rigid-ground points:"]
    for f, m, d in zip(cal.get("loads_n", []), cal.get("measured_deflection_m", []),
                       cal.get("model_deflection_m", [])):
        head.append(f"#   {f:.1f} N: measured {m * 1e3:.2f} mm, model {d * 1e3:.2f} mm")
    body = yaml.safe_dump(_jsonable(spec.model_dump(exclude_none=True)), sort_keys=False)   # no bending: null
    _atomic_bytes(Path(path), ("\n".join(head) + "\n" + body).encode())
