# Static load test on rigid ground (thesis section 3.4, Fig. 3-19): the rim of the
# calibrated Michelin LTX A/T2 is pressed vertically onto a flat rigid plane at the two
# measured loads until at rest.  summary.json compares the deflections with the measured
# line F = 215174 d - 192.64 N (24.73 mm at 5128 N, 52.12 mm at 11022 N).
kind: static_load
description: Michelin LTX A/T2 on rigid ground, thesis loads 5128 N and 11022 N
tire: michelin_ltx_at2
loads_n: [5128.0, 11022.0]
measured_deflection_m: [0.024727, 0.052119]
ground:
  stiffness_n_m: 2.0e6
  damping_n_s_m: 300.0
  friction: 0.8
run:
  arch: cpu
  precision: f64
