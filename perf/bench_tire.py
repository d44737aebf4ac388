"""Tire sub-step benchmark: microseconds per sub-step of the 3-layer tire, one CPU thread.

Cases (issue 3): the calibrated Michelin LTX A/T2 with Nm = 72, 100 and 200 masses per
plane, f32 and f64, (a) in free flight (elements, rim, integration only) and (b) settled
3 cm into sandy loam 11 % with Bekker contact, Janosi shear and bulldozing at every node
(the rolling runs' inner loop).  Also reports each tire's largest stable dt and the
real-time cost it implies at the wheel runs' default dt (0.8 of the limit): us per
sub-step / dt = wall/sim of the tire alone.  The limit is the wheel runs' own
(engine.simulation.tire_time_step: with the stiffest contact the soil offers a node), in
both rows.  (Before the ring was integrated implicitly the
limit was the ring damper's, 1.2e-4 s at Nm = 100, whatever the ground.)  On CUDA both step kernels are timed: the
serial one (one GPU thread) and the block one (kernel_tire_substeps_block, the default
there), so the table shows what the block buys.

    python -m terratire.perf.bench_tire [--nm 72 100 200] [--precision f32 f64] [--steps 20000]
"""
from __future__ import annotations

import argparse
from pathlib import Path

from .common import best_time, print_table, write_results


def time_case(nm: int, precision: str, contact: bool, steps: int, threads: int = 1, arch: str = "cpu",
              kernel: str = "serial"):
    from ..engine import backend
    from ..engine.config import ContactOptions, TerrainGrid, load_soil, read_yaml, validate
    from ..engine.config import TireSpec
    from ..engine.contact import SoilContact
    from types import SimpleNamespace

    from ..engine.simulation import DEFAULT_DT_FRACTION, soil_contact_ground
    from ..engine.tire import Tire, stable_time_step

    backend.init(arch, threads, precision)
    data = read_yaml(Path(__file__).resolve().parent.parent / "configs/tires/michelin_ltx_at2.yaml")
    data["masses_per_plane"] = nm
    spec = validate(TireSpec, data, "michelin_ltx_at2.yaml")
    tire = Tire(spec, ground=None, step_kernel=kernel)
    soil = load_soil("sandy_loam_11")
    # the wheel runs' limit on this soil (engine.simulation.tire_time_step: the stiffest
    # contact the soil offers a node), in free flight too, so that the rows compare
    limit = stable_time_step(spec, soil_contact_ground(spec, SimpleNamespace(contact=ContactOptions(), soil=soil)))
    dt = DEFAULT_DT_FRACTION * limit             # the wheel runs' default sub-step
    if contact:
        grid = TerrainGrid(length_m=2.0, width_m=1.0, spacing_m=0.02, depth_m=0.5, cells_per_column=1)
        tire.attach_soil(SoilContact(spec, tire.pos.shape[0], soil, ContactOptions(), grid))
        tire.place(height=spec.unloaded_radius_m - 0.03, velocity=(1.0, 0.0, 0.0),
                   omega=(0.0, 1.1 / spec.unloaded_radius_m, 0.0))
        tire.hold([1, 1, 1, 1, 1, 1], [1.0, 0.0, 0.0, 0.0, 1.1 / spec.unloaded_radius_m, 0.0])
    else:
        tire.gravity[None] = [0.0, 0.0, 0.0]
        tire.place(height=2.0, velocity=(1.0, 0.0, 0.0))
    tire.step(100, dt, ground=contact)          # compile
    backend.sync()
    best = best_time(lambda: tire.step(steps, dt, ground=contact)) / steps
    n_contact = int((tire.soil_contact.pressure.to_numpy() > 0).sum()) if contact else 0
    return {"nm": nm, "nodes": 3 * nm, "precision": precision, "contact": contact, "threads": threads,
            "arch": arch, "kernel": kernel, "us_per_substep": best * 1e6, "stable_dt_s": limit, "run_dt_s": dt,
            "tire_wall_per_sim": best / dt, "nodes_in_contact": n_contact}


def main(nms=(72, 100, 200), precisions=("f32", "f64"), steps=20000, out_dir=Path("perf/results"), arch="cpu"):
    kernels = ("serial", "block") if arch == "cuda" else ("serial",)
    rows = []
    for precision in precisions:
        for nm in nms:
            for contact in (False, True):
                for kernel in kernels:
                    rows.append(time_case(nm, precision, contact, steps, arch=arch, kernel=kernel))
    header = f"{'Nm':>4s} {'nodes':>5s} {'prec':4s} {'contact':7s} {'kernel':6s} {'us/substep':>10s} " \
             f"{'stable dt':>10s} {'run dt':>9s} {'wall/sim':>8s} {'in contact':>10s}"
    print_table(header, [f"{r['nm']:4d} {r['nodes']:5d} {r['precision']:4s} {'soil' if r['contact'] else 'none':7s} "
                         f"{r['kernel']:6s} "
                         f"{r['us_per_substep']:10.2f} {r['stable_dt_s']:10.3e} {r['run_dt_s']:9.2e} "
                         f"{r['tire_wall_per_sim']:8.2f} {r['nodes_in_contact']:10d}" for r in rows])
    return write_results(out_dir, "tire", rows)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nm", type=int, nargs="+", default=[72, 100, 200])
    ap.add_argument("--precision", nargs="+", default=["f32", "f64"])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--out", type=Path, default=Path("perf/results"))
    a = ap.parse_args()
    main(a.nm, a.precision, a.steps, a.out, a.arch)
