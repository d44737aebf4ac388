# The thesis' lateral sweep (Figs. 4-23, 4-24): the LTX at 4 kN and 10 % slip on sandy loam
# 11 %, slip angle 0 to 25 deg: lateral force, drawbar pull and sinkage against the slip angle
# (sweep_curves.png). Bulldozing on the outer sidewall is on, as in cornering_ltx. 7 points.
name: thesis_lateral
description: LTX on sandy loam 11 %, 4 kN, 10 % slip, slip angle 0-25 deg
scenario: rolling_ltx_fast
set:
  phases.1.duration_s: 1.2
  steady_window_s: 0.6
  snapshot_times_s: []
axes:
  - key: drivers.slip_angle_deg
    values: [0.0, 2.5, 5.0, 10.0, 15.0, 20.0, 25.0]
