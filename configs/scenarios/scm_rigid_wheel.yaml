# The Project Chrono SCM comparison case (issue 14, item 5): a rigid wheel without the
# subsoil, so that users can time the same case in SCM on their own machines.
# Rigid smooth wheel R 0.330 m, b 0.212 m, 3000 N (weight included), 1 m/s, on SCM's
# demo soil (configs/soils/scm_demo_soil.yaml: Kphi 2e6, Kc 0, n 1.1, c 0, phi 30 deg,
# K 0.01 m) over a 20 mm grid; no subsoil stress or compaction (coupling.terrain false),
# no bulldozing (SCM's bulldozing flow is off by default).
#
# Slip.  The SCM case is specified at (omega R - V) / V = 0.1, i.e. omega R = 1.1 V.
# terratire's slip_ratio is SAE's s = (omega R - V) / max(|omega R|, |V|) (MODEL 2.3),
# which for a driven wheel is (omega R - V) / (omega R) = 0.1 V / 1.1 V = 1/11:
# slip_ratio 0.0909091 holds omega = V / (R (1 - s)) = 1.1 V / R, the same spin.
#
# Timing: `terratire bench rolling --cases scm` (perf/bench_rolling.py) reports its steady
# wall/sim and first interval; SCM's own timers (GetTimerTotal) give the other side.
kind: wheel
description: Rigid wheel 330 x 212 mm, 3 kN, 1 m/s, SCM slip 0.1 (SAE 1/11), SCM demo soil, no subsoil (the Chrono SCM comparison case)
tire:
  name: scm_rigid_330x212
  model: rigid
  description: Rigid smooth wheel, radius 330 mm, 212 mm wide (the SCM comparison case)
  sources:
    - "Issue 14, item 5: the Chrono SCM comparison case, R 0.330 m, b 0.212 m"
    - "rim_mass_kg: a demonstration value; the vertical driver holds the total load (weight included) at 3000 N"
  unloaded_radius_m: 0.33
  width_m: 0.212
  rim_mass_kg: 30.0
  masses_per_plane: 104          # nodes around the rim: 19.9 mm apart, one per 20 mm column
  nodes_across: 5
soil: scm_demo_soil
terrain: {length_m: 3.0, width_m: 0.6, spacing_m: 0.02, depth_m: 0.5, cells_per_column: 10, origin_m: [-0.5, -0.3]}
contact: {normal_law: bekker, unloading: wong, shear: true, bulldozing: false}
coupling: {terrain: false, terrain_dt_s: 0.002}
drivers: {vertical: load, vertical_load_n: 3000.0, spin: slip_ratio, slip_ratio: 0.0909091}
phases:
  - {name: settle, duration_s: 0.3, drivers: {forward_speed_m_s: 0.0, slip_ratio: 0.0}}
  - {name: roll, duration_s: 2.0, drivers: {forward_speed_m_s: 1.0}}
steady_window_s: 1.0
run: {arch: cpu, precision: f32}
