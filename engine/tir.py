"""Adams/Tire property files (``.tir``, PROPERTY_FILE_FORMAT 'SOFT-SOIL') and road files'
``[SOIL_PROPERTIES]`` (seed 001), converted to SI and mapped onto terratire configs.

What maps where:

* ``[DIMENSION] UNLOADED_RADIUS, WIDTH`` -> ``unloaded_radius_m``, ``width_m``;
  ``ASPECT_RATIO`` sets the sidewall height (kept in the tire's ``sources``).
* ``[PARAMETER] VERTICAL_STIFFNESS`` (or the ``[DEFLECTION_LOAD_CURVE]`` when present)
  -> the rigid-ground curve the tire must reproduce: the rim element scale is set by
  the ratio of that stiffness to the template tire's, and the points are stored under
  ``calibration.target`` so that ``terratire calibrate`` can make the fit exact.
* ``[SOIL_PROPERTIES]`` -> ``bekker`` (k_c, k_phi, n, k0 from SOIL_STIFFNESS is not a
  Bekker quantity and is reported) and ``shear`` (c, phi, Kx0, Ky0); the soil's layers
  and compression law come from a base soil (default ``sandy_loam_11``).

Everything not mapped is listed in the returned ``unsupported`` list, never dropped in
silence; bad files raise :class:`engine.config.ConfigError` naming the file and line.

A missing ``[MODEL]`` header is tolerated: the example property file of the Adams/Tire
Soft-Soil documentation (seed 001, shipped verbatim as
``configs/tires/adams_soft_soil_example.tir``) prints ``PROPERTY_FILE_FORMAT`` and
``USE_MODE`` under the ``$---model`` divider without the header, so they would fall into
``[UNITS]``.  Without a ``[MODEL]`` section those two keys are taken from wherever they
stand; where they are absent too, the defaults are :data:`MODEL_DEFAULTS`
(``'SOFT-SOIL'``, the only format read here, and ``USE_MODE = 1``, the flexible tire on
elastic-plastic soil).  The tire's ``sources`` say which happened.  The rest of the file
must be complete: ``[DIMENSION]`` and a stiffness or load curve are still required.
"""
from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Dict, List, Tuple

# yaml_io, not config: config imports this module when a scenario names a .tir
from .yaml_io import CONFIG_ROOT, ConfigError, read_yaml

LENGTH = {"mm": 1e-3, "millimeter": 1e-3, "cm": 1e-2, "m": 1.0, "meter": 1.0, "km": 1e3, "inch": 0.0254,
          "in": 0.0254, "ft": 0.3048, "foot": 0.3048}
FORCE = {"newton": 1.0, "n": 1.0, "kn": 1e3, "kilonewton": 1e3, "lbf": 4.4482216, "pound_force": 4.4482216}
ANGLE = {"degree": math.pi / 180.0, "deg": math.pi / 180.0, "radian": 1.0, "rad": 1.0}
MASS = {"kg": 1.0, "kilogram": 1.0, "gram": 1e-3, "g": 1e-3, "tonne": 1e3, "lbm": 0.45359237}
TIME = {"sec": 1.0, "second": 1.0, "s": 1.0, "millisecond": 1e-3, "ms": 1e-3}
SUPPORTED_FORMATS = ("SOFT-SOIL",)
# keys terratire reads; any other key in a section it reads is reported
READ_KEYS = {
    "UNITS": {"LENGTH", "FORCE", "ANGLE", "MASS", "TIME"},
    "MODEL": {"PROPERTY_FILE_FORMAT", "USE_MODE"},
    "DIMENSION": {"UNLOADED_RADIUS", "WIDTH", "ASPECT_RATIO"},
    "PARAMETER": {"VERTICAL_STIFFNESS", "NOMINAL_TIRE_LOAD"},
    "SOIL_PROPERTIES": {"FRICTION_ANGLE", "COHESION_STRESS", "SOIL_DEFORM_MOD_KX0", "SOIL_DEFORM_MOD_KY0",
                        "PRESSURE_SINKAGE_KC", "PRESSURE_SINKAGE_KFI", "SINKAGE_EXPONENT"},
}
TABLE_SECTIONS = {"SHAPE", "DEFLECTION_LOAD_CURVE"}
# [MODEL] keys when a file has no [MODEL] section (see the module docstring)
MODEL_DEFAULTS = {"PROPERTY_FILE_FORMAT": "SOFT-SOIL", "USE_MODE": 1.0}


