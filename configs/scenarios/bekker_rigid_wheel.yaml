# Validation case: the rigid 1372 x 305 mm wheel rolling at zero slip on a pure Bekker
# soil (no subsoil grid, shear off: c = 0, phi = 0 in effect), so that only the front
# half of the rim bears on unrutted soil.  Its steady sinkage is compared with Bekker's
# closed form z0 = [3 W / ((3 - n)(k_c + b k_phi) sqrt(D))]^(2 / (2n + 1)) in
# `terratire validate`.  The unloading line is vertical (no rebound) so the rear
# half carries nothing, as the closed form assumes (unloading: plastic).
kind: wheel
description: Rigid wheel, pure Bekker soil, zero slip (closed-form sinkage check)
tire: rigid_1372x305
soil: sandy_loam_11
terrain: {length_m: 3.0, width_m: 0.6, spacing_m: 0.02, depth_m: 0.5, cells_per_column: 10, origin_m: [-0.6, -0.3]}
contact: {normal_law: bekker, unloading: plastic, shear: false, bulldozing: false}
coupling: {terrain: false, terrain_dt_s: 0.002}
drivers: {vertical: load, vertical_load_n: 4000.0, spin: slip_ratio, slip_ratio: 0.0}
phases:
  - {name: settle, duration_s: 0.5, drivers: {forward_speed_m_s: 0.0}}
  - {name: roll, duration_s: 1.5, drivers: {forward_speed_m_s: 1.0}}
steady_window_s: 0.5
run: {arch: cpu, precision: f64}
