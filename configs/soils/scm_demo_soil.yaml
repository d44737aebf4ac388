# Project Chrono SCM's demo soil (demo_VEH_SCMTerrain_WheeledVehicle and its rigid-tire
# demos: SetSoilParameters(2e6, 0, 1.1, 0, 30, 0.01, 2e8, 3e4)), for the SCM comparison
# case configs/scenarios/scm_rigid_wheel.yaml.  Units: SI.
# Only the contact side (bekker, shear) is SCM's.  The layer below exists because every
# soil needs one: the comparison case runs without the subsoil (coupling.terrain false),
# so its compression law is never evaluated; its numbers are the dry-sand law's first
# layer (configs/soils/dry_sand.yaml, the same n 1.1), not a calibration of this soil.
name: scm_demo_soil
description: Project Chrono SCM demo soil (Kphi 2e6, Kc 0, n 1.1, c 0, phi 30 deg, K 0.01 m), contact only
sources:
- 'Project Chrono, SCMTerrain::SetSoilParameters in the vehicle demos: Bekker Kphi 2e6 N/m^(n+2), Kc 0, n 1.1; Mohr cohesion 0 Pa, friction 30 deg; Janosi shear coefficient 0.01 m; elastic stiffness 2e8 Pa/m; damping 3e4 Pa s/m'
- 'SCM''s elastic stiffness (the unloading-reloading slope, Pa/m) is taken as Wong''s unloading modulus with k0 = 2e8 Pa/m and A_u = 0; SCM''s damping (3e4 Pa s/m) has no counterpart here and is left out'
- 'SCM has one Janosi coefficient: K_x = K_y = 0.01 m'
- 'Layer: dry_sand.yaml''s first layer (Froehlich nu 4, 1550 kg/m^3, its fitted Larson line); not used while coupling.terrain is false'
calibration_defaults:
- 'layers.0 (a placeholder; the comparison case runs without the subsoil)'
layers:
- froehlich_nu: 4.0
  density_kg_m3: 1550.0
  saturation: 0.0
  compression: {rho_k_kg_m3: 1931.07, sigma_k_pa: 100000.0, index_c_kg_m3: 568.1795, recompression_index_kg_m3: 179.3533, elastic_offset_pa: 5932.518, saturation_slope_kg_m3: 0.0, saturation_ref: 0.0, tau_s: 0.02}
bekker: {n: 1.1, k_c: 0.0, k_phi: 2000000.0, k0_pa_m: 200000000.0, au_pa_m2: 0.0}
shear: {cohesion_pa: 0.0, friction_angle_deg: 30.0, janosi_kx_m: 0.01, janosi_ky_m: 0.01}
