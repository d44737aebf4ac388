"""Typed, validated configuration: soils, terrain grid, stress options, scenarios.

YAML lives at the edge only: :func:`load_scenario` reads a scenario file, applies
``--set dotted.key=value`` overrides, resolves named soils (and later tires) from
``configs/`` and validates everything with pydantic models (``extra="forbid"``, so a
misspelled key is an error, never silently ignored).  Every problem becomes one
:class:`ConfigError` line naming the file, the dotted key and what was expected.

Units: SI throughout; angles in degrees only under keys ending in ``_deg``.
"""
from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated, Any, Dict, List, Literal, Optional, Tuple, Union

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

# ConfigError, the YAML loader and CONFIG_ROOT live in yaml_io so that engine.tir can use them
# without importing this module (which imports tir): re-exported here for every other caller.
from .yaml_io import CONFIG_ROOT, ConfigError, _Loader, read_yaml  # noqa: F401
from . import reference

# --------------------------------------------------------------------------- YAML


def parse_scalar(text: str) -> Any:
    """Parse a ``--set`` value the way YAML would (numbers, booleans, lists)."""
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.YAMLError:
        return text


# --------------------------------------------------------------------------- models
class Strict(BaseModel):
    """Base of every config model: strict types, unknown keys rejected."""

    model_config = ConfigDict(strict=True, extra="forbid", frozen=True, allow_inf_nan=False)


PosFloat = Field(gt=0.0)


def Bounded(lo: Optional[float] = None, hi: Optional[float] = None, lo_open: bool = True):
    """A float list item's range: ``List[Bounded(0, 1e8)]`` refuses each item outside it,
    with the item's index in the error's key (``load.peak_pressures_pa.1``)."""
    kw: Dict[str, float] = {}
    if lo is not None:
        kw["gt" if lo_open else "ge"] = lo
    if hi is not None:
        kw["le"] = hi
    return Annotated[float, Field(**kw)]


class CompressionLaw(Strict):
    """Larson/Gupta virgin compression line with an elastic recompression branch.

    rho_vcl(sigma) = rho_k + S_T (S_1 - S_k) + C log10(sigma / sigma_k);
    recoverable part C_s log10(1 + sigma / sigma_s); plastic relaxation time tau.
    """

    law: Literal["larson"] = Field("larson", description="the compression law: larson (this one, driven by "
                                                         "sigma_z, the default) or osullivan_robertson "
                                                         "(OSullivanRobertsonLaw, driven by the mean normal stress)")
    rho_k_kg_m3: float = Field(gt=0.0, le=3000.0, description="bulk density rho_k on the virgin compression line at "
                                                              "the reference stress sigma_k and saturation S_k, "
                                                              "kg/m^3; plausible 900-2200, refused above 3000 (beyond "
                                                              "any particle density)")
    sigma_k_pa: float = Field(100e3, gt=0.0, le=1e8, description="reference stress sigma_k of rho_k, Pa (usually 100 "
                                                                 "kPa) (refused above 100 MPa)")
    index_c_kg_m3: float = Field(gt=0.0, le=10000.0, description="compression index C: density gained per tenfold "
                                                                 "stress on the virgin line, kg/m^3; plausible "
                                                                 "50-1000, refused above 10000")
    recompression_index_kg_m3: float = Field(gt=0.0, le=10000.0, description="recompression index C_s of the elastic "
                                                                             "line C_s log10(1 + sigma / sigma_s), "
                                                                             "kg/m^3 (< C); refused above 10000")
    elastic_offset_pa: float = Field(10e3, gt=0.0, le=1e8, description="sigma_s of the elastic line "
                                                         "C_s log10(1 + sigma / sigma_s): keeps it finite at zero "
                                                         "stress, Pa; refused above 100 MPa")
    saturation_slope_kg_m3: float = Field(0.0, ge=-10000.0, le=10000.0, description="S_T, slope of rho_k against the "
                                                                                    "degree of saturation, kg/m^3 (no "
                                                                                    "published value); refused beyond "
                                                                                    "+-10000")
    saturation_ref: float = Field(0.5, ge=0.0, le=1.0, description="S_k, degree of saturation at "
                                                              "which rho_k holds (-)")
    tau_s: float = Field(0.05, ge=0.0, le=3600.0, description="relaxation time tau of the plastic density towards its "
                                                              "target, s (0: instantaneous; no published value); "
                                                              "refused above 3600 s")

    @model_validator(mode="after")
    def _cs_below_c(self):
        if self.recompression_index_kg_m3 >= self.index_c_kg_m3:
            raise ValueError("recompression_index_kg_m3 must be smaller than index_c_kg_m3")
        return self


