"""Parameter sweeps from the command line (``--vary key=v1,v2,...``) and the figures of every study.

``terratire sweep SCENARIO --vary key=v1,v2 ...`` is a study (:mod:`engine.study`) whose
axes are the ``--vary`` lists: the same Dask runner, the same ``results.csv``, resume and
figures.  It also writes ``sweep.csv`` as before: the varied values and the headline
numbers of every point, in the product's order (``nan`` for a failed point).

Figures, drawn from ``results.csv`` at the end of a study and by ``terratire plot
SWEEP_DIR`` (:func:`plot_study`):

* ``sweep_curves.png``: families of curves: drawbar pull, torque and sinkage (and the
  lateral force when a slip angle is varied) against the slip ratio (else the slip angle,
  else the first numeric axis), one curve per value of the other axes;
* ``sweep_map.png``: drawbar pull over the first two numeric axes (the others at their
  first value), when there are two;
* ``sweep_risk.png``: the compaction risk of every point: its largest density increase and
  the depth down to which sigma_z / sigma_pc exceeds 1.1.

Without an output folder a ``--vary`` sweep gets a new one, ``runs/sweep_<timestamp>-<n>``,
never one an earlier sweep wrote; a study file gets ``runs/study_<name>``, so that
running it again resumes it.
"""
from __future__ import annotations

import datetime as _dt
import itertools
import sys
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from .config import ConfigError, parse_scalar
from .study import HEADLINES as STUDY_HEADLINES, plan_vary, read_results, run_study

HEADLINES = ("drawbar_pull_n", "torque_nm", "sinkage_m", "fz_n", "fy_n", "rut_depth_m", "soil_energy_j")


def parse_vary(items: Sequence[str]) -> List[Tuple[str, List]]:
    out = []
    for item in items:
        if "=" not in item:
            raise ConfigError(f"--vary {item!r}: expected dotted.key=v1,v2,...")
        key, text = item.split("=", 1)
        values = [parse_scalar(v) for v in text.split(",") if v.strip()]
        if not values:
            raise ConfigError(f"--vary {item!r}: no values after '='")
        out.append((key.strip(), values))
    return out


def default_sweep_dir(root: Path = Path("runs")) -> Path:
    """A new, empty ``root/sweep_<timestamp>-<n>`` (n from 1): made here with ``mkdir``, which
    fails on an existing folder, so two sweeps started in the same second never share one."""
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    root.mkdir(parents=True, exist_ok=True)
    for n in itertools.count(1):
        path = root / f"sweep_{stamp}-{n}"
        try:
            path.mkdir()
            return path
        except FileExistsError:
            continue


def print_progress(line: str) -> None:
    """Default progress report: stderr, flushed (a sweep's points take seconds to minutes)."""
    print(line, file=sys.stderr, flush=True)


def run_sweep(scenario: Path, vary: List[Tuple[str, List]], out: Optional[Path] = None,
              base_overrides: Sequence[str] = (), workers: Optional[int] = None, threads: Optional[int] = None,
              scheduler: Optional[str] = None, serial: bool = False, retry_failed: bool = False,
              progress: Callable[[str], None] = print_progress) -> Dict:
    """Run every point of the product of ``vary`` (see :func:`engine.study.run_study`); ``out``
    None: a new :func:`default_sweep_dir`.  Every point is validated before the first runs."""
    plan = plan_vary(scenario, vary, base_overrides)
    out = Path(out) if out is not None else default_sweep_dir()
    res = run_study(plan, out, workers=workers, threads=threads, scheduler=scheduler, serial=serial,
                    retry_failed=retry_failed, progress=progress)
    write_sweep_csv(out, plan, res["rows"])
    return res


def write_sweep_csv(out: Path, plan, rows: List[Dict[str, str]]) -> None:
    """``sweep.csv``: the varied values, then :data:`HEADLINES`, one row per point in the plan's order."""
    import csv
    import io

    from .outputs import _atomic_bytes

    by_name = {r["point"]: r for r in rows}
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([k for k, _ in plan.keys] + list(HEADLINES))
    for p in plan.points:
        r = by_name.get(p.name, {})
        ok = r.get("status") == "ok"
        w.writerow([r.get(n, "") if r else "" for _, n in plan.keys] +
                   [(r.get(h) or "nan") if ok else "nan" for h in HEADLINES])
    _atomic_bytes(out / "sweep.csv", buf.getvalue().encode())


# --------------------------------------------------------------------------- figures
def _value(text: str):
    try:
        return float(text)
    except (TypeError, ValueError):
        return text


def _axis_names(columns: List[str]) -> List[str]:
    return columns[2:columns.index(STUDY_HEADLINES[0])]


def plot_study(out: Path) -> List[str]:
    """Draw the sweep figures of a study folder from its ``results.csv``; the files written."""
    import matplotlib

    matplotlib.use("Agg")
    from .outputs import RunDirectory

    path = Path(out) / "results.csv"
    if not path.is_file():
        raise ConfigError(f"{out}: not a sweep folder (expected results.csv)")
    with open(path) as fh:
        columns = fh.readline().strip().split(",")
    rows = [r for r in read_results(path) if r["status"] == "ok"]
    if not rows:
        return []
    names = [n for n in _axis_names(columns) if n != "repeat"]
    table = [{**{n: _value(r[n]) for n in names}, **{h: _value(r[h]) for h in columns if h not in names}}
             for r in rows]
    varied = [n for n in names if len({str(t[n]) for t in table}) > 1] or names
    numeric = [n for n in varied if all(isinstance(t[n], float) for t in table)]
    x = next((n for n in numeric if "slip_ratio" in n), None) or next(
        (n for n in numeric if "slip_angle" in n), None) or (numeric[0] if numeric else varied[0])
    rd = RunDirectory(out)
    title = Path(out).name
    try:                                  # the study's own name, when its study.yaml says
        import yaml

        title = yaml.safe_load((Path(out) / "study.yaml").read_text()).get("name") or title
    except Exception:                     # no or a damaged study.yaml: the folder's name
        pass
    rd.save_figure(figure_families(table, x, [n for n in varied if n != x], title), "sweep_curves.png")
    others = [n for n in numeric if n != x]
    if others:
        rd.save_figure(figure_map(table, x, others[0], [n for n in varied if n not in (x, others[0])], title),
                       "sweep_map.png")
    if any(isinstance(t.get("max_density_increase_kg_m3"), float) for t in table):
        rd.save_figure(figure_risk(rows, title), "sweep_risk.png")
    return rd.written


