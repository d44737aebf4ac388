"""ParaView export: soil fields as VTK ImageData (.vti), tire frames as PolyData (.vtp) + .pvd.

Written with pyevtk (a maintained VTK XML writer, binary appended data) rather than
hand-made XML.  The soil image uses the undeformed grid (cell heights h0; the surface
drop is a field, ``surface_drop`` per column repeated down the column), x along the
track, z up from the grid bottom, so ParaView's slices and thresholds work directly.
The tire frames are the node clouds of the contact snapshots with pressure and shear
per node, and a ``.pvd`` collection that ParaView animates by time.
"""
from __future__ import annotations

from pathlib import Path
from typing import Dict, List

import numpy as np

SOIL_ARRAYS = {  # vti name: fields.npz key
    "density": "density", "density_change": "density_change", "sigma_z_max": "sigma_z_max",
    "energy": "energy", "energy_plastic": "energy_plastic", "power": "power",
}


def _cell_array(a: np.ndarray) -> np.ndarray:
    """(nx, ny, nz) with k = 0 at the top -> VTK cell order with z up, Fortran-contiguous."""
    return np.asfortranarray(a[:, :, ::-1].astype(np.float64))


def write_soil_vti(path: Path, fields: Dict[str, np.ndarray]) -> Path:
    """Soil cell fields of a run's fields.npz as one .vti (returns the file written)."""
    from pyevtk.hl import imageToVTK

    path = Path(path)
    ox, oy, base = (float(v) for v in fields["grid_origin"])
    spacing = tuple(float(v) for v in fields["grid_spacing"])
    cell = {name: _cell_array(fields[key]) for name, key in SOIL_ARRAYS.items() if key in fields}
    if "surface_height" in fields:
        top = base + fields["density"].shape[2] * spacing[2]
        drop = np.repeat((top - fields["surface_height"])[:, :, None], fields["density"].shape[2], axis=2)
        cell["surface_drop"] = _cell_array(drop)
    out = imageToVTK(str(path.with_suffix("")), origin=(ox, oy, base), spacing=spacing, cellData=cell)
    return Path(out)


def write_tire_vtp(path: Path, pos: np.ndarray, point_data: Dict[str, np.ndarray]) -> Path:
    """One tire frame: nodes as vertices with point data (scalars (N,) or vectors (N, 3))."""
    from pyevtk.hl import _addDataToFile, _appendDataToFile
    from pyevtk.vtk import VtkFile, VtkPolyData

    path = Path(path)
    x, y, z = (np.ascontiguousarray(pos[:, c], dtype=np.float64) for c in range(3))
    n = x.size
    data = {}
    for key, arr in point_data.items():
        arr = np.asarray(arr, dtype=np.float64)
        data[key] = tuple(np.ascontiguousarray(arr[:, c]) for c in range(arr.shape[1])) if arr.ndim == 2 \
            else np.ascontiguousarray(arr)
    connectivity = np.arange(n, dtype="int32")
    offsets = np.arange(1, n + 1, dtype="int32")
    w = VtkFile(str(path.with_suffix("")), VtkPolyData)
    w.openGrid()
    w.openPiece(npoints=n, nverts=n)
    w.openElement("Points")
    w.addData("points", (x, y, z))
    w.closeElement("Points")
    w.openElement("Verts")
    w.addData("connectivity", connectivity)
    w.addData("offsets", offsets)
    w.closeElement("Verts")
    _addDataToFile(w, cellData=None, pointData=data)
    w.closePiece()
    w.closeGrid()
    w.appendData((x, y, z))
    w.appendData(connectivity).appendData(offsets)
    _appendDataToFile(w, cellData=None, pointData=data)
    w.save()
    return Path(w.getFileName())


def write_tire_frames(folder: Path, snapshots: Dict[str, np.ndarray], stem: str = "tire") -> List[Path]:
    """Every contact snapshot as ``<stem>_NNNN.vtp`` plus ``<stem>.pvd`` (time = t_s)."""
    from pyevtk.vtk import VtkGroup

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    group = VtkGroup(str(folder / stem))
    written = []
    tau = snapshots["tau"]
    for k, t in enumerate(snapshots["t_s"]):
        shear = np.zeros((tau.shape[1], 3))
        shear[:, :2] = tau[k]
        f = write_tire_vtp(folder / f"{stem}_{k:04d}.vtp", snapshots["pos"][k],
                           {"pressure": snapshots["pressure"][k], "shear_stress": shear})
        group.addFile(filepath=f.name, sim_time=float(t))
        written.append(f)
    group.save()
    written.append(folder / f"{stem}.pvd")
    return written


def export_run(run_dir: Path) -> List[Path]:
    """``soil.vti`` and the tire frames of a finished run directory.

    The files are written into a temporary folder inside the run directory and renamed
    into place only when all of them are complete, so an interrupted export never leaves
    a half-written file or clobbers a good one.
    """
    import os
    import shutil
    import tempfile

    run_dir = Path(run_dir)
    with np.load(run_dir / "fields.npz") as f:
        fields = {k: f[k] for k in f.files}
    tmp = Path(tempfile.mkdtemp(dir=run_dir, prefix=".vtk-"))
    try:
        made = []
        if "density" in fields:
            made.append(write_soil_vti(tmp / "soil.vti", fields))
        snap = run_dir / "contact_snapshots.npz"
        if snap.is_file():
            with np.load(snap) as f:
                made += write_tire_frames(tmp, {k: f[k] for k in f.files})
        out = []
        for p in made:
            os.replace(p, run_dir / p.name)
            out.append(run_dir / p.name)
        return out
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
