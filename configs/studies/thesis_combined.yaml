# The thesis' combined sweep (Figs. 4-25, 4-26): slip angle 0, 5 and 10 deg against slip
# 0 to 0.6, the LTX at 4 kN on sandy loam 11 %: drawbar pull, torque, sinkage and lateral
# force against slip, one curve per slip angle (sweep_curves.png); drawbar pull over slip x
# slip angle (sweep_map.png). 15 points.
name: thesis_combined
description: LTX on sandy loam 11 %, 4 kN, slip angle 0/5/10 deg x slip 0-0.6
scenario: rolling_ltx_fast
set:
  phases.1.duration_s: 1.2
  steady_window_s: 0.6
  snapshot_times_s: []
axes:
  - key: drivers.slip_angle_deg
    values: [0.0, 5.0, 10.0]
  - key: drivers.slip_ratio
    values: [0.0, 0.1, 0.2, 0.4, 0.6]