class OSullivanRobertsonLaw(Strict):
    """O'Sullivan & Robertson (1996) critical-state compaction, driven by the mean normal stress p
    (MODEL section 5b; the law of SoilFlex and COMPSOIL).

    Specific volume v = rho_s / rho; virgin compression line (VCL) v = N - lambda ln p (p in
    kPa); recompression lines v = v_u - kappa ln p; yield line v = N - lambda m - lambda ln p.
    From the initial density the soil follows its recompression line to the yield line, a
    transitional line of slope kappa2 to the VCL, then the VCL; unloaded, it rebounds along a
    recompression line (v + kappa ln p); reloaded, it returns along it to the largest stress
    it has seen, then follows the first-loading line again.  p = sigma_z (1 + 2 K) / 3 with K
    the ratio of horizontal to vertical stress; below p = 1 kPa the lines are flat.
    """

    law: Literal["osullivan_robertson"] = Field(description="selects this law (the layer's compression.law)")
    particle_density_kg_m3: float = Field(2650.0, ge=1000.0, le=4000.0, description="particle density rho_s of v = "
                                                                                    "rho_s / rho, kg/m^3 (2650: "
                                                                                    "quartz, the usual value for "
                                                                                    "mineral soils); 1000-4000 "
                                                                                    "(organic soils to iron oxides)")
    n_vcl: float = Field(gt=1.0, le=10.0, description="N: specific volume on the virgin compression line at p = 1 kPa "
                                                      "(-); plausible 1.5-4, refused above 10")
    lambda_vcl: float = Field(gt=0.0, le=2.0, description="lambda: compression index, slope of the VCL "
                                                  "v = N - lambda ln p (-); plausible 0.02-0.3, refused above 2")
    kappa: float = Field(gt=0.0, le=1.0, description="kappa: recompression index, slope of the recompression lines "
                                             "v = v_u - kappa ln p (-, < lambda); refused above 1")
    kappa2: Optional[float] = Field(None, gt=0.0, le=2.0, description="kappa2: slope of the transitional line from the "
                                                              "yield line to the VCL (-); default "
                                                              "sqrt(lambda kappa) (O'Sullivan & Robertson 1996); "
                                                              "kappa < kappa2 < lambda; refused above 2")
    m: float = Field(1.3, gt=0.0, le=10.0, description="the yield line's distance below the VCL, in units of lambda: v"
                                                       " = N - lambda m - lambda ln p (-); 1.3 O'Sullivan & Robertson;"
                                                       " 0.69 puts first yield at 0.5 sigma_pc, as Terranimo does; "
                                                       "refused above 10")
    horizontal_stress_ratio: float = Field(0.5, ge=0.0, le=3.0, description="K, horizontal over vertical stress, "
                                                                          "of p = sigma_z (1 + 2 K) / 3 (-); "
                                                                          "0.5: Jaky's K0 = 1 - sin(phi) at "
                                                                          "phi = 30 deg (Jaky 1944)")
    # Why 0.5: Jaky's at-rest ratio K0 = 1 - sin(phi) of a laterally confined soil (Jaky 1944)
    # is 0.66-0.43 for phi = 20-35 deg, 0.5 at 30 deg; and Soehne's radial stresses, from
    # which SoilFlex takes p (MODEL 5b), give K = 1 / (nu - 2) under a load wide against the
    # depth (0.5 at nu = 4, 0.33 at nu = 5) and K -> 0 deep under a narrow load.  A constant K
    # is the engine's simplification of that tensor sum: set it per soil (Jaky's with the
    # soil's phi, or 1 / (nu - 2)).
    tau_s: float = Field(0.0, ge=0.0, le=3600.0, description="relaxation time tau of the plastic density towards its "
                                              "target, s (0: instantaneous, the published law); refused above 3600 s")

    @property
    def kappa2_value(self) -> float:
        """kappa2, or its default sqrt(lambda kappa)."""
        return self.kappa2 if self.kappa2 is not None else math.sqrt(self.lambda_vcl * self.kappa)

    @model_validator(mode="after")
    def _slopes(self):
        if not self.kappa < self.kappa2_value < self.lambda_vcl:
            raise ValueError(f"the slopes must satisfy kappa < kappa2 < lambda_vcl (got kappa {self.kappa}, "
                             f"kappa2 {self.kappa2_value}, lambda_vcl {self.lambda_vcl})")
        return self


class SoilLayer(Strict):
    """A horizontal soil layer; the last one extends to the bottom of the grid."""

    thickness_m: Optional[float] = Field(None, gt=0.0, le=100.0, description="layer thickness, m; required for every "
                                                                             "layer but the last, which extends to the"
                                                                             " grid bottom; refused above 100 m")
    froehlich_nu: float = Field(ge=1.0, le=12.0, description="Froehlich concentration factor nu "
                                                            "(-): 3 elastic/very hard, 4 hard/dry, 5 firm/moist, "
                                                            "6 soft/wet; larger nu concentrates stress under the load")
    density_kg_m3: float = Field(gt=0.0, le=3000.0, description="initial bulk density rho_0, kg/m^3; plausible "
                                                                "800-2000, refused above 3000 (beyond any particle "
                                                                "density)")
    saturation: float = Field(0.5, ge=0.0, le=1.0, description="degree of saturation S_1 (-)")
    compression: Union[CompressionLaw, OSullivanRobertsonLaw] = Field(
        discriminator="law", description="the layer's compression law, chosen by its law key: larson "
                                         "(CompressionLaw, the default) or osullivan_robertson (OSullivanRobertsonLaw)")

    @model_validator(mode="before")
    @classmethod
    def _larson_by_default(cls, data):
        """A compression mapping without a law key is the Larson law."""
        if isinstance(data, dict) and isinstance(data.get("compression"), dict) and "law" not in data["compression"]:
            data = {**data, "compression": {**data["compression"], "law": "larson"}}
        return data

    @model_validator(mode="after")
    def _below_yield_line(self):
        c = self.compression
        if c.law == "osullivan_robertson":
            v_i = c.particle_density_kg_m3 / self.density_kg_m3
            if not 1.0 < v_i < c.n_vcl - c.lambda_vcl * c.m:
                raise ValueError(f"density_kg_m3 {self.density_kg_m3} gives the specific volume "
                                 f"compression.particle_density_kg_m3 / density_kg_m3 = {v_i:.4f}, which must lie "
                                 f"between 1 and the yield line at 1 kPa, compression.n_vcl - lambda_vcl m = "
                                 f"{c.n_vcl - c.lambda_vcl * c.m:.4f} (the soil must be denser than its yield line)")
        return self


class Bekker(Strict):
    """Bekker pressure-sinkage p = (k_c / b + k_phi) z^n (SI: N/m^(n+1), N/m^(n+2))."""

    n: float = Field(gt=0.0, le=3.0, description="sinkage exponent n of p = (k_c / b + k_phi) z^n (-); plausible "
                                                 "0.3-1.5, refused above 3")
    k_c: float = Field(ge=0.0, le=1e9, description="cohesive modulus k_c, N/m^(n+1); plausible 0-1e6, refused above "
                                                   "1e9")
    k_phi: float = Field(ge=0.0, le=1e11, description="frictional modulus k_phi, N/m^(n+2); plausible 1e5-1e8, refused"
                                                      " above 1e11")
    k0_pa_m: float = Field(0.0, ge=0.0, le=1e12, description="k0 of Wong's unloading modulus k_u = k0 + A_u z_u, Pa/m "
                                                             "(k_u = 0: no rebound); refused above 1e12")
    au_pa_m2: float = Field(0.0, ge=0.0, le=1e14, description="A_u of Wong's unloading modulus k_u = k0 + A_u z_u, "
                                                     "Pa/m^2 (z_u: the largest sinkage reached); refused above 1e14")


class Shear(Strict):
    """Mohr-Coulomb and Janosi-Hanamoto shear parameters."""

    cohesion_pa: float = Field(ge=0.0, le=1e7, description="cohesion c of the Mohr-Coulomb envelope tau_max = c + "
                                                           "sigma tan(phi), Pa; plausible 0-100 kPa, refused above 10 "
                                                           "MPa")
    friction_angle_deg: float = Field(ge=0.0, lt=90.0, description="internal friction angle phi, deg")
    janosi_kx_m: float = Field(gt=0.0, le=1.0, description="Janosi-Hanamoto shear deformation modulus K_x, "
                                                   "circumferential, m; plausible 0.005-0.05, refused above 1 m")
    janosi_ky_m: float = Field(gt=0.0, le=1.0, description="Janosi-Hanamoto shear deformation modulus K_y, lateral, m;"
                                                           " plausible 0.005-0.05, refused above 1 m")


