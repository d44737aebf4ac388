# Plate (bevameter) test: two circular plates pressed into sandy loam 11 % through
# three load cycles of rising peak pressure (ramp, hold, unload to 10 %, rest; reload).
# The simulated pressure-sinkage curves give a Bekker fit (n, k_c, k_phi) in summary.json.
kind: plate_load
description: Bevameter test, 2 plate sizes, 3 cycles, sandy loam 11 %
soil: sandy_loam_11
terrain:
  length_m: 1.2
  width_m: 1.2
  spacing_m: 0.02
  depth_m: 0.6
  cells_per_column: 24
stress:
  method: direct
  cutoff: 1.0e-3
plate:
  shape: circle
  sizes_m: [0.10, 0.15]      # plate radii (Bekker b = radius of a circular plate)
load:
  peak_pressures_pa: [60.0e3, 90.0e3, 120.0e3]
  unload_fraction: 0.1
  ramp_s: 1.0
  hold_s: 0.5
  rest_s: 0.25
dt_s: 0.02
run:
  arch: cpu
  precision: f64
