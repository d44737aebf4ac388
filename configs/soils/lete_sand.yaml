# LETE sand (Wong; also Project Chrono's SCM vehicle demo, n 0.793, K 0.012 m).  Units: SI.
name: lete_sand
description: LETE sand
sources:
  - "J. Y. Wong, Theory of Ground Vehicles, terrain table: n 0.79, k_c 102 kN/m^(n+1), k_phi 5301 kN/m^(n+2), c 1.3 kPa, phi 31.1 deg"
  - "Project Chrono SCM vehicle demo parameter set: Janosi K 0.012 m"
calibration_defaults:
  - layers.*.compression
  - layers.0.density_kg_m3
  - shear.janosi_ky_m
layers:
  - froehlich_nu: 4
    density_kg_m3: 1600
    saturation: 0.05
    compression: {rho_k_kg_m3: 1630, sigma_k_pa: 100.0e3, index_c_kg_m3: 40, recompression_index_kg_m3: 4,
                  elastic_offset_pa: 10.0e3, saturation_slope_kg_m3: 0, saturation_ref: 0.05, tau_s: 0.02}
bekker: {n: 0.79, k_c: 102.0e3, k_phi: 5301.0e3, k0_pa_m: 0.0, au_pa_m2: 0.0}
shear: {cohesion_pa: 1300, friction_angle_deg: 31.1, janosi_kx_m: 0.012, janosi_ky_m: 0.012}