def parse_tir(path) -> Dict:
    """Sections of a .tir / road file: ``{name: {"keys": {KEY: (value, line)}, "rows": [...]}}``."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"{p}: file not found (expected an Adams .tir property file)")
    sections: Dict[str, Dict] = {}
    current, name = None, None
    pending_key: Tuple[str, int] = None
    for n, raw in enumerate(p.read_text(errors="replace").splitlines(), start=1):
        line = raw.split("$", 1)[0].split("!", 1)[0].strip()
        if not line or line.startswith("{") or line.startswith("("):
            continue
        m = re.fullmatch(r"\[([A-Z0-9_]+)\]", line)
        if m:
            name = m.group(1)
            current = sections.setdefault(name, {"keys": {}, "rows": [], "line": n})
            pending_key = None
            continue
        if current is None:
            continue
        if line.startswith("="):                       # "KEY" on one line, "= value" on the next
            if pending_key is None:
                raise ConfigError(f"{p}: line {n}: '=' without a key before it")
            current["keys"][pending_key[0]] = (_value(line[1:].strip(), p, n), n)
            pending_key = None
            continue
        if "=" in line:
            key, text = (s.strip() for s in line.split("=", 1))
            current["keys"][key.upper()] = (_value(text, p, n), n)
            continue
        if name in TABLE_SECTIONS:
            try:
                current["rows"].append([float(v) for v in line.split()])
            except ValueError:
                raise ConfigError(f"{p}: line {n}: [{name}]: expected numbers, got {line!r}") from None
        elif re.fullmatch(r"[A-Z_]+", line):
            pending_key = (line.upper(), n)
        # other free text (comment strings) is ignored
    return {"path": p, "sections": sections}


def _imply_model_section(doc: Dict) -> None:
    """Give a file without a ``[MODEL]`` header one: its stray [MODEL] keys, else the defaults.

    ``sections["MODEL"]["implied"]`` records, per key, the line it was read from or
    ``None`` for a default, for :func:`model_notes`.
    """
    model = {"keys": {}, "rows": [], "line": None, "implied": {}}
    for key, default in MODEL_DEFAULTS.items():
        holder = next((sec for sec in doc["sections"].values() if key in sec["keys"]), None)
        if holder is not None:
            model["keys"][key] = holder["keys"].pop(key)
            model["implied"][key] = model["keys"][key][1]
        else:
            model["keys"][key] = (default, None)
            model["implied"][key] = None
    doc["sections"]["MODEL"] = model


def model_notes(doc: Dict) -> List[str]:
    """How the [MODEL] keys of a file without that header were found (empty when it has one)."""
    implied = doc["sections"]["MODEL"].get("implied")
    if not implied:
        return []
    return [f"no [MODEL] section: {key} = {doc['sections']['MODEL']['keys'][key][0]!r} "
            + (f"read from line {line}" if line is not None else "by default")
            for key, line in implied.items()]


def _value(text: str, path: Path, line: int):
    text = text.strip()
    if text.startswith("'") and text.endswith("'") and len(text) >= 2:
        return text[1:-1]
    try:
        return float(text)
    except ValueError:
        raise ConfigError(f"{path}: line {line}: expected a number or a quoted string, got {text!r}") from None


def _get(doc: Dict, section: str, key: str, required: bool = True):
    sec = doc["sections"].get(section)
    if sec is None:
        if required:
            raise ConfigError(f"{doc['path']}: [{section}]: missing section (expected it with {key})")
        return None
    if key not in sec["keys"]:
        if required:
            raise ConfigError(f"{doc['path']}: [{section}] {key}: missing key")
        return None
    return sec["keys"][key][0]


def units(doc: Dict) -> Dict[str, float]:
    """SI factors of the file's [UNITS] (Adams defaults: mm, newton, degree, kg, sec)."""
    out = {}
    for key, table, default in (("LENGTH", LENGTH, "mm"), ("FORCE", FORCE, "newton"), ("ANGLE", ANGLE, "degree"),
                                ("MASS", MASS, "kg"), ("TIME", TIME, "sec")):
        name = str(_get(doc, "UNITS", key, required=False) or default).lower()
        if name not in table:
            sec = doc["sections"]["UNITS"]
            raise ConfigError(f"{doc['path']}: line {sec['keys'][key][1]}: [UNITS] {key}: unknown unit {name!r} "
                              f"(expected one of {', '.join(sorted(table))})")
        out[key] = table[name]
    return out


USED_TABLES = {"DEFLECTION_LOAD_CURVE"}


def unsupported_keys(doc: Dict) -> List[str]:
    out = []
    for name, sec in doc["sections"].items():
        if name in TABLE_SECTIONS and name not in USED_TABLES:
            out.append(f"[{name}] table of {len(sec['rows'])} rows (line {sec['line']}; terratire's tread is flat "
                       "across its width)" if name == "SHAPE" else f"[{name}] table (line {sec['line']})")
        if name == "MDI_HEADER" or name in TABLE_SECTIONS:
            continue
        known = READ_KEYS.get(name)
        for key, (_, line) in sec["keys"].items():
            if known is None or key not in known:
                out.append(f"[{name}] {key} (line {line})")
    return out