class SoilCalibrationPoint(Strict):
    """One plate size and pressure of a soil calibration: grid against Bekker sinkage."""

    plate_size_m: float = Field(gt=0.0, le=10.0, description="plate size b (radius of a circular plate), m; refused "
                                                             "above 10 m")
    pressure_pa: float = Field(gt=0.0, le=1e8, description="plate pressure, Pa; refused above 100 MPa")
    grid_sinkage_m: float = Field(description="the grid's quasi-static plate sinkage (engine.plate), m")
    bekker_sinkage_m: float = Field(description="(p / (k_c / b + k_phi))^(1/n), m")
    error: float = Field(description="grid / Bekker - 1 (-)")
    fit: bool = Field(False, description="a fit point (else a check between the fit points)")


class SoilCalibration(Strict):
    """How a soil's two sides were made to agree (``terratire calibrate soil``, MODEL 5c)."""

    method: str = Field(description="how the fit was made")
    date: str = Field(description="ISO date of the fit")
    fitted: Literal["compression", "bekker"] = Field(description="the side that was fitted")
    measured: Literal["compression", "bekker"] = Field(description="the side taken as measured")
    target: str = Field(description="what the fit had to reach")
    max_error: float = Field(ge=0.0, description="largest |grid / Bekker - 1| over the points (-)")
    parameters: List[str] = Field(default_factory=list, description="the keys fitted")
    plate_sizes_m: List[Bounded(0.0, 10.0)] = Field(min_length=1, description="plate sizes of the fit, m (each "
                                                                              "> 0, <= 10)")
    fit_pressures_pa: List[Bounded(0.0, 1e8)] = Field(min_length=1, description="pressures of the fit, Pa (each > 0, "
                                                                                "<= 1e8)")
    grid_spacing_m: float = Field(gt=0.0, le=10.0, description="column spacing of the fit's grid, m; refused above 10 "
                                                               "m")
    grid_depth_m: float = Field(gt=0.0, le=100.0, description="depth of the fit's grid, m; refused above 100 m")
    grid_cells_per_column: int = Field(ge=1, description="cells per column of the fit's grid")
    points: List[SoilCalibrationPoint] = Field(default_factory=list, description="fit quality per size, pressure")


class Soil(Strict):
    """A named soil: layers with depth, terramechanics parameters, provenance."""

    name: str = Field(description="soil name (summary.json, figures)")
    description: str = Field("", description="free text about the soil (not used by the model)")
    sources: List[str] = Field(default_factory=list, description="where each value comes from")
    calibration_defaults: List[str] = Field(
        default_factory=list, description="keys with no published value: defaults, to be calibrated")
    layers: List[SoilLayer] = Field(min_length=1, description="horizontal layers from the surface down")
    bekker: Bekker = Field(description="Bekker pressure-sinkage and Wong unloading parameters (tire contact)")
    shear: Shear = Field(description="Mohr-Coulomb and Janosi-Hanamoto shear parameters (tire contact)")
    calibration: Optional[SoilCalibration] = Field(
        None, description="which side (Bekker or compression) was measured and which fitted, with the fit quality")

    @model_validator(mode="after")
    def _thicknesses(self):
        for k, layer in enumerate(self.layers[:-1]):
            if layer.thickness_m is None:
                raise ValueError(f"layers.{k}.thickness_m is required for every layer but the last")
        return self


class TerrainGrid(Strict):
    """The soil-column grid: nx x ny columns of ``cells_per_column`` cells."""

    length_m: float = Field(gt=0.0, le=1000.0, description="grid extent along x, m; refused above 1000 m")
    width_m: float = Field(gt=0.0, le=1000.0, description="grid extent along y, m; refused above 1000 m")
    spacing_m: float = Field(gt=0.0, ge=1e-4, le=10.0, description="column spacing dx = dy, m (square columns); 0.1 mm"
                                                                   " to 10 m (a grid larger than the machine's memory "
                                                                   "is refused before the run)")
    depth_m: float = Field(gt=0.0, le=100.0, description="soil depth modelled below z = 0, m; refused above 100 m")
    cells_per_column: int = Field(ge=1, le=400, description="cells per column, all of initial height "
                                                             "depth_m / cells_per_column")
    origin_m: Optional[List[Bounded(-1e4, 1e4, lo_open=False)]] = Field(
        None, min_length=2, max_length=2, description="(x, y) of the grid corner, m (each within +-10 km); default: "
                                                 "centred on (0, 0)")

    @property
    def shape(self) -> Tuple[int, int, int]:
        return (max(1, round(self.length_m / self.spacing_m)), max(1, round(self.width_m / self.spacing_m)),
                self.cells_per_column)

    @property
    def origin(self) -> Tuple[float, float]:
        if self.origin_m is not None:
            return tuple(self.origin_m)
        nx, ny, _ = self.shape
        return (-0.5 * nx * self.spacing_m, -0.5 * ny * self.spacing_m)


class StressOptions(Strict):
    """How subsoil stress is evaluated."""

    method: Literal["direct", "fft", "auto"] = Field(
        "auto", description="direct summation over the loads, FFT convolution per layer, or auto: "
                            "whichever the cost model says is faster for the grid and the load count")
    kernel: Literal["point", "cell"] = Field(
        "point", description="FFT path only: point-load kernel (equals direct summation for loads at column "
                             "centres) or its mean over the loaded column (no surface overshoot)")
    cutoff: float = Field(1e-3, ge=0.0, lt=1.0, description="influence cutoff eps (-): a cell "
                                                                   "farther than f z from every load, "
                                                                   "(1 + f^2)^(-(nu + 2) / 2) = eps, is skipped; "
                                                                   "0 disables it. The exact update, the FFT "
                                                                   "path and host loads; the fast update's bands "
                                                                   "take fast_cutoff")
    fast_cutoff: float = Field(1e-2, ge=0.0, lt=1.0, description="fast update only (stress.update: fast): the "
                                                                 "cutoff eps of its depth bands, as cutoff; the "
                                                                 "exact update, the FFT path and host loads keep "
                                                                 "cutoff. Why looser: the accuracy contract is "
                                                                 "relative to each field's largest value, and a "
                                                                 "cell beyond 1e-2 of its own depth's axis stress "
                                                                 "stays elastic (docs/performance.md, Fast soil "
                                                                 "update)")
    update: Literal["exact", "fast"] = Field(
        "fast", description="wheel runs, direct path: how often each cell's stress and compaction are updated. "
                            "exact: every cell in the loads' reach at every terrain interval. fast: the cells in "
                            "depth bands, a band at depth z every P intervals (P the largest power of two <= "
                            "z x 0.04 s/m / terrain_dt_s, at most 8: the main job's cells every interval above "
                            "0.1 m, every 2, 4, 8 from 0.1, 0.2, 0.4 m) and at once when the total load moves by "
                            "5 %, from the load list of the interval with the largest load since its last update; "
                            "below 8 columns' depth summed on nodes 2 or 4 columns apart and interpolated. Energy, "
                            "power and mass per column are kept as in exact; the fields are brought up to date "
                            "when read. Held to exact by tests/test_fast_update.py: forces, sinkage and rut within "
                            "1 %, soil energy within 2 %, density change, peak stress and energy per cell within "
                            "2 % of each field's largest value (docs/performance.md, Fast soil update). The FFT path "
                            "and updates from host loads (Terrain.update) are always exact")
    footprints: bool = Field(True, description="wheel runs, direct path: each tire node's reaction is spread "
                                               "over its footprint (its share of the tread width and its arc) "
                                               "for the cells shallow enough to see it, instead of a point load "
                                               "that leaves stripes and overshoots the contact pressure in the "
                                               "top cells")


