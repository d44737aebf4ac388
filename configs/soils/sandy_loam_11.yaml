# Sandy loam at 11 % moisture (Michigan): the soil of the thesis (seed 000, Table 4-2).
# Units: SI. k_c in N/m^(n+1), k_phi in N/m^(n+2), stresses in Pa, densities in kg/m^3.
name: sandy_loam_11
description: Sandy loam, 11 % moisture content (Michigan), tilled topsoil over a firmer subsoil
sources:
  - "J. Y. Wong, Theory of Ground Vehicles, Bekker/Mohr-Coulomb table: n 0.9, k_c 52.53 kN/m^(n+1), k_phi 1127.97 kN/m^(n+2), c 4.83 kPa, phi 20 deg"
  - "E. J. Pinto, MSc thesis, Virginia Tech 2012 (seed 000), Table 4-2: the same values, K = 0.015 m, density 1258 kg/m^3"
  - "Froehlich nu 5 firm/moist, 4 hard/dry (Soehne 1953; Terranimo convention: larger nu concentrates stress)"
  - "Compression index C within the sandy-loam range 44-64 kg/m^3 per decade (Larson et al. 1980, converted at 100 kPa)"
calibration_defaults:
  - layers.*.compression.rho_k_kg_m3        # sets sigma_pc about 30 kPa (topsoil) and 100 kPa (subsoil)
  - layers.*.compression.recompression_index_kg_m3
  - layers.*.compression.elastic_offset_pa
  - layers.*.compression.saturation_slope_kg_m3
  - layers.*.compression.tau_s
  - layers.1.density_kg_m3
  - bekker.k0_pa_m
  - bekker.au_pa_m2
  - shear.janosi_ky_m
layers:
  - thickness_m: 0.25           # tilled topsoil
    froehlich_nu: 5
    density_kg_m3: 1258
    saturation: 0.35
    compression: {rho_k_kg_m3: 1284, sigma_k_pa: 100.0e3, index_c_kg_m3: 50, recompression_index_kg_m3: 5,
                  elastic_offset_pa: 10.0e3, saturation_slope_kg_m3: 0, saturation_ref: 0.35, tau_s: 0.05}
  - froehlich_nu: 4             # firmer subsoil down to the grid bottom
    density_kg_m3: 1450
    saturation: 0.40
    compression: {rho_k_kg_m3: 1450, sigma_k_pa: 100.0e3, index_c_kg_m3: 50, recompression_index_kg_m3: 5,
                  elastic_offset_pa: 10.0e3, saturation_slope_kg_m3: 0, saturation_ref: 0.40, tau_s: 0.05}
# Wong unloading k_u = k0 + A_u z_u: A_u of Wong's LETE sand (503 MN/m^4) as a calibration default
bekker: {n: 0.9, k_c: 52.53e3, k_phi: 1127.97e3, k0_pa_m: 0.0, au_pa_m2: 5.03e8}
shear: {cohesion_pa: 4830, friction_angle_deg: 20, janosi_kx_m: 0.015, janosi_ky_m: 0.015}
