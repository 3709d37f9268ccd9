"""``skisim report DIR``: one self-contained HTML file for a study directory or a run directory."""

import base64
import json
import re
from pathlib import Path

import pytest

from skisim import __version__
from skisim.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _assert_self_contained(text: str) -> None:
    assert text.startswith("<!DOCTYPE html>")
    lowered = text.lower()
    for external in ("http://", "https://", "<script", "<link", "@import", "url("):
        assert external not in lowered, external
    sources = re.findall(r"src='([^']*)'", text) + re.findall(r'src="([^"]*)"', text)
    assert sources and all(s.startswith("data:image/png;base64,") for s in sources)
    for source in sources:  # every embedded figure decodes to a PNG
        assert base64.b64decode(source.split(",", 1)[1])[:4] == b"\x89PNG"


@pytest.fixture(scope="module")
def small_study(tmp_path_factory):
    folder = tmp_path_factory.mktemp("report")
    study = folder / "fz.toml"
    study.write_text(f'command = "pressure"\nbase = "{EXAMPLES / "seed000_pressure.toml"}"\n'
                     'name = "fz-only"\n[axes]\n"load.Fz" = [1500, 2000, 2500, -500]\n')
    out = folder / "out"
    # the case with Fz < 0 fails: exit 3 (some cases failed), every result written
    assert main(["study", str(study), "--out", str(out), "--workers", "0", "--no-progress"]) == 3
    return out


def test_study_report_embeds_figures_tables_config_and_provenance(small_study, capsys):
    assert main(["report", str(small_study), "--json"]) == 0
    path = Path(json.loads(capsys.readouterr().out)["report"])
    assert path == small_study / "report.html"
    text = path.read_text()
    _assert_self_contained(text)
    assert "skisim study fz-only" in text
    assert f"<td class='text'>{__version__}</td>" in text
    assert "Heinrich" in text and "Seed 000" in text  # the seeds' references
    assert "Failed cases" in text and "class=failed" in text  # the Fz = -500 case
    assert text.count("<tr") >= 4 + 1  # one row per case in the results table
    assert "peak_pressure_Pa" in text and "&quot;load.Fz&quot;" in text  # table and study file


def test_run_report_of_a_pressure_run(tmp_path, capsys):
    run_dir = tmp_path / "run"
    assert main(["pressure", str(EXAMPLES / "seed000_pressure.toml"), "--out",
                 str(run_dir)]) == 0
    capsys.readouterr()
    target = tmp_path / "mail" / "pressure-report.html"
    assert main(["report", str(run_dir), "--out", str(target)]) == 0
    text = target.read_text()
    _assert_self_contained(text)
    assert "skisim pressure run" in text
    assert "peak_pressure_Pa" in text and "Variables in pressure.nc" in text
    assert "(this model)" in text  # seed 000 marked as the model's source


def test_run_report_draws_an_overview_when_the_run_has_no_figures(tmp_path):
    run_dir = tmp_path / "run"
    assert main(["pressure", str(EXAMPLES / "seed000_pressure.toml"), "--out",
                 str(run_dir)]) == 0
    for png in run_dir.glob("*.png"):
        png.unlink()
    assert main(["report", str(run_dir)]) == 0
    _assert_self_contained((run_dir / "report.html").read_text())


def test_report_of_a_directory_without_results_exits_2(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert "study.nc, pressure.nc or turn.nc" in capsys.readouterr().err


def test_report_tables_show_numbers_to_their_meaningful_precision(small_study):
    from skisim.report.html import _fmt, _fmt_cell

    assert _fmt(57.99999999999994) == "58" and _fmt(float("nan")) == "-"
    assert _fmt_cell("0.009808270614169452") == "0.009808" and _fmt_cell("12") == "12"
    assert _fmt_cell("") == ""
    assert main(["report", str(small_study)]) == 0
    text = (small_study / "report.html").read_text()
    cells = re.findall(r"<td[^>]*>([^<]*)</td>", text)
    numbers = [c for c in cells if re.fullmatch(r"-?[\d.]+(e[+-]\d+)?", c)]
    assert numbers and all(len(re.sub(r"e[+-]\d+$|[-.]", "", n).lstrip("0")) <= 4
                           for n in numbers), [n for n in numbers if len(n) > 10]
    # inputs, results, echoed inputs and diagnostics are separate groups of columns
    assert "results</th>" in text and "diagnostics</th>" in text
    assert text.index(">peak_pressure_Pa<") < text.index(">Fz_N<") < text.index(">iterations<")
