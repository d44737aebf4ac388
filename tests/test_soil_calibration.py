"""One soil (MODEL 5c): the grid's plate test against the soil's Bekker curve, and `terratire calibrate soil`."""
import numpy as np
import pytest

from terratire.cli import main
from terratire.engine.config import load_soil
from terratire.engine import soil_calibration as scal

# between the fit pressures of the shipped sandy_loam_11 (30, 40, 50, ..., 150 kPa), never on them
BETWEEN_PA = [37.5e3, 48e3, 82.5e3, 97.5e3, 112.5e3, 142.5e3]


def bekker_closed_form(n, k_c, k_phi, b, p):
    """float64 NumPy statement of Bekker's law p = (k_c / b + k_phi) z^n, solved for z (m)."""
    return np.power(np.asarray(p, dtype=np.float64) / (k_c / b + k_phi), 1.0 / n)


def _shipped_sandy_between_fit_points():
    soil = load_soil("sandy_loam_11")
    cal = soil.calibration
    assert cal is not None and cal.fitted == "compression" and cal.measured == "bekker"
    assert not any(abs(p - q) < 1.0 for p in BETWEEN_PA for q in cal.fit_pressures_pa)
    grid = {"spacing_m": cal.grid_spacing_m, "depth_m": cal.grid_depth_m,
            "cells_per_column": cal.grid_cells_per_column}
    path = scal.PlatePath(soil, (0.10, 0.20), BETWEEN_PA, grid)
    z = path.sinkage(soil)                                  # engine.plate.run_plate
    bk = soil.bekker
    err = np.array([z[i] / bekker_closed_form(bk.n, bk.k_c, bk.k_phi, b, BETWEEN_PA) - 1.0
                    for i, b in enumerate(path.sizes)])
    return soil, grid, err


@pytest.mark.slow
def test_shipped_sandy_loam_within_5_percent_between_the_fit_points(ti64):
    """Issue 13: the grid's own plate test follows the file's Bekker curve within 5 % at
    b 0.1 and 0.2 m, checked at pressures that were not fitted, against Bekker's closed form."""
    soil, grid, err = _shipped_sandy_between_fit_points()
    assert np.all(np.abs(err) < 0.05), err
    assert np.all(np.abs(err) <= soil.calibration.max_error + 1e-3), err     # the file's record holds
    # the plate of plate_load.yaml (b = 0.15 m) was not fitted: the size effect holds between the sizes
    bk = soil.bekker
    z15 = scal.PlatePath(soil, (0.15, 0.20), [60e3, 120e3], grid).sinkage(soil)[0]
    assert np.all(np.abs(z15 / bekker_closed_form(bk.n, bk.k_c, bk.k_phi, 0.15, [60e3, 120e3]) - 1.0) < 0.05)


def test_shipped_sandy_loam_fit_stays_physical():
    """The fitted file, read on its own: the surface layer's Froehlich nu inside Soehne's
    3-6 and recorded as fitted; no layer's virgin line above the file's density cap (its
    calibration.method) at the largest fit pressure; the recorded points are Bekker's law."""
    import re

    soil = load_soil("sandy_loam_11")
    cal = soil.calibration
    assert any(k.endswith(".froehlich_nu") for k in cal.parameters)
    lo, hi = scal.NU_BOUNDS
    assert 3.0 <= lo and hi <= 6.0
    n_sub = scal.surface_sublayers(soil)
    assert n_sub >= 8 and all(lo <= L.froehlich_nu <= hi for L in soil.layers[:n_sub])
    cap = float(re.search(r"at most ([0-9.]+) kg/m\^3 below the largest fit pressure", cal.method).group(1))
    assert cap <= 2100.0
    p_max = max(cal.fit_pressures_pa)
    for L in soil.layers:
        c = L.compression
        rho = c.rho_k_kg_m3 + c.index_c_kg_m3 * np.log10(p_max / c.sigma_k_pa)
        assert rho <= cap * 1.001, (L, rho)
    bk = soil.bekker
    for pt in cal.points:
        zb = bekker_closed_form(bk.n, bk.k_c, bk.k_phi, pt.plate_size_m, pt.pressure_pa)
        assert pt.bekker_sinkage_m == pytest.approx(zb, rel=1e-6)
        assert pt.error == pytest.approx(pt.grid_sinkage_m / zb - 1.0, abs=1e-6)
    assert cal.max_error <= 0.05


def test_nu_search_candidates_and_surface_nu(repo):
    assert scal.nu_candidates(5.0) == [3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0]
    assert scal.nu_candidates(7.0) == [3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0]      # clipped to the bounds
    assert scal.nu_candidates(4.2, (3.0, 5.0)) == pytest.approx([3.2, 3.7, 4.2, 4.7])
    base = scal.split_surface_layer(load_soil(repo / "configs/soils/clay_loam.yaml"))
    n_sub = scal.surface_sublayers(base)
    out = scal.with_surface_nu(base, 5.5)
    assert [L.froehlich_nu for L in out.layers[:n_sub]] == [5.5] * n_sub
    assert [L.froehlich_nu for L in out.layers[n_sub:]] == [L.froehlich_nu for L in base.layers[n_sub:]]