# --------------------------------------------------------------------------- tires
class Elements(Strict):
    """Element stiffness (N/m) k1..k8 and damping c1..c7 as fractions of stiffness."""

    k1: float = Field(gt=0.0, le=1e12, description="rim-sidewall radial stiffness, N/m; refused above 1e12")
    k2: float = Field(gt=0.0, le=1e12, description="rim-sidewall circumferential stiffness, N/m; refused above 1e12")
    k3: float = Field(gt=0.0, le=1e12, description="in-plane bending: neighbours' radial deformation difference, N/m; "
                                                   "refused above 1e12")
    k4: float = Field(gt=0.0, le=1e12, description="in-plane stretch: neighbours' circumferential deformation "
                                                   "difference, N/m; refused above 1e12")
    k5: float = Field(gt=0.0, le=1e12, description="sidewall-belt lateral deformation difference, N/m; refused above "
                                                   "1e12")
    k6: float = Field(gt=0.0, le=1e12, description="sidewall-belt radial deformation difference, N/m; refused above "
                                                   "1e12")
    k7: float = Field(gt=0.0, le=1e12, description="rim-sidewall lateral stiffness, N/m; refused above 1e12")
    k8: float = Field(gt=0.0, le=1e12, description="sidewall-belt circumferential deformation difference, N/m; refused"
                                                   " above 1e12")
    c_fraction: List[Bounded(0.0, 1.0, lo_open=False)] = Field(
        min_length=7, max_length=7, description="c1..c7 as fractions of k1, k2, k3, k4, k5, k6, k7, s (thesis Table "
                                                "3-1; each 0-1 s, plausible 0.005-0.1); each damper acts beside its "
                                                "own spring")


class ElementScale(Strict):
    """Per-element multipliers of a lumped tire's stiffness and damping (``calibrate`` fits ``rim``)."""

    rim: float = Field(1.0, gt=0.0, le=1e4, description="scales k1 k2 (and k7 unless lateral is given) (-; > 0, "
                                                       "refused above 1e4)")
    ring: float = Field(1.0, gt=0.0, le=1e4, description="scales k4 k5 k6 k8 (and k3 unless bending is given) "
                                                        "(-; > 0, refused above 1e4)")
    bending: Optional[float] = Field(None, gt=0.0, le=1e4, description="scales k3 (-; default: ring)")
    lateral: Optional[float] = Field(None, gt=0.0, le=1e4, description="scales k7 (-; default: rim)")

    def get(self, key: str, default: Optional[float] = None) -> Optional[float]:
        """``scale.get("bending", ring)`` as on the mapping this model replaced."""
        value = getattr(self, key) if key in type(self).model_fields else None
        return default if value is None else value

    def __getitem__(self, key: str) -> float:
        if key not in type(self).model_fields or getattr(self, key) is None:
            raise KeyError(key)
        return getattr(self, key)


class GroundContact(Strict):
    """Rigid-ground penalty contact per node."""

    stiffness_n_m: float = Field(2e6, gt=0.0, le=1e12, description="rigid-ground penalty stiffness per node, N/m; "
                                                                   "refused above 1e12")
    damping_n_s_m: float = Field(300.0, ge=0.0, le=1e9, description="rigid-ground damping per node, N s/m; refused "
                                                                    "above 1e9")
    friction: float = Field(0.8, ge=0.0, le=5.0, description="Coulomb friction coefficient mu (-); plausible 0.3-1.2, "
                                                             "refused above 5")
    friction_regularisation_m_s: float = Field(1e-3, gt=0.0, le=10.0, description="sliding speed below which friction "
                                                                                  "is viscous (mu F_n v / v_reg), m/s;"
                                                                                  " refused above 10 m/s")


class TireSpec(Strict):
    """A tire file (configs/tires/*.yaml)."""

    name: str = Field(description="tire name (summary.json, figures)")
    model: Literal["lumped_3layer", "rigid"] = Field(
        description="lumped_3layer: three planes of Nm lumped masses on a 6-DOF rim (thesis chapter 3); "
                    "rigid: a rigid cylinder sampled by nodes, optionally with lugs")
    description: str = Field("", description="free text about the tire (not used by the model)")
    sources: List[str] = Field(default_factory=list, description="where each value comes from")
    unloaded_radius_m: float = Field(gt=0.0, ge=0.02, le=3.0, description="unloaded outer radius R_u, m; 0.02-3 m (a "
                                                                          "robot wheel to the largest mining tire)")
    width_m: float = Field(gt=0.0, ge=0.005, le=3.0, description="section width b, m (3-layer planes at y = +b/3, 0, "
                                                                 "-b/3); 0.005-3 m")
    tread_height_m: float = Field(0.0, ge=0.0, le=0.5, description="tread height h, m: the sidewall masses sit at R_u "
                                                                   "- h; refused above 0.5 m")
    tire_mass_kg: float = Field(0.0, ge=0.0, le=10000.0, description="tire mass m_tire, kg: m_tire / (3 Nm) per mass "
                                                                     "(> 0 for lumped_3layer; a rigid wheel adds it to"
                                                                     " the rim); refused above 10 t")
    rim_mass_kg: float = Field(gt=0.0, le=50000.0, description="rim mass, kg; inertia of a solid cylinder of radius "
                                                               "R_u - h, width b; refused above 50 t")
    masses_per_plane: int = Field(72, ge=8, le=2000, description="Nm: masses per plane (lumped_3layer) or nodes "
                                                                "around each row (rigid)")
    elements: Optional[Elements] = Field(None, description="element stiffness and damping (lumped_3layer only, "
                                                           "required there)")
    element_scale: ElementScale = Field(
        ElementScale(), description="per-element multipliers: rim scales k1 k2 (and k7 unless lateral is given), "
                                    "lateral k7, bending k3 (default: ring), ring k4 k5 k6 k8")
    lug_count: int = Field(0, ge=0, le=500, description="rigid wheel: lugs, equally spaced around the rim (0: none); "
                                                        "at most 500")
    lug_height_m: float = Field(0.0, ge=0.0, le=0.5, description="rigid wheel: lug height above R_u, m (> 0 with "
                                                                 "lugs); refused above 0.5 m")
    lug_width_m: float = Field(0.0, ge=0.0, le=1.0, description="rigid wheel: lug width along the circumference at "
                                                                "R_u, m; refused above 1 m")
    nodes_across: int = Field(3, ge=1, le=64, description="rigid wheel: node rows across the width")
    calibration: Optional[Dict] = Field(None, description="written by terratire calibrate (loads, measured and "
                                                          "model deflections, iterations); a .tir import puts "
                                                          "its target here")

    @model_validator(mode="after")
    def _needs(self):
        if self.model == "lumped_3layer":
            if self.elements is None:
                raise ValueError("elements: required for model lumped_3layer")
            if self.tire_mass_kg <= 0.0:
                raise ValueError("tire_mass_kg: must be > 0 for model lumped_3layer")
            if self.tread_height_m >= self.unloaded_radius_m:
                raise ValueError("tread_height_m must be smaller than unloaded_radius_m")
        if self.lug_count and self.lug_height_m <= 0.0:
            raise ValueError("lug_height_m: must be > 0 when lug_count > 0")
        return self


