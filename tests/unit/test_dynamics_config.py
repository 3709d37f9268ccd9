"""Config sections of the dynamics, the sledge's specs (skisim.cases.turn), api.run("turn"),
the MJCF export."""

import math

import mujoco
import pytest

from skisim import api
from skisim.cases.turn import sledge_specs
from skisim.io.config import load_config
from skisim.specs import SpecError

BASE = {"ski": {"preset": "carver170"}, "snow": {"preset": "seed001"}}


def test_turn_keys_resolve_to_specs():
    cfg = load_config({"ski": {"preset": "carver170", "EI_scale": 0.5},
                       "snow": {"preset": "seed001"},
                       "scenario": {"edge_angle": "55 deg", "v0": "5 m/s",
                                    "start_angle_deg": 39, "duration": "2 s"},
                       "slope": {"inclination": "20 deg"},
                       "sledge": {"mass": "80 kg", "drag_area": 0.3}}, command="turn")
    s = sledge_specs(cfg)
    assert s["scenario"].edge_angle == pytest.approx(math.radians(55))
    assert s["scenario"].v0 == 5.0 and s["scenario"].stiffness_scale == 1.0
    real = api.build_ski(load_config(BASE, command="turn"))
    assert list(s["ski"].EI) == list(real.EI * 0.5) and list(s["ski"].GJ) == list(real.GJ)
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
    xml = api.mjcf(cfg)
    model = mujoco.MjModel.from_xml_string(xml)
    assert model.nv == 6 + 2 * 2 * 18       # free frame + two 19-segment skis, 2 hinges/joint


def test_scenario_stiffness_scale_is_a_deprecated_alias_of_the_ski_EI_scale():
    legacy = load_config({**BASE, "scenario": {"stiffness_scale": 2.0}}, command="turn")
    with pytest.warns(DeprecationWarning, match="scenario. stiffness_scale is deprecated"):
        old = sledge_specs(legacy)
    new = sledge_specs(load_config({"ski": {"preset": "carver170", "EI_scale": 2.0},
                                    "snow": {"preset": "seed001"}}, command="turn"))
    assert list(old["ski"].EI) == list(new["ski"].EI) and list(old["ski"].GJ) == list(new["ski"].GJ)
    assert old["scenario"] == new["scenario"] and old["scenario"].stiffness_scale == 1.0
    # an unset alias stays out of the resolved config
    assert "stiffness_scale" not in load_config(BASE, command="turn")["scenario"]


def test_scenario_stiffness_factors_in_the_specs_warn():
    from skisim.specs import TurnScenario
    from skisim.specs.skier import SequenceScenario

    with pytest.warns(DeprecationWarning, match="TurnScenario.stiffness_scale"):
        TurnScenario(stiffness_scale=0.5)
    with pytest.warns(DeprecationWarning, match="SequenceScenario.stiffness_scale_GJ"):
        SequenceScenario(stiffness_scale_GJ=1.2)