# plausible tire sizes and vertical rates in SI: a length outside them usually means the
# values are in another unit than [UNITS] LENGTH says (a 310 m tire is 310 mm in metres)
RADIUS_RANGE_M = (0.02, 3.0)
WIDTH_RANGE_M = (0.005, 3.0)
STIFFNESS_RANGE_N_M = (1e3, 1e9)


def _line(doc: Dict, section: str, key: str):
    return doc["sections"][section]["keys"][key][1]


def _length(doc: Dict, key: str, u: Dict[str, float], bounds: Tuple[float, float]) -> float:
    """[DIMENSION] ``key`` in metres; refused when not plausible for a tire in the file's LENGTH unit,
    naming the unit that would make it plausible."""
    raw = _get(doc, "DIMENSION", key)
    line = _line(doc, "DIMENSION", key)
    unit = str(_get(doc, "UNITS", "LENGTH", required=False) or "mm")
    if not isinstance(raw, float) or not math.isfinite(raw) or raw <= 0.0:
        raise ConfigError(f"{doc['path']}: line {line}: [DIMENSION] {key}: {raw!r} (expected a positive number "
                          f"in LENGTH = '{unit}')")
    value = raw * u["LENGTH"]
    lo, hi = bounds
    if not lo <= value <= hi:
        fits = [name for name in ("mm", "cm", "m", "inch") if lo <= raw * LENGTH[name] <= hi]
        hint = f"; the value fits LENGTH = '{fits[0]}'" if fits else ""
        raise ConfigError(f"{doc['path']}: line {line}: [DIMENSION] {key} = {raw:g} with LENGTH = '{unit}' is "
                          f"{value:.4g} m, not a tire's (expected {lo:g}-{hi:g} m{hint})")
    return value


def tire_from_tir(path, template: str = "michelin_ltx_at2", masses_per_plane: int = 72) -> Tuple[Dict, List[str]]:
    """A terratire tire mapping from a SOFT-SOIL .tir, and the list of keys not used."""
    doc = parse_tir(path)
    if "MODEL" not in doc["sections"]:
        _imply_model_section(doc)
    fmt = _get(doc, "MODEL", "PROPERTY_FILE_FORMAT")
    if str(fmt).upper() not in SUPPORTED_FORMATS:
        line = doc["sections"]["MODEL"]["keys"]["PROPERTY_FILE_FORMAT"][1]
        raise ConfigError(f"{doc['path']}: line {line}: [MODEL] PROPERTY_FILE_FORMAT: {fmt!r} is not supported "
                          f"(expected {' or '.join(repr(f) for f in SUPPORTED_FORMATS)})")
    u = units(doc)
    radius = _length(doc, "UNLOADED_RADIUS", u, RADIUS_RANGE_M)
    width = _length(doc, "WIDTH", u, WIDTH_RANGE_M)
    aspect = _get(doc, "DIMENSION", "ASPECT_RATIO", required=False)
    if aspect is not None and not (isinstance(aspect, float) and 0.05 <= aspect <= 2.0):
        raise ConfigError(f"{doc['path']}: line {_line(doc, 'DIMENSION', 'ASPECT_RATIO')}: [DIMENSION] ASPECT_RATIO: "
                          f"{aspect!r} (expected a number in 0.05-2, the sidewall height over the width)")
    stiffness = _get(doc, "PARAMETER", "VERTICAL_STIFFNESS", required=False)
    k_target = None
    if stiffness is not None:
        k_target = stiffness * u["FORCE"] / u["LENGTH"] if isinstance(stiffness, float) else float("nan")
        lo, hi = STIFFNESS_RANGE_N_M
        if not (math.isfinite(k_target) and lo <= k_target <= hi):
            raise ConfigError(f"{doc['path']}: line {_line(doc, 'PARAMETER', 'VERTICAL_STIFFNESS')}: [PARAMETER] "
                              f"VERTICAL_STIFFNESS: {stiffness!r} gives {k_target:.4g} N/m (expected {lo:g}-{hi:g} "
                              f"N/m in SI, from a positive number in the file's FORCE / LENGTH units)")
    curve = doc["sections"].get("DEFLECTION_LOAD_CURVE", {}).get("rows", [])
    points = [(r[1] * u["FORCE"], r[0] * u["LENGTH"]) for r in curve if len(r) >= 2 and r[0] > 0]
    for f, d in points:
        if not (0.0 < f <= 1e6 and 0.0 < d < radius):
            line = doc["sections"]["DEFLECTION_LOAD_CURVE"]["line"]
            raise ConfigError(f"{doc['path']}: [DEFLECTION_LOAD_CURVE] (line {line}): point {d:.4g} m, {f:.4g} N "
                              f"(expected loads in 0-1e6 N and deflections between 0 and the radius {radius:.4g} m)")
    if k_target is None and not points:
        raise ConfigError(f"{doc['path']}: [PARAMETER] VERTICAL_STIFFNESS: missing, and no [DEFLECTION_LOAD_CURVE] "
                          "(expected one of them)")
    if k_target is None:
        k_target = sum(f for f, _ in points) / sum(d for _, d in points)
    base = read_yaml(CONFIG_ROOT / "tires" / f"{template}.yaml")
    # the template's vertical rate (thesis Fig. 3-19: 215174 N/m) scales the rim elements
    template_rate = 215174.0 if template == "michelin_ltx_at2" else None
    scale = {k: v for k, v in dict(base.get("element_scale", {})).items() if v is not None}
    if template_rate:
        scale["rim"] = scale.get("rim", 1.0) * k_target / template_rate
    tire = {
        "name": Path(path).stem, "model": "lumped_3layer",
        "description": f"imported from {Path(path).name} (Adams/Tire SOFT-SOIL)",
        "sources": [f"{Path(path).name}: UNLOADED_RADIUS, WIDTH, VERTICAL_STIFFNESS converted to SI",
                    f"elements, damping fractions and masses: template {template}"]
        + ([f"ASPECT_RATIO {aspect:g}: sidewall height {aspect * width * 1e3:.1f} mm"] if aspect else [])
        + model_notes(doc),
        "unloaded_radius_m": radius, "width_m": width,
        "tread_height_m": min(base.get("tread_height_m", 0.01), 0.05 * radius),
        "tire_mass_kg": base["tire_mass_kg"] * (radius / base["unloaded_radius_m"]) ** 2 * width / base["width_m"],
        "rim_mass_kg": base["rim_mass_kg"] * (radius / base["unloaded_radius_m"]) ** 2,
        "masses_per_plane": masses_per_plane, "elements": base["elements"], "element_scale": scale,
        "calibration": {"target": {"vertical_stiffness_n_m": k_target,
                                   "load_deflection_points": [[f, d] for f, d in points]},
                        "method": "rim scale from the stiffness ratio to the template; run terratire calibrate "
                                  "with these points for an exact fit"},
    }
    return tire, unsupported_keys(doc)


