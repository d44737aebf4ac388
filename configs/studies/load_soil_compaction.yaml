# Load x soil compaction study: the LTX at 10 % slip, 2 to 6 kN, on three soils. Per point the
# largest density increase and the depth down to which the peak vertical stress exceeds 1.1 x
# the precompression stress (results.csv, sweep_risk.png), and the sinkage and drawbar pull
# against the load, one curve per soil (sweep_curves.png). The soil's column grid is the
# reference one (20 mm, 0.5 m in 20 cells), updated every 10 ms. 9 points; every soil is a
# static signature of its own, so each worker compiles once per soil.
name: load_soil_compaction
description: LTX, 10 % slip, 2/4/6 kN on sandy loam 11 %, silt loam and clay loam
scenario: rolling_ltx_fast
set:
  terrain.cells_per_column: 20
  phases.1.duration_s: 1.2
  steady_window_s: 0.6
  snapshot_times_s: []
axes:
  - key: soil
    values: [sandy_loam_11, silt_loam, clay_loam]
  - key: drivers.vertical_load_n
    name: vertical_load_n
    values: [2000.0, 4000.0, 6000.0]
