"""Drawbar pull, torque and sinkage against slip for the rigid 1372 x 305 mm wheel on sandy loam.

    python examples/slip_sweep.py             # ~50 s; runs/examples/slip_sweep.png
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from _common import OUT, run  # noqa: E402

slips = [0.0, 0.05, 0.1, 0.2, 0.4]
rows = [run("multipass_rigid.yaml", f"sweep_s{s:g}", ["passes=1", f"drivers.slip_ratio={s}", "coupling.terrain=false",
                                                       "phases.1.duration_s=0.8", "steady_window_s=0.4",
                                                       "figures=false", "vtk=false"])["summary"] for s in slips]
fig, ax = plt.subplots(1, 3, figsize=(12, 3.6), constrained_layout=True)
for a, key, label in zip(ax, ("drawbar_pull_n", "torque_nm", "sinkage_m"),
                         ("drawbar pull [N]", "driving torque [N m]", "sinkage [m]")):
    a.plot(slips, [r[key] for r in rows], "o-")
    a.set_xlabel("slip ratio (SAE) [-]")
    a.set_ylabel(label)
    a.grid(alpha=0.3)
ax[0].set_title("rigid wheel, 4 kN, sandy loam 11 %")
fig.savefig(OUT / "slip_sweep.png", dpi=110)
for s, r in zip(slips, rows):
    print(f"slip {s:4.2f}: DP {r['drawbar_pull_n']:7.1f} N, torque {r['torque_nm']:6.1f} N m, sinkage {r['sinkage_m'] * 1e3:5.1f} mm")