def soil_from_road(path, base: str = "sandy_loam_11") -> Tuple[Dict, List[str]]:
    """A terratire soil mapping from a road file's [SOIL_PROPERTIES] (units from its [UNITS])."""
    doc = parse_tir(path)
    if "SOIL_PROPERTIES" not in doc["sections"]:
        raise ConfigError(f"{doc['path']}: [SOIL_PROPERTIES]: missing section (expected a road file with soil data)")
    u = units(doc) if "UNITS" in doc["sections"] else {"LENGTH": 1e-3, "FORCE": 1.0, "ANGLE": math.pi / 180}
    g = lambda key: _get(doc, "SOIL_PROPERTIES", key)  # noqa: E731
    n = g("SINKAGE_EXPONENT")
    stress = u["FORCE"] / u["LENGTH"] ** 2
    soil = read_yaml(CONFIG_ROOT / "soils" / f"{base}.yaml")
    soil.update({
        "name": Path(path).stem, "description": f"imported from {Path(path).name} [SOIL_PROPERTIES]",
        "sources": [f"{Path(path).name}: Bekker and Janosi parameters converted to SI",
                    f"layers and compression law: base soil {base}"],
        "bekker": {"n": n, "k_c": g("PRESSURE_SINKAGE_KC") * u["FORCE"] / u["LENGTH"] ** (n + 1),
                   "k_phi": g("PRESSURE_SINKAGE_KFI") * u["FORCE"] / u["LENGTH"] ** (n + 2),
                   "k0_pa_m": 0.0, "au_pa_m2": 0.0},
        "shear": {"cohesion_pa": g("COHESION_STRESS") * stress,
                  "friction_angle_deg": math.degrees(g("FRICTION_ANGLE") * u["ANGLE"]),
                  "janosi_kx_m": g("SOIL_DEFORM_MOD_KX0") * u["LENGTH"],
                  "janosi_ky_m": g("SOIL_DEFORM_MOD_KY0") * u["LENGTH"]},
    })
    soil["calibration_defaults"] = ["layers (base soil)", "bekker.k0_pa_m", "bekker.au_pa_m2"]
    return soil, unsupported_keys(doc)
