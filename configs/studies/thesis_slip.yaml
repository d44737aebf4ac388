# The thesis' slip sweep (Figs. 4-13 to 4-19): the Michelin LTX A/T2 on sandy loam (11 %
# moisture) at 2, 4 and 6 kN, slip 0 to 0.8: drawbar pull, driving torque and sinkage against
# slip, one curve per load (sweep_curves.png), drawbar pull over slip x load (sweep_map.png).
# The base is rolling_ltx_fast (the reference contact, a coarser soil update), rolled 1.2 s
# instead of 5 s: the steady means over the last 0.6 s are within the spread of the
# validation's slip case. 24 points, about 1 minute on 2 cores.
name: thesis_slip
description: LTX on sandy loam 11 %, 2/4/6 kN, slip 0-0.8
scenario: rolling_ltx_fast
set:
  phases.1.duration_s: 1.2
  steady_window_s: 0.6
  snapshot_times_s: []
axes:
  - key: drivers.vertical_load_n
    name: vertical_load_n
    values: [2000.0, 4000.0, 6000.0]
  - key: drivers.slip_ratio
    values: [0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8]
