"""The course's config section, its spec and the race snow presets: pinned keys, every bad
input the course command rejects (naming the field), the rhythmic generator."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from skisim.data import snow_preset
from skisim.data.snow import RACE_SNOW_RANGE
from skisim.io.config import ConfigError, load_config
from skisim.specs import GRAVITY, SpecError
from skisim.specs.course import Course, Gate, RacerControl, rhythmic_gates

BASE = {
    "ski": {"preset": "xt165"},
    "snow": {"preset": "race"},
    "slope": {"inclination": "19 deg"},
    "course": {"v0": 10.0, "finish_x": 40.0,
               "gates": [{"x": 9.5, "y": 1.5, "pass": "right"},
                         {"x": 19.0, "y": -1.5, "pass": "left"}]},
}


def _load(**course):
    cfg = {k: dict(v) for k, v in BASE.items()}
    cfg["course"].update(course)
    return load_config(cfg, command="course")


def test_pinned_keys_resolve_in_si():
    cfg = load_config(BASE, command="course")
    assert cfg["slope"]["inclination"] == pytest.approx(math.radians(19.0))
    assert cfg["course"]["v0"] == 10.0
    assert cfg["course"]["finish_x"] == 40.0
    assert cfg["course"]["gates"][1] == {"x": 19.0, "y": -1.5, "pass": "left"}
    assert cfg["snow"]["preset"] == "race"
    # a resolved config resolves to itself
    assert load_config(cfg, command="course") == cfg


@pytest.mark.parametrize("course, field", [
    ({"gates": [{"x": 9.5, "y": 0.0, "pass": "right"}, {"x": 9.0, "y": 0.0, "pass": "left"}]},
     "course.gates[1].x"),
    ({"gates": [{"x": 9.5, "y": 0.0, "pass": "middle"}]}, "course.gates[0].pass"),
    ({"finish_x": 15.0}, "course.finish_x"),
    ({"v0": float("nan")}, "course.v0"),
    ({"gates": [{"x": float("inf"), "y": 0.0, "pass": "left"}]}, "course.gates[0].x"),
    ({"gates": [{"x": 5.0, "y": float("nan"), "pass": "left"}]}, "course.gates[0].y"),
    ({"finish_x": float("nan")}, "course.finish_x"),
    ({"finish_x": 10_000.5}, "course.finish_x"),
    ({"gates": None, "rhythm": {"gate_distance": 10.0, "offset": 4.0, "count": 1001},
      "finish_x": 9000.0}, "course.rhythm.count"),
])
def test_bad_input_names_the_field(course, field):
    with pytest.raises(ConfigError) as err:
        _load(**course)
    assert err.value.field == field


def test_gates_closer_than_a_ski_length_are_rejected_by_the_spec():
    gates = (Gate(5.0, 0.0, "left"), Gate(6.0, 0.5, "right"))
    with pytest.raises(SpecError) as err:
        Course(gates, 20.0, 10.0, min_gate_distance=1.65)
    assert err.value.field == "course.gates[1]"
    Course(gates, 20.0, 10.0, min_gate_distance=1.0)      # 1.12 m apart: allowed


def test_the_longest_course_and_rhythm_are_bounded():
    from skisim.specs.course import MAX_COURSE_LENGTH, MAX_RHYTHM_GATES

    Course((), MAX_COURSE_LENGTH, 10.0)                    # the bound itself is allowed
    with pytest.raises(SpecError) as err:
        Course((), 1e300, 10.0)
    assert err.value.field == "course.finish_x"
    rhythm = {"gate_distance": 10.0, "offset": 4.0, "count": MAX_RHYTHM_GATES}
    cfg = _load(gates=None, rhythm=rhythm, finish_x=MAX_COURSE_LENGTH)
    assert len(cfg["course"]["gates"]) == MAX_RHYTHM_GATES
    with pytest.raises(SpecError) as err:           # the generator itself, for API callers
        rhythmic_gates(10.0, 4.0, MAX_RHYTHM_GATES + 1)
    assert err.value.field == "course.rhythm.count"


def test_rhythm_generator_spacing_and_alternation():
    gates = rhythmic_gates(10.0, 3.0, 4)
    assert [g.side for g in gates] == ["right", "left", "right", "left"]
    for a, b in zip(gates, gates[1:], strict=False):
        assert math.hypot(b.x - a.x, b.y - a.y) == pytest.approx(10.0)
        assert abs(b.y - a.y) == pytest.approx(3.0)
    # a pass on the right of the pole: the pole stands right (-y) of the fall line, so the
    # path rounds each pole on its outside and a straight run down the fall line misses
    assert gates[0].y < 0 < gates[1].y
    for g in gates:
        assert g.sign * (0.0 - g.y) < 0
    cfg = _load(gates=None, rhythm={"gate_distance": 13.0, "offset": 4.0, "count": 3},
                finish_x=50.0)
    assert len(cfg["course"]["gates"]) == 3
    assert "rhythm" not in cfg["course"]
    with pytest.raises(ConfigError) as err:
        _load(gates=None, rhythm={"gate_distance": 3.0, "offset": 4.0, "count": 3})
    assert err.value.field == "course.rhythm.offset"


def test_mirrored_course_swaps_sides():
    c = Course(rhythmic_gates(10.0, 3.0, 3), 40.0, 10.0)
    m = c.mirrored()
    assert [g.y for g in m.gates] == [-g.y for g in c.gates]
    assert [g.side for g in m.gates] == ["left", "right", "left"]


def test_race_snow_presets_inside_the_sources_range():
    lo, hi = RACE_SNOW_RANGE["hardness"]
    for name in ("race", "race-soft", "race-icy"):
        snow = snow_preset(name)
        assert lo <= snow.hardness <= hi
        # race snow is harder and stronger in shear than seed 002's soft snow
        assert snow.hardness > snow_preset("soft").hardness
        assert snow.shear_strength > snow_preset("seed002-large").shear_strength


def test_racer_control_limits():
    with pytest.raises(SpecError) as err:
        RacerControl(max_edge_angle=math.radians(90.0))
    assert err.value.field == "racer.max_edge_angle"
    with pytest.raises(SpecError):
        RacerControl(control_interval=0.0)


def test_a_racer_preset_gives_its_gains_under_the_keys_given_beside_it():
    import dataclasses

    from skisim.cases.course import racer_control
    from skisim.papers.reid2020_slalom import RACER_13M

    cfg = {k: dict(v) for k, v in BASE.items()}
    cfg["racer"] = {"preset": "reid-13m", "plan_speed": "40 km/h"}
    resolved = load_config(cfg, command="course")
    assert resolved["racer"] == {"preset": "reid-13m", "plan_speed": pytest.approx(40 / 3.6)}
    control = racer_control(resolved)
    default = RacerControl()
    for field in dataclasses.fields(RacerControl):
        value = getattr(control, field.name)
        if field.name == "plan_speed":
            assert value == pytest.approx(40 / 3.6)            # the key given wins
        elif field.name in RACER_13M:
            assert value == RACER_13M[field.name], field.name
        else:
            assert value == getattr(default, field.name), field.name
    # the preset alone is the preset's gains, and no preset the defaults
    cfg["racer"] = {"preset": "reid-13m"}
    assert racer_control(load_config(cfg, command="course")) == RacerControl(**RACER_13M)
    cfg.pop("racer")
    assert racer_control(load_config(cfg, command="course")) == default


def test_an_unknown_racer_preset_names_the_field():
    cfg = {k: dict(v) for k, v in BASE.items()}
    cfg["racer"] = {"preset": "reid-12m"}
    with pytest.raises(ConfigError) as err:
        load_config(cfg, command="course")
    assert err.value.field == "racer.preset"
    assert "reid-10m" in str(err.value) and "reid-13m" in str(err.value)


@pytest.mark.parametrize("preset, example", [("reid-10m", "course_reid_10m.toml"),
                                             ("reid-13m", "course_reid_13m.toml")])
def test_each_racer_preset_is_its_example_courses_controller(preset, example):
    """``preset = NAME`` alone gives the controller of the example whose gains it names (the
    example spells them out key by key)."""
    from skisim.cases.course import racer_control

    cfg = {k: dict(v) for k, v in BASE.items()}
    cfg["racer"] = {"preset": preset}
    shipped = load_config(Path(__file__).resolve().parents[2] / "examples" / example,
                          command="course")
    assert racer_control(load_config(cfg, command="course")) == racer_control(shipped) \
        != RacerControl()


def test_turns_are_cut_at_the_commanded_edge_changes():
    import numpy as np
    import xarray as xr

    from skisim.analysis.course import course_turns

    t = np.arange(0.0, 3.0, 0.01)
    # straight for 0.5 s, a left turn (negative edges) to 1.5 s, a right turn to the end
    edge = np.where(t < 0.5, 0.0, np.where(t < 1.5, -0.8, 0.8))
    ds = xr.Dataset({
        "x": ("time", 10.0 * t), "y": ("time", np.zeros_like(t)),
        "vx": ("time", np.full_like(t, 10.0)), "vy": ("time", np.zeros_like(t)),
        "yaw": ("time", np.zeros_like(t)), "edge_cmd": ("time", edge),
        "edge_angle": (("time", "ski"), np.column_stack([edge, edge])),
        "normal_total": (("time", "ski"), np.column_stack([np.full_like(t, 300.0),
                                                           np.full_like(t, 100.0)])),
        "lateral_total": (("time", "ski"), np.zeros((t.size, 2))),
    }, coords={"time": t}, attrs={"total_mass_kg": 40.0 / GRAVITY})
    turns = course_turns(ds)
    assert [tn["direction"] for tn in turns] == ["left", "right"]
    assert turns[0]["start_s"] == pytest.approx(0.5)
    assert turns[1]["start_s"] == pytest.approx(1.5)
    # left turn: the outer ski is the right one (100 of 400 N); right turn: the left one
    assert turns[0]["outer_load_share"] == pytest.approx(0.25)
    assert turns[1]["outer_load_share"] == pytest.approx(0.75)
    assert turns[0]["max_ground_force_bw"] == pytest.approx(10.0)
    assert turns[0]["max_edge_angle_deg"] == pytest.approx(np.degrees(0.8))
    # the recorded ground force (record means) is smoothed over SMOOTH_S: a one-record spike
    # of 3600 N on 400 N counts by a fifth of it at 10 ms records
    from skisim.analysis.course import SMOOTH_S
    g = np.full_like(t, 400.0)
    g[100] += 3600.0                   # t = 1.0 s, in the left turn
    turns = course_turns(ds.assign(ground_force=("time", g)))
    n = round(SMOOTH_S / 0.01)
    assert turns[0]["max_ground_force_bw"] == pytest.approx((400.0 + 3600.0 / n) / 40.0)
    assert turns[1]["max_ground_force_bw"] == pytest.approx(10.0)
