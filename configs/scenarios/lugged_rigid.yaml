# A rigid wheel with 20 lugs (25 mm) rolling at 20 % slip on sandy loam 11 %: the lugs
# leave periodic imprints in the rut map and make the drawbar pull ripple.
kind: wheel
description: Rigid wheel with lugs, 20 % slip, sandy loam 11 %
tire: rigid_lugged
soil: sandy_loam_11
terrain: {length_m: 3.0, width_m: 0.6, spacing_m: 0.02, depth_m: 0.5, cells_per_column: 20, origin_m: [-0.9, -0.3]}
contact: {normal_law: bekker}
coupling: {terrain: true, terrain_dt_s: 0.002}
drivers: {vertical: load, vertical_load_n: 4000.0, spin: slip_ratio, slip_ratio: 0.2}
phases:
  - {name: settle, duration_s: 0.3, drivers: {forward_speed_m_s: 0.0, slip_ratio: 0.0}}
  - {name: roll, duration_s: 1.5, drivers: {forward_speed_m_s: 1.0}}
run: {arch: cpu, precision: f32}
