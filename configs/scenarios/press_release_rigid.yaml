# Seed 004's first demonstration: a rigid tire pressed 5 in (127 mm) into the soil and
# released.  Penalty contact into the compacting terrain (one soil): the
# column densities, the surface and the deformation energy record the imprint; after
# release the surface keeps the plastic part of the rut.
kind: wheel
description: Rigid wheel pressed 127 mm into Norfolk sandy loam and released
tire: rigid_1372x305
soil: norfolk_sandy_loam
terrain: {length_m: 1.6, width_m: 0.8, spacing_m: 0.02, depth_m: 0.6, cells_per_column: 24}
contact: {normal_law: penalty, penalty_stiffness_pa_m: 2.0e6, penalty_damping_pa_s_m: 2.0e4, shear: false}
coupling: {terrain: true, terrain_dt_s: 0.002}
drivers: {vertical: height, forward_speed_m_s: 0.0, spin: omega, wheel_omega_rad_s: 0.0, height_approach_m_s: 0.1}
start_clearance_m: 0.0
phases:
  - {name: press, duration_s: 1.6, drivers: {height_m: 0.559}}
  - {name: release, duration_s: 0.6, drivers: {height_m: 0.75}}
snapshot_times_s: [1.6]
run: {arch: cpu, precision: f32}
