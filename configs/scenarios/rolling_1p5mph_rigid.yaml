# Seed 004's second demonstration: the rigid tire settles under load at near-zero slip
# and then rolls forward at 1.5 mph (0.6706 m/s), penalty contact into the compacting
# terrain (coupling.surface one_soil: the tire presses into the grid's surface).
kind: wheel
description: Rigid wheel settling, then rolling at 1.5 mph, Norfolk sandy loam
tire: rigid_1372x305
soil: norfolk_sandy_loam
terrain: {length_m: 3.0, width_m: 0.8, spacing_m: 0.02, depth_m: 0.6, cells_per_column: 24, origin_m: [-0.9, -0.4]}
contact: {normal_law: penalty, penalty_stiffness_pa_m: 2.0e6, penalty_damping_pa_s_m: 2.0e4}
coupling: {terrain: true, terrain_dt_s: 0.002}
drivers: {vertical: load, vertical_load_n: 5800.0, spin: slip_ratio, slip_ratio: 0.01}
phases:
  - {name: settle, duration_s: 0.5, drivers: {forward_speed_m_s: 0.0, slip_ratio: 0.0}}
  - {name: roll, duration_s: 2.0, drivers: {forward_speed_m_s: 0.6706}}
run: {arch: cpu, precision: f32}
