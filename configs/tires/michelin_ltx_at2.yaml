# Michelin LTX A/T2 235/85R16: the 3-layer lumped-mass tire of the thesis (seed 000, Table 4-1).
# Units: SI (m, kg, N/m).  The thesis notes its element values are whole-tire values that
# "must be divided by the number of masses in contact"; terratire instead multiplies them
# by element_scale, which `terratire calibrate` fits to the measured rigid-ground curve
# F = 215174 d - 192.64 N (thesis Fig. 3-19).
name: michelin_ltx_at2
model: lumped_3layer
description: Michelin LTX A/T2 235/85R16, 3-layer lumped-mass model
sources:
  - "E. J. Pinto, MSc thesis, Virginia Tech 2012 (seed 000), Table 4-1: masses, geometry, k1..k8, damping fractions"
  - "Damping: c1 0.03 k1, c2 0.02 k2, c3 0.01 k3, c4 0.01 k4, c5 0.05 k5, c6 0.01 k6, c7 0.01 k7 (the thesis pairs names loosely; the table is kept as printed)"
unloaded_radius_m: 0.3937
width_m: 0.2362
tread_height_m: 0.0135
tire_mass_kg: 19.83
rim_mass_kg: 11.52
masses_per_plane: 100
elements:
  k1: 215172.0
  k2: 248136.0
  k3: 1.0e5
  k4: 248136.0
  k5: 110889.0
  k6: 5.0e5
  k7: 110889.0
  k8: 1.0e6
  c_fraction: [0.03, 0.02, 0.01, 0.01, 0.05, 0.01, 0.01]
# fitted by engine.calibrate.calibrate_tire to F = 215174 d - 192.64 N at 5128 and 11022 N:
# model 24.94 / 51.06 mm against 24.73 / 52.12 mm measured (+0.8 %, -2.0 %)
# lateral (k7) is not determined by the vertical curve; at the rim scale the tire is so
# soft sideways that its lateral force never levels off with slip angle (thesis Fig. 4-23
# does); at the ring scale it saturates at the soil's shear limit beyond ~15 deg.
element_scale: {rim: 0.01240358594450403, ring: 0.1, bending: 10.0, lateral: 0.1}