class RunOptions(Strict):
    """Backend choices (the CLI flags --arch/--threads/--precision override them)."""

    arch: Literal["cpu", "cuda", "auto"] = Field("cpu", description="Taichi backend; auto: CUDA when present, "
                                                                   "else CPU")
    threads: Optional[int] = Field(None, ge=1, le=4096, description="CPU threads (default: all cores)")
    precision: Literal["f32", "f64"] = Field("f64", description="floating-point precision of every field and "
                                                               "kernel")


class PlatePart(Strict):
    """The plate (bevameter) geometry: two sizes give the Bekker size effect."""

    shape: Literal["circle", "rectangle"] = Field("circle", description="plate outline: circle (size = radius) "
                                                                        "or rectangle (size = width b)")
    sizes_m: List[Bounded(0.0, 5.0)] = Field(min_length=1, description="one plate per entry: radius (circle) or "
                                                                       "width b (rectangle), m (each > 0, <= 5); two "
                                                                       "or more give the Bekker fit")
    length_m: Optional[float] = Field(None, gt=0.0, le=10.0, description="rectangle length, m (>= every width; "
                                                                 "default: the width); refused above 10 m")


class PlateLoad(Strict):
    """Cyclic plate pressure history: ramp up, hold, ramp down, (reload) per cycle."""

    peak_pressures_pa: List[Bounded(0.0, 1e8)] = Field(min_length=1, description="peak plate pressure of each "
                                                                                 "load cycle, Pa (each > 0, <= "
                                                                                 "100 MPa)")
    unload_fraction: float = Field(0.0, ge=0.0, lt=1.0, description="pressure left after "
                                                                    "unloading, as a fraction of the peak (-)")
    ramp_s: float = Field(1.0, gt=0.0, le=1e5, description="duration of each ramp, up to the peak and down again, s; "
                                                           "refused above 1e5 s")
    hold_s: float = Field(0.5, ge=0.0, le=1e5, description="time held at the peak pressure, s; refused above 1e5 s")
    rest_s: float = Field(0.25, ge=0.0, le=1e5, description="time at the unloaded pressure, s; refused above 1e5 s")


class PlateScenario(Strict):
    """``kind: plate_load``: plate sinkage tests on the terrain alone."""

    kind: Literal["plate_load"] = Field(description="plate sinkage tests on the terrain alone")
    description: str = Field("", description="free text about the scenario (not used by the run)")
    soil: Soil = Field(description="a name in configs/soils/, a YAML path, an Adams road file (.rdf), or an "
                                   "inline mapping")
    terrain: TerrainGrid = Field(description="the soil-column grid")
    stress: StressOptions = Field(StressOptions(), description="how subsoil stress is evaluated")
    run: RunOptions = Field(RunOptions(), description="backend (CLI --arch, --threads, --precision override it)")
    plate: PlatePart = Field(description="plate shape and sizes")
    load: PlateLoad = Field(description="cyclic plate pressure history")
    dt_s: float = Field(0.01, gt=0.0, le=100.0, description="time step, one terrain update per step, s; at most one "
                                                            "step per load history")
    cap_at_contact_pressure: bool = Field(
        True, description="cap sigma_z at the plate pressure (exact for a uniform load; removes the point-load "
                    "overshoot near the surface)")
    figures: bool = Field(True, description="write the PNG figures into the run directory")


class StaticLoadScenario(Strict):
    """``kind: static_load``: the rim loaded vertically onto rigid ground until at rest."""

    kind: Literal["static_load"] = Field(description="the rim pressed onto rigid ground")
    description: str = Field("", description="free text about the scenario (not used by the run)")
    tire: TireSpec = Field(description="a name in configs/tires/, a YAML path, an Adams .tir file, or an "
                                       "inline mapping")
    loads_n: List[Bounded(0.0, 1e6)] = Field(min_length=1, description="vertical rim loads, N (each > 0, <= 1 MN), "
                                                                       "one static solve each")
    ground: GroundContact = Field(GroundContact(), description="the rigid ground's per-node penalty contact")
    measured_deflection_m: Optional[List[Bounded(0.0, 1.0)]] = Field(
        None, description="measured deflection at each load, m (each > 0, <= 1), for the comparison in summary.json")
    dt_s: Optional[float] = Field(None, gt=0.0, le=0.1, description="relaxation step, s (default half the "
                                                                     "stable limit; refused above it and above 0.1 s)")
    run: RunOptions = Field(RunOptions(), description="backend (CLI --arch, --threads, --precision override it)")
    figures: bool = Field(True, description="write the PNG figures into the run directory")

    @model_validator(mode="after")
    def _measured_matches(self):
        if self.measured_deflection_m is not None and len(self.measured_deflection_m) != len(self.loads_n):
            raise ValueError("measured_deflection_m must have one value per entry of loads_n")
        return self


