"""Carving curve: the same numbers as single pressure solves, Howe's radius, the CLI's keys."""

import json
import math

import numpy as np
import pytest
from cli.clihelpers import EXAMPLES

from skisim.construction import ski_preset
from skisim.data import snow_preset
from skisim.specs import SpecError, StaticLoad
from skisim.statics import pressure_summary, solve_pressure
from skisim.workbench.carve import DEFAULT_EDGE_ANGLES_DEG, carving_curve


def test_default_angles():
    assert len(DEFAULT_EDGE_ANGLES_DEG) == 16
    assert DEFAULT_EDGE_ANGLES_DEG[0] == 5.0 and DEFAULT_EDGE_ANGLES_DEG[-1] == 80.0


def test_curve_equals_single_solves():
    ski, snow = ski_preset("xt165"), snow_preset("hard")
    curve = carving_curve(ski, snow, Fz=2000.0, My=20.0, edge_angles_deg=[20.0, 58.0])
    for i, angle in enumerate((20.0, 58.0)):
        single = pressure_summary(solve_pressure(ski, snow, StaticLoad(
            Fz=2000.0, My=20.0, edge_angle=math.radians(angle))))
        for key in ("Mx_Nm", "peak_pressure_Pa", "carved_radius_m", "contact_area_m2"):
            assert curve[key][i] == single[key]
        assert curve["howe_radius_m"][i] == pytest.approx(
            ski.sidecut_radius * math.cos(math.radians(angle)), rel=1e-9)
    assert curve["carved_radius_m"][1] < curve["carved_radius_m"][0]


@pytest.mark.parametrize("angles", [[0.0], [90.0], [], [float("nan")]])
def test_bad_angles(angles):
    with pytest.raises(SpecError):
        carving_curve(ski_preset("xt165"), snow_preset("hard"), 2000.0, edge_angles_deg=angles)


def test_carve_cli_json_and_out(cli, tmp_path):
    status, out, _ = cli("carve", EXAMPLES / "seed000_pressure.toml", "--json",
                         "--edge-angles-deg", "30", "60", "--out", tmp_path)
    assert status == 0
    curve = json.loads(out)
    for key in ("edge_angle_deg", "carved_radius_m", "howe_radius_m", "Mx_Nm",
                "peak_pressure_Pa"):
        assert len(curve[key]) == 2
    assert np.all(np.diff(curve["Mx_Nm"]) > 0)
    assert (tmp_path / "carve.png").stat().st_size > 10_000
    assert json.loads((tmp_path / "carve.json").read_text())["edge_angle_deg"] == [30.0, 60.0]


def test_carve_cli_bad_angle_exit_2(cli):
    status, _, err = cli("carve", EXAMPLES / "seed000_pressure.toml", "--edge-angles-deg", "95")
    assert status == 2 and err.startswith("error: edge_angles_deg")