def _label(name: str) -> str:
    return {"slip_ratio": "slip ratio", "slip_angle_deg": "slip angle [deg]", "vertical_load_n": "load [N]"}.get(
        name, name)


def _num(v) -> float:
    return v if isinstance(v, float) else float("nan")


def figure_families(table: List[Dict], x: str, group_by: List[str], title: str):
    """Drawbar pull, torque, sinkage (and Fy when a slip angle is swept) against ``x``, one
    curve per combination of ``group_by`` (repeats averaged)."""
    import matplotlib.pyplot as plt

    panels = [("drawbar_pull_n", "drawbar pull [N]", 1.0), ("torque_nm", "driving torque [N m]", 1.0),
              ("sinkage_m", "sinkage [mm]", 1e3)]
    if any("slip_angle" in n for n in [x] + group_by):
        panels.append(("fy_n", "lateral force Fy [N]", 1.0))
    fig, axes = plt.subplots(1, len(panels), figsize=(4.3 * len(panels), 3.8), constrained_layout=True)
    groups: Dict = {}
    for t in table:
        groups.setdefault(tuple(t[n] for n in group_by), []).append(t)
    for group, pts in sorted(groups.items(), key=lambda g: [str(v) for v in g[0]]):
        xs = sorted({p[x] for p in pts}, key=lambda v: (not isinstance(v, float), v if isinstance(v, float) else 0,
                                                         str(v)))
        label = ", ".join(f"{_label(n)} = {v:g}" if isinstance(v, float) else f"{_label(n)} = {v}"
                          for n, v in zip(group_by, group)) or None
        for ax, (key, _, scale) in zip(axes, panels):
            ys = [np.nanmean([_num(p[key]) for p in pts if p[x] == v]) * scale for v in xs]
            ax.plot(range(len(xs)) if not all(isinstance(v, float) for v in xs) else xs, ys, "o-", label=label)
            if not all(isinstance(v, float) for v in xs):
                ax.set_xticks(range(len(xs)), [str(v) for v in xs])
    for ax, (_, lab, _) in zip(axes, panels):
        ax.set_xlabel(_label(x))
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
        if len(groups) > 1:
            ax.legend(fontsize=7)
    axes[0].set_title(f"sweep {title}", fontsize=9)
    return fig


def figure_map(table: List[Dict], x: str, y: str, fixed: List[str], title: str, key: str = "drawbar_pull_n"):
    """``key`` over ``x`` and ``y``, the other varied axes at their first value."""
    import matplotlib.pyplot as plt

    first = {n: sorted({str(t[n]) for t in table})[0] for n in fixed}
    pts = [t for t in table if all(str(t[n]) == first[n] for n in fixed)]
    xs, ys = sorted({t[x] for t in pts}), sorted({t[y] for t in pts})
    grid = np.full((len(ys), len(xs)), np.nan)
    for t in pts:
        grid[ys.index(t[y]), xs.index(t[x])] = _num(t[key])
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    mesh = ax.pcolormesh(xs, ys, grid, shading="nearest", cmap="viridis")
    for j, yv in enumerate(ys):
        for i, xv in enumerate(xs):
            if np.isfinite(grid[j, i]):
                ax.text(xv, yv, f"{grid[j, i]:.0f}", ha="center", va="center", fontsize=7, color="w")
    fig.colorbar(mesh, ax=ax, label="drawbar pull [N]")
    ax.set_xlabel(_label(x))
    ax.set_ylabel(_label(y))
    ax.set_title(f"sweep {title}" + (": " + ", ".join(f"{n} = {v}" for n, v in first.items()) if first else ""),
                 fontsize=9)
    return fig


def figure_risk(rows: List[Dict[str, str]], title: str):
    """Per point: the largest density increase, and the depth down to which the peak vertical
    stress exceeds 1.1 x the precompression stress (Terranimo's high-risk class)."""
    import matplotlib.pyplot as plt

    names = [r["point"] for r in rows]
    rho = [_num(_value(r["max_density_increase_kg_m3"])) for r in rows]
    depth = [_num(_value(r["risk_depth_m"])) * 1e3 for r in rows]
    fig, axes = plt.subplots(2, 1, figsize=(max(6.4, 0.28 * len(rows) + 2), 6.0), sharex=True,
                             constrained_layout=True)
    idx = np.arange(len(rows))
    axes[0].bar(idx, rho, color="tab:brown")
    axes[0].set_ylabel("largest density\nincrease [kg/m^3]")
    axes[1].bar(idx, depth, color="tab:red")
    axes[1].set_ylabel("depth where\nsigma_z / sigma_pc > 1.1 [mm]")
    if len(rows) <= 60:
        axes[1].set_xticks(idx, names, rotation=90, fontsize=6)
    else:
        axes[1].set_xlabel("point (order of results.csv)")
    for ax in axes:
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_title(f"compaction risk per point, sweep {title}", fontsize=9)
    return fig
