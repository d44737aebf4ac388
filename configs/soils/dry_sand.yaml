# Dry sand (Land Locomotion Laboratory), 0 % moisture.  Units: SI.
name: dry_sand
description: Dry sand (LLL), loose
sources:
  - "J. Y. Wong, Theory of Ground Vehicles, terrain table: n 1.1, k_c 0.99 kN/m^(n+1), k_phi 1528.43 kN/m^(n+2), c 1.04 kPa, phi 28 deg"
  - "Froehlich nu 4 for hard/dry soil (Soehne 1953)"
calibration_defaults:
  - layers.*.compression
  - layers.0.density_kg_m3
  - shear.janosi_kx_m   # Wong gives no K; 1-2.5 cm is typical for sand
  - shear.janosi_ky_m
layers:
  - froehlich_nu: 4
    density_kg_m3: 1550
    saturation: 0.0
    compression: {rho_k_kg_m3: 1590, sigma_k_pa: 100.0e3, index_c_kg_m3: 40, recompression_index_kg_m3: 4,
                  elastic_offset_pa: 10.0e3, saturation_slope_kg_m3: 0, saturation_ref: 0.0, tau_s: 0.02}
bekker: {n: 1.1, k_c: 0.99e3, k_phi: 1528.43e3, k0_pa_m: 0.0, au_pa_m2: 0.0}
shear: {cohesion_pa: 1040, friction_angle_deg: 28, janosi_kx_m: 0.01, janosi_ky_m: 0.01}
