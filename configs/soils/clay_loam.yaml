# Clay loam: North Gower clayey loam (Wong), 46 % moisture.  Units: SI.
name: clay_loam
description: North Gower clayey loam, 46 % moisture
sources:
  - "J. Y. Wong, Theory of Ground Vehicles, terrain table: n 0.73, k_c 41.6 kN/m^(n+1), k_phi 2471 kN/m^(n+2), c 6.1 kPa, phi 26.6 deg"
  - "Compression index C within the clay-loam range 31-43 kg/m^3 per decade (Larson et al. 1980, converted at 100 kPa)"
  - "Froehlich nu 6 for soft/wet soil (Soehne 1953)"
calibration_defaults:
  - layers.*.compression.rho_k_kg_m3
  - layers.*.compression.recompression_index_kg_m3
  - layers.*.compression.tau_s
  - layers.0.density_kg_m3
  - shear.janosi_kx_m
  - shear.janosi_ky_m
layers:
  - froehlich_nu: 6
    density_kg_m3: 1300
    saturation: 0.8
    compression: {rho_k_kg_m3: 1318, sigma_k_pa: 100.0e3, index_c_kg_m3: 37, recompression_index_kg_m3: 4,
                  elastic_offset_pa: 10.0e3, saturation_slope_kg_m3: 0, saturation_ref: 0.8, tau_s: 0.2}
bekker: {n: 0.73, k_c: 41.6e3, k_phi: 2471.0e3, k0_pa_m: 0.0, au_pa_m2: 0.0}
shear: {cohesion_pa: 6100, friction_angle_deg: 26.6, janosi_kx_m: 0.025, janosi_ky_m: 0.025}
