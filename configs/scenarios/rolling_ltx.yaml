# The reference rolling case: Michelin LTX A/T2 (Nm = 100 per plane) on sandy loam 11 %,
# 4 kN, settled at rest, then driven at 1 m/s and 10 % slip (SAE).  Contact: Bekker with
# Wong unloading, Janosi-Hanamoto shear, sidewall bulldozing.  The terrain grid (20 mm
# columns, 0.5 m deep in 20 cells) computes subsoil stress, compaction, energy and power
# every 2 ms from the averaged contact reactions.  One soil (coupling.surface, the default):
# the grid's surface is the contact's rut, its compaction plus the soil displaced into
# berms beside the track (summary.json: soil_balance, soil_flow_m3).
kind: wheel
description: LTX tire, sandy loam 11 %, 4 kN, 1 m/s, 10 % slip
tire: michelin_ltx_at2
soil: sandy_loam_11
terrain:
  length_m: 6.0
  width_m: 1.0
  spacing_m: 0.02
  depth_m: 0.5
  cells_per_column: 20
  origin_m: [-0.8, -0.5]
contact:
  normal_law: bekker
  shear: true
  bulldozing: true
coupling:
  terrain: true
  terrain_dt_s: 0.002
drivers:
  vertical: load
  vertical_load_n: 4000.0
  spin: slip_ratio
  slip_ratio: 0.1
phases:
  - name: settle
    duration_s: 0.3
    drivers: {forward_speed_m_s: 0.0, slip_ratio: 0.0}
  - name: roll
    duration_s: 5.0
    drivers: {forward_speed_m_s: 1.0}
snapshot_times_s: [5.0]
run:
  arch: cpu
  precision: f32
