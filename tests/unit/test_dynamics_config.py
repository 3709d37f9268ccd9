"""Config sections of the dynamics, api.run("turn"), the MJCF export."""

import math

import mujoco
import pytest

from skisim import api
from skisim.dynamics.run import sledge_mjcf, specs_from_config
from skisim.io.config import load_config
from skisim.specs import SpecError

BASE = {"ski": {"preset": "carver170"}, "snow": {"preset": "seed001"}}


def test_turn_keys_resolve_to_specs():
    cfg = load_config({**BASE, "scenario": {"edge_angle": "55 deg", "v0": "5 m/s",
                                            "start_angle_deg": 39, "duration": "2 s",
                                            "stiffness_scale": 0.5},
                       "slope": {"inclination": "20 deg"},
                       "sledge": {"mass": "80 kg", "drag_area": 0.3}}, command="turn")
    s = specs_from_config(cfg)
    assert s["scenario"].edge_angle == pytest.approx(math.radians(55))
    assert s["scenario"].v0 == 5.0 and s["scenario"].stiffness_scale == 0.5
    assert s["slope"].inclination == pytest.approx(math.radians(20))
    assert s["sledge"].mass == 80.0 and s["sledge"].drag_area == 0.3
    assert s["snow"].mu0 == 0.07 and s["snow"].mu1 == 0.0


def test_bad_turn_input_names_the_field():
    with pytest.raises(SpecError, match="scenario.edge_angle"):
        load_config({**BASE, "scenario": {"edge_angle": "95 deg"}}, command="turn")
    with pytest.raises(SpecError, match="scenario.model"):
        load_config({**BASE, "scenario": {"model": "bobsleigh"}}, command="turn")
    # each model rejects the other's keys, naming the field
    with pytest.raises(SpecError, match="scenario.edge_angle.*skier"):
        load_config({**BASE, "scenario": {"model": "skier", "edge_angle": "30 deg"}},
                    command="turn")
    with pytest.raises(SpecError, match="scenario.first_turn.*sledge"):
        load_config({**BASE, "scenario": {"first_turn": "right"}}, command="turn")


def test_scenario_defaults_follow_the_model():
    sledge = load_config(BASE, command="turn")["scenario"]
    assert (sledge["duration"], sledge["v0"]) == (7.5, 1.0)
    skier = load_config({**BASE, "scenario": {"model": "skier"}}, command="turn")["scenario"]
    assert (skier["duration"], skier["v0"], skier["first_turn"]) == (13.0, 6.0, "left")
    assert "edge_angle" not in skier


def test_api_run_turn_returns_summary_and_dataset():
    cfg = {**BASE, "scenario": {"duration": 0.3}}
    summary, ds = api.run("turn", cfg)
    for key in ("turn_radius_m", "howe_radius_m", "howe_radius_penetration_m",
                "mean_penetration_m", "max_penetration_m", "final_speed_m_s", "simulated_s",
                "wall_time_s", "status"):
        assert key in summary
    assert summary["status"] == "completed"
    assert summary["simulated_s"] == pytest.approx(0.3, abs=0.011)
    assert 0 < summary["mean_penetration_m"] < 0.02
    for name, var in ds.data_vars.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name
    assert set(ds["penetration"].dims) == {"time", "ski", "xi"}


def test_mjcf_export_compiles_again():
    cfg = load_config(BASE, command="model")
    xml = sledge_mjcf(cfg)
    model = mujoco.MjModel.from_xml_string(xml)
    assert model.nv == 6 + 2 * 2 * 18       # free frame + two 19-segment skis, 2 hinges/joint
