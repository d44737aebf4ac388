# Dynamic settling: the LTX tire dropped from 2 mm above sandy loam 11 % under 4 kN and
# left to come to rest (no rolling).  Shows the sinkage transient and the soil energy of
# the first loading.
kind: wheel
description: LTX tire settling under 4 kN on sandy loam 11 %
tire: michelin_ltx_at2
soil: sandy_loam_11
terrain: {length_m: 1.2, width_m: 0.8, spacing_m: 0.02, depth_m: 0.5, cells_per_column: 20}
contact: {normal_law: bekker}
coupling: {terrain: true, terrain_dt_s: 0.002}
drivers: {vertical: load, vertical_load_n: 4000.0, forward_speed_m_s: 0.0, spin: omega, wheel_omega_rad_s: 0.0}
phases:
  - {name: settle, duration_s: 0.6}
snapshot_times_s: [0.6]
run: {arch: cpu, precision: f32}
