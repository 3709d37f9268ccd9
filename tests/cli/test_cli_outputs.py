"""What the output commands write: ``--json`` is one JSON object and nothing else."""

import json

import pytest
from cli.clihelpers import EXAMPLES


def test_ski_json_writes_no_figure_unless_out_is_given(cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    status, out, err = cli("ski", "--json")
    assert status == 0, err
    assert json.loads(out)["name"] == "xt165"
    assert not list(tmp_path.iterdir())                 # nothing in the current directory
    status, out, _ = cli("ski", "--json", "--out", tmp_path / "figs")
    assert status == 0 and json.loads(out)["name"] == "xt165"
    assert (tmp_path / "figs" / "ski.png").stat().st_size > 10_000


def test_ski_table_writes_its_figure_into_the_current_directory(cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    status, out, _ = cli("ski")
    assert status == 0 and "figure: ski.png" in out
    assert (tmp_path / "ski.png").is_file()


def test_model_json_is_one_object_with_the_mjcf_and_its_size(cli):
    mujoco = pytest.importorskip("mujoco")
    status, out, err = cli("model", EXAMPLES / "seed001_sledge.toml", "--json")
    assert status == 0, err
    summary = json.loads(out)                           # raises on raw XML
    assert summary["mjcf"].lstrip().startswith("<mujoco")
    model = mujoco.MjModel.from_xml_string(summary["mjcf"])
    assert summary["bodies"] == model.nbody - 1         # without the world body
    assert summary["dofs"] == model.nv and summary["joints"] == model.njnt
    assert summary["bytes"] == len(summary["mjcf"])


def test_model_json_with_mjcf_file_names_the_file(cli, tmp_path):
    target = tmp_path / "m" / "sledge.xml"
    status, out, err = cli("model", EXAMPLES / "seed001_sledge.toml", "--mjcf", target, "--json")
    assert status == 0, err
    summary = json.loads(out)
    assert summary["mjcf_path"] == str(target) and "mjcf" not in summary
    assert target.read_text().startswith("<mujoco")
