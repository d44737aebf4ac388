# A rigid wheel with lugs (seed 004: "rigid tire with lugs" terrain deformation).  Units: SI.
# Geometry: the rigid 1372 x 305 mm wheel of seed 002 with 20 lugs 25 mm high, 30 mm wide
# (lug geometry is a demonstration value, not from a published test).
name: rigid_lugged
model: rigid
description: Rigid wheel 1372 x 305 mm with 20 lugs
sources:
  - "Seed 002: rigid wheel 1372 mm diameter, 305 mm wide (NSDL traction tests)"
unloaded_radius_m: 0.686
width_m: 0.305
rim_mass_kg: 60.0
masses_per_plane: 180
nodes_across: 5
lug_count: 20
lug_height_m: 0.025
lug_width_m: 0.03
