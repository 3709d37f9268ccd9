"""``skisim calibrate``: the calibrated [ski.table] config runs through the other commands;
bad CSV input exits 2 naming the row and the column."""

import json

from cli.clihelpers import EXAMPLES

from skisim import api
from skisim.io.config import load_config

CSV = EXAMPLES / "measurements_synthetic.csv"
SKI = EXAMPLES / "bench_xt165.toml"


def test_calibrate_out_and_bench_round_trip(cli, tmp_path):
    status, out, _ = cli("calibrate", CSV, "--ski", SKI, "--out", tmp_path)
    assert status == 0 and "regularisation" in out
    calibrated = tmp_path / "calibrated_ski.toml"
    cfg = load_config(calibrated)
    assert "table" in cfg["ski"]
    assert api.build_ski(cfg).name == "xt165-calibrated"
    summary = json.loads((tmp_path / "calibration.json").read_text())
    assert summary["EI_regularisation"] > 0 and len(summary["GJ_seen"]) == 41
    for name in ("calibration.png", "residuals.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    _, original, _ = cli("bench", SKI, "--json")
    status, fitted, _ = cli("bench", calibrated, "--json")
    assert status == 0
    original, fitted = json.loads(original), json.loads(fitted)
    for key in ("center_stiffness_N_per_m", "forebody_stiffness_N_per_m",
                "afterbody_torsion_N_m_per_rad"):
        assert abs(fitted[key] / original[key] - 1) < 0.01
    assert fitted["clamp_xi_m"] == original["clamp_xi_m"]


def test_calibrate_bad_csv(cli, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("test,load_xi_m,load,station_xi_m,value\n"
                   "three_point,0.7,100,0.7,0.01\n"
                   "three_point,0.7,lots,0.7,0.01\n")
    status, _, err = cli("calibrate", bad, "--ski", SKI)
    assert status == 2
    assert err.startswith("error: bad.csv row 3, column load = 'lots'")
    bad.write_text("test,where,load,station_xi_m,value\n")
    status, _, err = cli("calibrate", bad, "--ski", SKI)
    assert status == 2 and "header" in err
    status, _, err = cli("calibrate", tmp_path / "missing.csv", "--ski", SKI)
    assert status == 2 and "file not found" in err