@pytest.mark.slow   # a whole fit or two plate tests: the full tier
def test_reused_terrain_gives_the_fresh_plate_run(ti64, repo):
    """PlatePath keeps one compiled Terrain and swaps the soil in (apply_soil): the same
    sinkage as engine.plate.run_plate on a Terrain built for that soil."""
    from terratire.engine.plate import run_plate

    base = scal.split_surface_layer(load_soil(repo / "configs/soils/clay_loam.yaml"))
    other = scal.CompressionParameters(base).soil_for(scal.CompressionParameters(base).start())
    path = scal.PlatePath(base, (0.1, 0.2), [50e3, 100e3], {"depth_m": 0.3, "cells_per_column": 12})
    path.sinkage(base)
    reused = path.sinkage(other)
    fresh = run_plate(path.scenario.model_copy(update={"soil": other}))
    z = np.array([[c["max_sinkage_m"] for c in pl["cycles"]] for pl in fresh["summary"]["plates"]])
    assert reused == pytest.approx(z, rel=1e-12)
    assert np.all(np.abs(reused / path.sinkage(base) - 1.0) > 0.1)     # and the swap did change the soil


# One fit iteration per stage at nu 6 and 5.5, and four fit pressures, not the default 13:
# a plate run loads one staircase step per fit pressure, and the fit has fewer residuals, so
# it takes 135 plate runs in about 42 s instead of about 200 in 1.5-3.5 min; the check's 25
# pressures still read every point between (largest error 5.2 % on 2026-12-23).
@pytest.mark.slow
def test_calibrate_soil_command_writes_a_loadable_soil(repo, tmp_path, capsys):
    out = tmp_path / "sandy.yaml"
    rc = main(["calibrate", "soil", str(repo / "configs/soils/sandy_loam_11.yaml"), "--out", str(out),
               "--iterations", "1", "--max-density", "2100", "--threads", "2",
               "--pressures", "30000", "70000", "110000", "150000"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "largest error" in text and str(out) in text
    soil = load_soil(out)
    cal = soil.calibration
    assert cal.fitted == "compression" and cal.measured == "bekker" and cal.date
    assert len(cal.points) == 2 * len(scal.CHECK_PRESSURES_PA) and any(p.fit for p in cal.points)
    assert cal.max_error == pytest.approx(max(abs(p.error) for p in cal.points))
    assert cal.max_error < 0.07                     # a calibrated file starts where its fit ended
    assert any(k.endswith(".froehlich_nu") for k in cal.parameters) and "nu searched" in cal.method
    assert any(s.startswith("Fitted by terratire calibrate soil") for s in soil.sources)
    assert not any("rho_k" in k for k in soil.calibration_defaults)
    assert out.read_text().startswith("# ")


@pytest.mark.slow   # a whole fit or two plate tests: the full tier
def test_calibrate_soil_fit_bekker_reverse_direction(repo, tmp_path, capsys):
    out = tmp_path / "silt.yaml"
    rc = main(["calibrate", "soil", "silt_loam", "--fit", "bekker", "--out", str(out), "--threads", "2"])
    assert rc == 0
    soil = load_soil(out)
    assert soil.calibration.fitted == "bekker" and soil.calibration.measured == "compression"
    assert len(soil.calibration.points) == 2 * len(scal.CHECK_PRESSURES_PA) and soil.calibration.date
    assert any(s.startswith("Fitted by terratire calibrate soil --fit bekker") for s in soil.sources)
    assert soil.layers == load_soil("silt_loam").layers           # the measured side is untouched
    assert soil.bekker.n > 0 and soil.bekker.k_phi > 0
    assert "bekker fitted" in capsys.readouterr().out


@pytest.mark.parametrize("key,needle", [
    (None, "unknown soil"),
    ("layers.0.compression.saturation_slope_kg_m3", "saturation_slope_kg_m3: Input should be a finite number"),
    ("bekker.n", "bekker.n"),
])
def test_calibrate_soil_bad_input_is_one_line_exit_2(tmp_path, capsys, key, needle):
    import yaml

    src = tmp_path / "soil.yaml"
    if key is None:
        src = "loamy_moon"
    else:
        data = load_soil("clay_loam").model_dump(exclude_none=True)
        *head, last = key.split(".")
        node = data
        for part in head:
            node = node[int(part)] if part.isdigit() else node[part]
        node[last] = float("nan")
        src.write_text(yaml.safe_dump(data))
    out = tmp_path / "out.yaml"
    rc = main(["calibrate", "soil", str(src), "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and needle in err and "Traceback" not in err
    assert not out.exists()


def test_tire_calibrate_form_still_parses():
    from terratire.cli import build_parser

    args = build_parser().parse_args(["calibrate", "t.yaml", "--points", "2000:0.0065", "--out", "o.yaml"])
    assert args.command == "calibrate" and str(args.tire) == "t.yaml"