class Drivers(Strict):
    """What a phase imposes on the wheel (MODEL section 2.3 for the slip definitions).

    vertical: ``load`` applies a vertical force so that the wheel's weight plus it
    equals ``vertical_load_n``; ``speed`` holds the axle's vertical velocity;
    ``height`` servoes the axle to ``height_m`` at up to ``height_approach_m_s``.
    spin: ``slip_ratio`` holds omega = V / (R_e (1 - s)) (s >= 0) or V (1 + s) / R_e
    (s < 0); ``omega`` holds ``wheel_omega_rad_s``; ``torque`` applies
    ``driving_torque_nm`` with the spin free; ``free`` is torque 0.  The wheel heading is
    turned by -slip_angle so that alpha = atan(V_y / V_x) in the wheel frame; camber
    tilts the spin axis about the heading.
    """

    vertical: Literal["load", "speed", "height"] = Field(
        "load", description="load: hold vertical_load_n; speed: hold vertical_speed_m_s; height: servo the axle "
                            "to height_m")
    vertical_load_n: float = Field(4000.0, ge=0.0, le=1e6, description="total wheel load, weight included, N; refused "
                                                                       "above 1 MN (the largest tires carry ~0.6 MN)")
    vertical_speed_m_s: float = Field(0.0, ge=-20.0, le=20.0, description="held axle vertical speed, m/s (up +); "
                                                                          "refused beyond +-20 m/s")
    height_m: Optional[float] = Field(None, ge=-10.0, le=10.0, description="axle height target, m (vertical: height); "
                                                                           "refused beyond +-10 m")
    height_approach_m_s: float = Field(0.05, gt=0.0, le=20.0, description="largest axle speed of the height servo, "
                                                                          "m/s; refused above 20 m/s")
    forward_speed_m_s: float = Field(0.0, ge=0.0, le=50.0, description="carriage speed along world x, m/s; plausible "
                                                                       "0-20 off road, refused above 50 m/s")
    spin: Literal["slip_ratio", "omega", "torque", "free"] = Field(
        "slip_ratio", description="slip_ratio: hold slip_ratio; omega: hold wheel_omega_rad_s; torque: apply "
                                  "driving_torque_nm, spin free; free: spin free, no torque")
    slip_ratio: float = Field(0.0, ge=-1.0, lt=1.0, description="SAE slip ratio (-) held through omega = "
                                                               "V_x / (R_e (1 - s)) for s >= 0, V_x (1 + s) / R_e "
                                                               "for s < 0")
    wheel_omega_rad_s: float = Field(0.0, ge=-500.0, le=500.0, description="spin speed held (spin: omega), rad/s; "
                                                                           "refused beyond +-500 rad/s")
    driving_torque_nm: float = Field(0.0, ge=-1e6, le=1e6, description="driving torque about the spin axis (spin: "
                                                                       "torque), N m; refused beyond +-1 MN m")
    slip_angle_deg: float = Field(0.0, gt=-89.0, lt=89.0, description="slip angle alpha, deg: the heading is "
                                                                      "turned by -alpha so alpha = "
                                                                      "atan(V_y / V_x) in the wheel frame")
    camber_deg: float = Field(0.0, ge=-45.0, le=45.0, description="camber, deg: tilts the spin axis about the "
                                                                  "heading")
    rolling_radius_m: Optional[float] = Field(None, gt=0.0, le=3.0, description="R_e of the slip ratio, m (default "
                                                                                "R_u); refused above 3 m")

    @model_validator(mode="after")
    def _height_given(self):
        if self.vertical == "height" and self.height_m is None:
            raise ValueError("height_m: required when vertical is 'height'")
        return self


class Phase(Strict):
    """A stretch of a wheel run with fixed drivers."""

    name: str = Field("phase", description="label of the phase")
    duration_s: float = Field(gt=0.0, le=86400.0, description="length of the phase, s (whole terrain intervals, at "
                                                              "least one); refused above one day")
    drivers: Drivers = Field(description="what the phase imposes on the wheel")


class ContactOptions(Strict):
    """Tire-soil contact per node (MODEL section 3)."""

    normal_law: Literal["penalty", "bekker", "grahn"] = Field(
        "bekker", description="penalty: sigma = k_n delta + c_n d(delta)/dt into the current surface; bekker: "
                              "p = (k_c / b + k_phi) z^n below the current surface with Wong's unloading "
                              "line; grahn: bekker with k (dz/dt / v_ref)^a on virgin loading above v_ref")
    penalty_stiffness_pa_m: float = Field(2e6, gt=0.0, le=1e12, description="k_n of the penalty law, Pa/m; refused "
                                                                            "above 1e12")
    penalty_damping_pa_s_m: float = Field(0.0, ge=0.0, le=1e10, description="c_n of the penalty law, Pa s/m; refused "
                                                                            "above 1e10")
    bekker_width_m: Optional[float] = Field(None, gt=0.0, le=3.0, description="b of k_c / b, m (default: the tire "
                                                                              "width); refused above 3 m")
    grahn_velocity_exponent: float = Field(0.1, ge=0.0, le=2.0, description="Grahn's exponent a in k (dz/dt / v_ref)^a"
                                                                            " (-); refused above 2")
    grahn_reference_speed_m_s: float = Field(1e-3, gt=0.0, le=10.0, description="v_ref, m/s: below it Grahn's law "
                                                                          "is Bekker's; refused above 10 m/s")
    unloading: Literal["wong", "plastic"] = Field(
        "wong", description="wong: p = p_u - k_u (z_u - z); plastic: no rebound (Bekker's closed forms)")
    shear: bool = Field(True, description="Janosi-Hanamoto shear stress at every contact node")
    bulldozing: bool = Field(True, description="Wong's passive earth pressure on the outer sidewall nodes")


class Coupling(Strict):
    """Staggered tire-terrain coupling (MODEL section 1)."""

    terrain: bool = Field(True, description="compute subsoil stress, compaction, energy and power")
    surface: Literal["one_soil", "separate"] = Field(
        "one_soil", description="one_soil: the contact and the grid share one surface: with a Bekker law the grid's "
                                "surface follows the contact's rut (the part of the sinkage that is not the grid's "
                                "compaction is soil displaced into berms beside the track, which the contact then "
                                "sees), with the penalty law the tire presses into the compacted grid; separate: "
                                "classic terramechanics, the contact's Bekker soil and the grid side by side, the "
                                "grid's surface neither seen by the contact nor made to follow its rut")
    berm_width_m: float = Field(0.1, gt=0.0, le=2.0, description="width (m) over which the soil displaced from a "
                                                                  "rut column spreads on each side of the track, "
                                                                  "from the first column the tread never touched")
    terrain_dt_s: float = Field(0.002, gt=0.0, le=1.0, description="terrain update interval, s (contact reactions "
                                                                   "averaged over it); refused above 1 s and above the"
                                                                   " shortest phase")
    cap_at_contact_pressure: bool = Field(True, description="cap sigma_z at the interval's largest contact "
                                                            "pressure")

    @model_validator(mode="before")
    @classmethod
    def _no_terrain_feedback(cls, data):
        """terrain_feedback (before 0.3) meant different things for the two laws: refuse it by name
        rather than guess which ``surface`` a file wanted."""
        if isinstance(data, dict) and "terrain_feedback" in data:
            raise ValueError("terrain_feedback was replaced by surface: one_soil (the default: one surface for "
                             "the contact and the grid) or separate (the Bekker contact and the grid side by side)")
        return data


