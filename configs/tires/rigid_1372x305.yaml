# The rigid 1372 x 305 mm wheel of seed 002 (CEL FEM study on Norfolk sandy loam).  Units: SI.
name: rigid_1372x305
model: rigid
description: Rigid smooth wheel, 1372 mm diameter, 305 mm wide
sources:
  - "Seed 002: rigid tire 1372 mm in diameter and 305 mm in width, tested at 2.9/5.8/8.7 kN and 18.5 % slip"
unloaded_radius_m: 0.686
width_m: 0.305
rim_mass_kg: 60.0
masses_per_plane: 180
nodes_across: 5
