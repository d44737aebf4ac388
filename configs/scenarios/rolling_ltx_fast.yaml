# The reference rolling case (rolling_ltx.yaml) with a soil update that runs faster than
# real time on a 2-core CPU: the same 20 mm columns, 0.5 m deep in 10 cells (50 mm) instead
# of 20, updated every 10 ms (10 mm of travel at 1 m/s) instead of 2 ms (the influence
# cutoff, 1e-2, is the reference's fast-update bands' own, stress.fast_cutoff; the cutoff
# below holds it where the update is exact).  The tire, the contact (and its Bekker
# memory on the 20 mm columns) and the drivers are the reference ones, so drawbar pull,
# torque and sinkage are the reference values (the terrain is not fed back); only the soil
# maps are coarser.
# README "Performance" gives the speed and how far the soil results move.
kind: wheel
description: LTX tire, sandy loam 11 %, 4 kN, 1 m/s, 10 % slip (fast soil update)
tire: michelin_ltx_at2
soil: sandy_loam_11
terrain:
  length_m: 6.0
  width_m: 1.0
  spacing_m: 0.02
  depth_m: 0.5
  cells_per_column: 10
  origin_m: [-0.8, -0.5]
stress:
  cutoff: 1.0e-2
contact:
  normal_law: bekker
  shear: true
  bulldozing: true
coupling:
  terrain: true
  terrain_dt_s: 0.01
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