class WheelScenario(Strict):
    """``kind: wheel``: a tire or rigid wheel on the soil, through phases, over passes."""

    kind: Literal["wheel"] = Field(description="a tire or rigid wheel on the soil")
    description: str = Field("", description="free text about the scenario (not used by the run)")
    tire: TireSpec = Field(description="a name in configs/tires/, a YAML path, an Adams .tir file, or an "
                                       "inline mapping")
    soil: Soil = Field(description="a name in configs/soils/, a YAML path, an Adams road file (.rdf), or an "
                                   "inline mapping")
    terrain: TerrainGrid = Field(description="the soil-column grid")
    stress: StressOptions = Field(StressOptions(), description="how subsoil stress is evaluated")
    contact: ContactOptions = Field(ContactOptions(), description="tire-soil contact laws per node")
    coupling: Coupling = Field(Coupling(), description="how and how often the terrain is updated")
    run: RunOptions = Field(RunOptions(), description="backend (CLI --arch, --threads, --precision override it)")
    tire_dt_s: Optional[float] = Field(None, gt=0.0, le=0.01, description="tire sub-step, s (default 0.8 of the "
                                                                          "stability limit, rigid wheel at most 2e-4; "
                                                                          "refused above the limit); refused above "
                                                                          "0.01 s or with more than 100000 sub-steps "
                                                                          "per terrain interval")
    start_x_m: float = Field(0.0, ge=-1000.0, le=1000.0, description="axle x at the start of each pass, m; the path it"
                                                                     " starts must stay on the grid")
    start_clearance_m: float = Field(0.002, ge=0.0, le=1.0, description="gap between the wheel and the "
                                                                     "surface at each placement, m; refused above 1 m")
    phases: List[Phase] = Field(min_length=1, description="stretches of the run, in order; a top-level "
                                                          "drivers block gives every phase its defaults")
    passes: int = Field(1, ge=1, le=50, description="runs of all phases over the same soil, the wheel placed "
                                                    "back at start_x_m each time")
    steady_window_s: Optional[float] = Field(None, gt=0.0, le=86400.0, description="steady means over the last this "
                                                                                   "many s of each pass, s (default: "
                                                                                   "the second half of the last "
                                                                                   "phase); refused above one day")
    snapshot_times_s: List[Bounded(0.0, 86400.0, lo_open=False)] = Field(
        default_factory=list, description="contact-pressure snapshots: times within a pass, s (each >= 0)")
    terrain_state: Optional[str] = Field(None, description="fields.npz of an earlier run of the "
                                                                   "same grid to start from (soil and Bekker memory)")
    figures: bool = Field(True, description="write the PNG figures into the run directory")
    vtk: bool = Field(True, description="write soil.vti and tire_NNNN.vtp + tire.pvd for ParaView")

    @model_validator(mode="before")
    @classmethod
    def _phase_drivers(cls, data):
        """Each phase's drivers default to the scenario-level ``drivers`` block."""
        if isinstance(data, dict) and isinstance(data.get("phases"), list):
            base = data.get("drivers") or {}
            if not isinstance(base, dict):
                raise ValueError(f"drivers: expected a mapping of driver keys, the defaults of every phase "
                                 f"(got {base!r})")
            data = {k: v for k, v in data.items() if k != "drivers"}
            phases = []
            for ph in data["phases"]:
                if isinstance(ph, dict) and isinstance(ph.get("drivers") or {}, dict):
                    ph = {**ph, "drivers": {**base, **(ph.get("drivers") or {})}}
                phases.append(ph)       # anything else is reported by the Phase model, key by key
            data = {**data, "phases": phases}
        return data


SCENARIO_KINDS = {"plate_load": PlateScenario, "static_load": StaticLoadScenario, "wheel": WheelScenario}
NAMED_REFERENCES = {"soil": "soils", "tire": "tires"}   # keys that may name a file in configs/<folder>/


# --------------------------------------------------------------------------- loading
def soil_names() -> List[str]:
    return sorted(p.stem for p in (CONFIG_ROOT / "soils").glob("*.yaml"))


def _resolve_named(data: Dict[str, Any], key: str, folder: str, source: Path) -> None:
    """Replace ``data[key]`` given as a name or path with the mapping it refers to."""
    ref = data.get(key)
    if not isinstance(ref, str):
        return
    adams = {"tire": (".tir",), "soil": (".rdf", ".tir")}.get(key, ())
    if ref.lower().endswith(adams):
        data[key] = _from_adams(key, ref, source, folder)
        return
    candidates = [Path(ref), source.parent / ref, CONFIG_ROOT / folder / f"{ref}.yaml"]
    for c in candidates:
        if c.suffix in (".yaml", ".yml") and c.is_file():
            data[key] = read_yaml(c)
            return
    names = sorted(p.stem for p in (CONFIG_ROOT / folder).glob("*.yaml"))
    raise ConfigError(f"{source}: {key}: unknown {key} {ref!r} (expected one of {', '.join(names)} or a YAML path)")


def _from_adams(key: str, ref: str, source: Path, folder: str) -> Dict[str, Any]:
    """An Adams .tir (tire) or road file (soil) named where a YAML is expected."""
    import sys

    from . import tir

    path = next((p for p in (Path(ref), source.parent / ref, CONFIG_ROOT / folder / ref) if p.is_file()), Path(ref))
    mapping, unused = tir.tire_from_tir(path) if key == "tire" else tir.soil_from_road(path)
    if unused:
        print(f"terratire: note: {path}: not used by terratire: {', '.join(unused)}", file=sys.stderr)
        if key == "tire":
            mapping["calibration"]["unsupported_keys"] = unused
        else:
            mapping["sources"].append("not used: " + ", ".join(unused))
    return mapping


def _resolve_terrain_state(data: Dict[str, Any], source: Path) -> None:
    """A relative ``terrain_state`` path is found as ``soil`` and ``tire`` are: from the current
    folder, else from the scenario's folder; the resolved path is what config.yaml records."""
    ref = data.get("terrain_state")
    if not isinstance(ref, str) or not ref or Path(ref).is_absolute():
        return
    for c in (Path(ref), source.parent / ref):
        if c.is_file():
            data["terrain_state"] = str(c.resolve())
            return


