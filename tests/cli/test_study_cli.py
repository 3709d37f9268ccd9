"""``skisim study`` and ``skisim plot`` on the example statics sweep, in-process via cli.main."""

import json
from pathlib import Path

import pytest
import xarray as xr

from skisim.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
STUDY = EXAMPLES / "study_pressure.toml"


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("study") / "sweep"
    assert main(["study", str(STUDY), "--out", str(out), "--workers", "0", "--no-progress"]) == 0
    return out


def test_example_study_writes_dataset_and_csv(study_dir):
    with xr.open_dataset(study_dir / "study.nc") as ds:
        assert ds.sizes["case"] == 9
        assert list(ds["load.Fz"].values[::3]) == [1500.0, 2000.0, 2500.0]  # "1.5 kN" -> SI
        assert ds["load.Fz"].attrs["units"] == "N"
        assert set(ds["case_status"].values) == {"ok"}
        peak = ds["peak_pressure_Pa"].values.reshape(3, 3)
        assert (peak[:, 1:] > peak[:, :-1]).all()  # stiffer snow, higher peak pressure
        assert ds.attrs["skisim_version"]
    lines = (study_dir / "study.csv").read_text().splitlines()
    assert len(lines) == 10


def test_rerun_uses_the_cache_and_prints_one_json_object(study_dir, capsys):
    assert main(["study", str(STUDY), "--out", str(study_dir), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["n_cases"] == 9 and summary["n_cached"] == 9 and summary["n_computed"] == 0


def test_unknown_override_key_exits_2_and_lists_valid_keys(tmp_path, capsys):
    out = tmp_path / "bad"
    code = main(["study", str(STUDY), "--out", str(out), "--set", "load.Fzz=2"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("error: load.Fzz") and "valid keys: load.Fz" in err
    assert "Traceback" not in err
    assert not out.exists()  # nothing ran, nothing written


def test_unknown_axis_key_in_study_file_exits_2_before_running(tmp_path, capsys):
    study = tmp_path / "bad.toml"
    study.write_text(f'command = "pressure"\nbase = "{EXAMPLES / "seed000_pressure.toml"}"\n'
                     '[axes]\n"load.Fz" = [1500, 2000]\n"snow.kk" = [1e8]\n')
    code = main(["study", str(study), "--out", str(tmp_path / "o"), "--workers", "0"])
    err = capsys.readouterr().err
    assert code == 2 and "snow.kk" in err and "valid keys: snow.preset" in err
    assert not (tmp_path / "o").exists()


def test_unknown_study_name_lists_builtin_studies(capsys):
    assert main(["study", "seed999-table9"]) == 2
    assert "seed001-table1" in capsys.readouterr().err


def test_failures_are_listed_in_the_summary(tmp_path, capsys):
    study = tmp_path / "fail.toml"
    # a negative normal force is a load the config accepts but the statics cannot carry
    study.write_text(f'command = "pressure"\nbase = "{EXAMPLES / "seed000_pressure.toml"}"\n'
                     '[axes]\n"load.Fz" = [2000, -500]\n')
    code = main(["study", str(study), "--out", str(tmp_path / "o"), "--workers", "0",
                 "--no-progress"])
    out = capsys.readouterr().out
    with xr.open_dataset(tmp_path / "o" / "study.nc") as ds:
        status = list(ds["case_status"].values)
    assert code == 3  # some cases failed: documented in docs/studies.md
    assert status == ["ok", "failed"]
    assert "Failed cases (1):" in out and "case 1 (load.Fz=-500)" in out


def test_plot_draws_heat_maps_and_lines(study_dir, capsys):
    # two metrics keep the test fast; the report test draws every metric
    assert main(["plot", str(study_dir), "--json", "--metric", "peak_pressure_Pa",
                 "--metric", "carved_radius_m"]) == 0
    figures = [Path(p) for p in json.loads(capsys.readouterr().out)["figures"]]
    names = {p.name for p in figures}
    assert any(n.startswith("heatmap_load_Fz_snow_k") for n in names)
    assert any(n.startswith("lines_snow_k") for n in names)
    assert all(p.stat().st_size > 1000 and p.read_bytes()[:4] == b"\x89PNG" for p in figures)


def test_plot_rejects_unknown_metric(study_dir, capsys):
    assert main(["plot", str(study_dir), "--metric", "nonsense"]) == 2
    assert "peak_pressure_Pa" in capsys.readouterr().err


def test_plot_needs_a_study_dir(tmp_path, capsys):
    assert main(["plot", str(tmp_path)]) == 2
    assert "study.nc" in capsys.readouterr().err
