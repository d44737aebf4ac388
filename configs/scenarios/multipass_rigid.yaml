# Multi-pass: the rigid 1372 x 305 mm wheel rolls three times over the same track on
# sandy loam 11 % (Bekker with Wong's unloading/reloading line, 10 % slip).  Later passes
# reload the rut along the stiff reloading line: they sink less and pull more
# (thesis Fig. 4-29).  summary.json lists the steady means of every pass.
kind: wheel
description: Rigid wheel, three passes, 10 % slip, sandy loam 11 %
tire: rigid_1372x305
soil: sandy_loam_11
terrain: {length_m: 3.0, width_m: 0.6, spacing_m: 0.02, depth_m: 0.5, cells_per_column: 20, origin_m: [-0.9, -0.3]}
contact: {normal_law: bekker}
coupling: {terrain: true, terrain_dt_s: 0.002}
drivers: {vertical: load, vertical_load_n: 4000.0, spin: slip_ratio, slip_ratio: 0.1}
phases:
  - {name: settle, duration_s: 0.3, drivers: {forward_speed_m_s: 0.0, slip_ratio: 0.0}}
  - {name: roll, duration_s: 1.2, drivers: {forward_speed_m_s: 1.0}}
passes: 3
steady_window_s: 0.6
run: {arch: cpu, precision: f32}