def apply_overrides(data: Dict[str, Any], overrides: List[str], source: Path) -> None:
    """Apply ``dotted.key=value`` strings in place; list items are addressed by index."""
    for item in overrides or []:
        if "=" not in item:
            raise ConfigError(f"--set {item!r}: expected dotted.key=value")
        key, text = item.split("=", 1)
        parts = key.strip().split(".")
        node: Any = data
        for n, part in enumerate(parts[:-1]):
            if isinstance(node, list):
                if not part.isdigit() or int(part) >= len(node):
                    raise ConfigError(f"{source}: --set {key}: '{'.'.join(parts[:n + 1])}': list index out of range "
                                      f"(expected an index below {len(node)})")
                nxt = node[int(part)]
            else:
                nxt = node.get(part) if isinstance(node, dict) else None
            if nxt is None and isinstance(node, dict):
                nxt = node[part] = {}
            if not isinstance(nxt, (dict, list)):
                raise ConfigError(f"{source}: --set {key}: '{'.'.join(parts[:n + 1])}' is not a section")
            node = nxt
        last = parts[-1]
        if isinstance(node, list):
            if not last.isdigit() or int(last) >= len(node):
                raise ConfigError(f"{source}: --set {key}: list index out of range (expected an index below "
                                  f"{len(node)})")
            node[int(last)] = parse_scalar(text)
        else:
            node[last] = parse_scalar(text)


LAW_TAGS = ("larson", "osullivan_robertson")


def _format_validation(exc: ValidationError, source: Path) -> str:
    err = exc.errors()[0]
    # the compression law's tag (soil.layers.0.compression.larson.sigma_k_pa) is no key of the file
    key = ".".join(str(p) for p in err["loc"] if p not in LAW_TAGS) or "(top level)"
    msg = err["msg"]
    if msg.startswith("Value error, "):          # a model's own check: its message names its keys
        msg = msg[len("Value error, "):]
        named = re.match(r"([A-Za-z_][\w.]*): (.*)$", msg)
        if key == "(top level)" and named:
            key, msg = named.groups()
    if err["type"] == "extra_forbidden":
        msg = "unknown key (misspelled?)"
    elif err["type"] == "missing":
        msg = "missing required key"
    elif "input" in err and not isinstance(err["input"], (dict, list)):
        msg = f"{msg} (got {err['input']!r})"
    more = f" (+{len(exc.errors()) - 1} more)" if len(exc.errors()) > 1 else ""
    return f"{source}: {key}: {msg}{more}"


def validate(model: type, data: Dict[str, Any], source: Union[str, Path]) -> Any:
    """Validate ``data`` against ``model``; errors become one-line ConfigErrors."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(_format_validation(exc, Path(source))) from None


def load_soil(ref: Union[str, Path, Dict[str, Any]]) -> Soil:
    """A soil by name (``configs/soils/NAME.yaml``), by path, or from a mapping."""
    holder = {"soil": ref if not isinstance(ref, Path) else str(ref)}
    _resolve_named(holder, "soil", "soils", Path("<soil>"))
    return validate(Soil, holder["soil"], str(ref) if not isinstance(ref, dict) else "<soil>")


def scenario_path(path: Union[str, Path]) -> Path:
    """``path`` if it exists, else the shipped scenario it names, so that a shipped scenario
    runs from any folder: ``rolling_ltx``, ``rolling_ltx.yaml`` and
    ``configs/scenarios/rolling_ltx.yaml`` resolve in ``CONFIG_ROOT/scenarios``."""
    p = Path(path)
    if p.exists():
        return p
    if len(p.parts) == 1:
        shipped = CONFIG_ROOT / "scenarios" / (p.name if p.suffix in (".yaml", ".yml") else f"{p.name}.yaml")
    elif p.parts[0] == "configs":
        shipped = CONFIG_ROOT.joinpath(*p.parts[1:])
    else:
        return p
    return shipped if shipped.is_file() else p


def load_scenario(path: Union[str, Path], overrides: Optional[List[str]] = None):
    """Read, override, resolve and validate a scenario file (a path, or a shipped scenario's
    name: see :func:`scenario_path`); returns (model, resolved dict)."""
    source = scenario_path(path)
    data = read_yaml(source)
    overrides = list(overrides or [])
    # whole-reference overrides (soil=NAME) first, then resolve, then keys inside them
    named = [o for o in overrides if o.split("=", 1)[0].strip() in NAMED_REFERENCES]
    apply_overrides(data, named, source)
    for key, folder in NAMED_REFERENCES.items():
        _resolve_named(data, key, folder, source)
    apply_overrides(data, [o for o in overrides if o not in named], source)
    _resolve_terrain_state(data, source)
    kind = data.get("kind")
    if kind not in SCENARIO_KINDS:
        raise ConfigError(f"{source}: kind: expected one of {', '.join(SCENARIO_KINDS)} (got {kind!r})")
    model = validate(SCENARIO_KINDS[kind], data, source)
    return model, model.model_dump(mode="json")


def precompression_stress(layer: SoilLayer) -> float:
    """sigma_pc of the layer's law, as a vertical stress (Pa): larson, where the virgin line meets
    the initial density (MODEL section 5); osullivan_robertson, where the recompression line
    through the initial state meets the VCL, 3 p_c / (1 + 2 K) (engine.reference)."""
    c = layer.compression
    if c.law == "osullivan_robertson":
        return float(reference.osr_precompression_stress(c.particle_density_kg_m3, layer.density_kg_m3, c.n_vcl,
                                                         c.lambda_vcl, c.kappa, c.horizontal_stress_ratio))
    rho_ks = reference.reference_density(c.rho_k_kg_m3, c.saturation_slope_kg_m3, layer.saturation, c.saturation_ref)
    return reference.precompression_stress(layer.density_kg_m3, rho_ks, c.index_c_kg_m3, c.sigma_k_pa)


def precompression_source(soil: Soil) -> str:
    """Where the soil's precompression stress comes from, for the compaction-risk legend:
    published compression parameters, a fit to the soil's Bekker curve, measured
    compression data, or defaults with no published value."""
    laws = {layer.compression.law for layer in soil.layers}
    cal = soil.calibration
    compression_defaults = [k for k in soil.calibration_defaults if "compression" in k or "sigma" in k
                            or "index" in k or "rho_k" in k]
    if "osullivan_robertson" in laws:
        return "published compression parameters (O'Sullivan-Robertson; see the soil's sources)"
    if cal is not None and cal.fitted == "compression":
        return f"fitted to the soil's Bekker curve ({cal.method}, {cal.date}, max error {100 * cal.max_error:.1f} %)"
    if cal is not None and cal.measured == "compression":
        return "measured compression parameters (the Bekker side was fitted to them)"
    if compression_defaults:
        names = sorted({k.split(".")[-1] for k in compression_defaults})
        return "defaulted: no published value for " + ", ".join(names)
    return "as given in the soil file (see its sources)"


def layer_of_depths(soil: Soil, depths: List[float]) -> List[int]:
    """Index of the layer holding each depth (m below the undisturbed surface)."""
    bounds, acc = [], 0.0
    for layer in soil.layers[:-1]:
        acc += layer.thickness_m
        bounds.append(acc)
    return [next((n for n, b in enumerate(bounds) if d < b), len(soil.layers) - 1) for d in depths]


def degrees(value_deg: float) -> float:
    return math.radians(value_deg)
