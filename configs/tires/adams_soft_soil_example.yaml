# adams_soft_soil_example: calibrated by `terratire calibrate ... --line 310000 0 --loads 2000 4000 6000` (VERTICAL_STIFFNESS 310 N/mm of seed 001)
# Units: SI (m, kg, N/m).  element_scale was fitted to these rigid-ground points:
#   2000.0 N: measured 6.45 mm, model 6.83 mm
#   4000.0 N: measured 12.90 mm, model 13.08 mm
#   6000.0 N: measured 19.35 mm, model 18.85 mm
name: adams_soft_soil_example
model: lumped_3layer
description: The example tire of the Adams/Tire Soft-Soil documentation (seed 001),
  3-layer lumped-mass model
sources:
- 'Seed 001 (Adams/Tire Soft-Soil), example property file: UNLOADED_RADIUS 309.9 mm,
  WIDTH 235 mm, ASPECT_RATIO 0.45, VERTICAL_STIFFNESS 310 N/mm, NOMINAL_TIRE_LOAD
  4000 N'
- Sidewall height = ASPECT_RATIO x WIDTH = 105.75 mm, so the rim radius is 204 mm
  (a 16-inch rim)
- 'Masses (not in the file): 10 kg tire, 9 kg rim, typical of a 235/45 R16 passenger
  tire and alloy wheel'
- 'Element stiffness and damping fractions: those of the Michelin LTX A/T2 (thesis
  Table 4-1), rescaled by calibration'
unloaded_radius_m: 0.3099
width_m: 0.235
tread_height_m: 0.0105
tire_mass_kg: 10.0
rim_mass_kg: 9.0
masses_per_plane: 100
elements:
  k1: 215172.0
  k2: 248136.0
  k3: 100000.0
  k4: 248136.0
  k5: 110889.0
  k6: 500000.0
  k7: 110889.0
  k8: 1000000.0
  c_fraction:
  - 0.03
  - 0.02
  - 0.01
  - 0.01
  - 0.05
  - 0.01
  - 0.01
element_scale:
  rim: 0.0341601891427113
  ring: 0.1
  bending: 10.0
lug_count: 0
lug_height_m: 0.0
lug_width_m: 0.0
nodes_across: 3
calibration:
  method: rim element scale fitted to rigid-ground static deflections (terratire calibrate)
  loads_n:
  - 2000.0
  - 4000.0
  - 6000.0
  measured_deflection_m:
  - 0.0064516129032258064
  - 0.012903225806451613
  - 0.01935483870967742
  model_deflection_m:
  - 0.006834965202369314
  - 0.013082301264609408
  - 0.01884905609252613
  relative_error:
  - 0.05941960636724364
  - 0.013878348007229091
  - -0.026132101886150116
  iterations: 8
