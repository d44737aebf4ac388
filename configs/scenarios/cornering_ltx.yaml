# Steady rolling with a slip angle and camber: LTX tire, sandy loam 11 %, 4 kN, 1 m/s,
# 10 % slip, 10 deg slip angle, 2 deg camber.  Lateral force, aligning moment and the
# outer sidewall's bulldozing appear in timeseries.csv.
kind: wheel
description: LTX tire cornering, 10 deg slip angle, 2 deg camber
tire: michelin_ltx_at2
soil: sandy_loam_11
terrain: {length_m: 3.0, width_m: 1.2, spacing_m: 0.02, depth_m: 0.5, cells_per_column: 20, origin_m: [-0.6, -0.6]}
contact: {normal_law: bekker}
coupling: {terrain: true, terrain_dt_s: 0.002}
drivers: {vertical: load, vertical_load_n: 4000.0, spin: slip_ratio, slip_ratio: 0.1, slip_angle_deg: 10.0, camber_deg: 2.0}
phases:
  - {name: settle, duration_s: 0.3, drivers: {forward_speed_m_s: 0.0, slip_ratio: 0.0}}
  - {name: roll, duration_s: 1.5, drivers: {forward_speed_m_s: 1.0}}
snapshot_times_s: [1.8]
run: {arch: cpu, precision: f32}
