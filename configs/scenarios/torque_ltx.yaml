# Driving-torque mode: the spin is free and 400 N m drives the LTX tire at a carriage
# speed of 1 m/s on sandy loam 11 % under 4 kN; the slip ratio is an output.
kind: wheel
description: LTX tire driven by 400 N m at 1 m/s
tire: michelin_ltx_at2
soil: sandy_loam_11
terrain: {length_m: 3.0, width_m: 1.0, spacing_m: 0.02, depth_m: 0.5, cells_per_column: 20, origin_m: [-0.6, -0.5]}
contact: {normal_law: bekker}
coupling: {terrain: true, terrain_dt_s: 0.002}
drivers: {vertical: load, vertical_load_n: 4000.0}
phases:
  - {name: settle, duration_s: 0.3, drivers: {forward_speed_m_s: 0.0, spin: omega, wheel_omega_rad_s: 0.0}}
  - {name: drive, duration_s: 1.5, drivers: {forward_speed_m_s: 1.0, spin: torque, driving_torque_nm: 400.0}}
run: {arch: cpu, precision: f32}
