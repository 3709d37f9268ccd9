"""The validation's slalom-course cells (Reid et al. 2020): their numbers are the course run's,
and a run that does not finish fails the field criteria with the reason."""

import copy
import math

import pytest

from skisim.papers.reid2020_slalom import COURSE_CONFIGS, PUBLISHED
from skisim.validation.course import COURSE_STUDY, course_case, course_cell_group


def _record(**changes):
    record = {"status": "finished", "message": "finished at 9.10 s", "gates_passed": 10,
              "gate_count": 10, "course_time_s": 9.1, "mean_min_radius_m": 4.1,
              "mean_max_edge_angle_deg": 60.0, "later_turn_count": 8}
    record.update(changes)
    return record


def _by_quantity(cells):
    return {c["quantity"]: c for c in cells}


def test_a_finished_run_is_judged_against_the_fields_mean_plus_minus_two_sd():
    cells = _by_quantity(course_cell_group(_record(), 10.0, 4.0))
    (edge, edge_sd), (radius, radius_sd) = PUBLISHED[10.0]
    r = cells["min radius, mean of turns 2.."]
    assert r["paper"] == pytest.approx([radius - 2 * radius_sd, radius + 2 * radius_sd])
    assert r["model"] == 4.1 and r["agrees"] is True and r["error"] == 0.0
    e = cells["max edge angle, mean of turns 2.."]
    assert e["paper"] == pytest.approx([edge - 2 * edge_sd, edge + 2 * edge_sd])
    assert e["agrees"] is False                       # 60 deg lies below 65.7 - 3.4 deg
    assert e["error"] == pytest.approx(100 * (60.0 - (edge - 2 * edge_sd)) / (edge - 2 * edge_sd))
    assert cells["outcome"]["agrees"] is True and cells["gates passed"]["agrees"] is True


def test_an_unfinished_run_fails_the_field_criteria_with_the_reason():
    cells = _by_quantity(course_cell_group(
        _record(status="fallen", message="off balance at 1.46 s", gates_passed=1,
                course_time_s=math.nan), 10.0, 4.0))
    r = cells["min radius, mean of turns 2.."]
    assert r["agrees"] is False                      # 4.1 m lies inside the range: criterion failed
    assert "fallen" in r["note"] and "off balance at 1.46 s" in r["note"]
    assert cells["outcome"]["agrees"] is False and cells["outcome"]["model"] == "fallen"
    assert cells["gates passed"]["agrees"] is False
    assert cells["gates passed"]["error"] == pytest.approx(-90.0)


def test_no_turn_after_the_first_is_a_failed_cell_without_a_value():
    cells = _by_quantity(course_cell_group(
        _record(mean_min_radius_m=math.nan, mean_max_edge_angle_deg=math.nan,
                later_turn_count=0), 13.0, 5.0))
    for quantity in ("min radius, mean of turns 2..", "max edge angle, mean of turns 2.."):
        c = cells[quantity]
        assert c["agrees"] is False and math.isnan(c["model"]) and math.isnan(c["error"])
        assert "no turn after the first" in c["note"]


def test_the_study_runs_both_shipped_courses():
    import skisim.io.course_config  # noqa: F401
    from skisim.cases.course import course_specs
    from skisim.io.config import load_config
    from skisim.studies.spec import load_study, resolve_cases

    study = load_study(copy.deepcopy(COURSE_STUDY))
    assert [c["course.rhythm.gate_distance"] for c in study.cases] == sorted(COURSE_CONFIGS)
    for case in study.cases:
        own = COURSE_CONFIGS[case["course.rhythm.gate_distance"]]["course"]
        assert case["course.finish_x"] == own["finish_x"]
        assert case["course.rhythm.offset"] == own["rhythm"]["offset"]
    # every case, resolved as the study runs it, is its shipped course, the controller's
    # gains included (the 13 m course's own, the 10 m course's defaults), bit for bit
    resolved = resolve_cases(study)
    for case, config in zip(study.cases, resolved, strict=True):
        own = copy.deepcopy(COURSE_CONFIGS[case["course.rhythm.gate_distance"]])
        a, b = course_specs(config), course_specs(load_config(own, command="course"))
        assert a["control"] == b["control"] and a["course"] == b["course"]
    assert resolved[1]["racer"]["max_roll_acceleration"] == 45.0


@pytest.mark.slow
def test_the_cells_numbers_are_the_course_runs():
    import skisim.io.course_config  # noqa: F401
    from skisim.cases.course import run_course
    from skisim.io.config import load_config

    cfg = copy.deepcopy(COURSE_CONFIGS[10.0])
    cfg["course"].update({"finish_x": 40.0, "duration": 2.5,
                          "rhythm": {"gate_distance": 10.0, "offset": 4.0, "count": 3}})
    record = course_case("course", copy.deepcopy(cfg))
    summary, _ = run_course(load_config(cfg, command="course"))
    cells = _by_quantity(course_cell_group(record, 10.0, 4.0))
    assert cells["outcome"]["model"] == summary["status"]
    assert cells["gates passed"]["model"] == summary["gates_passed"]
    assert cells["gates passed"]["paper"] == summary["gate_count"] == 3
    later = summary["turns"][1:]
    for quantity, key, per_turn in (
            ("min radius, mean of turns 2..", "mean_min_radius_m", "min_radius_m"),
            ("max edge angle, mean of turns 2..", "mean_max_edge_angle_deg",
             "max_edge_angle_deg")):
        model = cells[quantity]["model"]
        if later:
            assert model == pytest.approx(sum(t[per_turn] for t in later) / len(later),
                                          rel=1e-12)
            assert model == pytest.approx(summary[key], rel=1e-12)
        else:
            assert math.isnan(model) and summary[key] is None
        assert f"{len(later)} turn(s) after the first" in cells[quantity]["note"]
        assert cells[quantity]["agrees"] is (summary["status"] == "finished" and bool(later)
                                             and cells[quantity]["error"] == 0.0)


@pytest.mark.slow
def test_the_study_datasets_cells_are_the_cases_records(tmp_path):
    """Through the cached study (as ``skisim validate`` runs it), 0.3 s of each course: the
    cells read from study.nc are those of the case records."""
    from skisim.studies.runner import run_study
    from skisim.studies.spec import load_study
    from skisim.validation.course import course_cells

    study = load_study(copy.deepcopy(COURSE_STUDY))
    result = run_study(study, tmp_path / "study", workers=0, case_function=course_case,
                       overrides=("course.duration=0.3",))
    assert not result.failures
    cells = course_cells(result.dataset)
    assert [c["case"] for c in cells[::4]] == ["10 m gates, 4 m offset", "13 m gates, 5 m offset"]
    for group, distance in zip((cells[:4], cells[4:]), sorted(COURSE_CONFIGS), strict=True):
        cfg = copy.deepcopy(COURSE_CONFIGS[distance])
        cfg["course"]["duration"] = 0.3
        own = course_cell_group(course_case("course", cfg), distance,
                                cfg["course"]["rhythm"]["offset"])
        for a, b in zip(group, own, strict=True):
            assert a["quantity"] == b["quantity"] and a["agrees"] == b["agrees"]
            if isinstance(b["model"], str):
                assert a["model"] == b["model"]
            elif math.isnan(b["model"]):
                assert math.isnan(a["model"])
            else:
                assert a["model"] == pytest.approx(b["model"], rel=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("distance", sorted(COURSE_CONFIGS))
def test_each_course_is_finished_within_the_fields_band(distance):
    """Each shipped Reid course (its own controller gains): finished, every gate, and the
    means over the turns after the first inside Reid et al.'s mean +- 2 SD of that course; the
    turns are the summary's, each checked against its own bounds."""
    import skisim.io.course_config  # noqa: F401
    from skisim.cases.course import run_course
    from skisim.io.config import load_config

    summary, _ = run_course(load_config(copy.deepcopy(COURSE_CONFIGS[distance]),
                                        command="course"))
    assert summary["status"] == "finished" and summary["gates_passed"] == 10
    times = summary["gate_times_s"]
    assert len(times) == 10 and times == sorted(times)
    later = summary["turns"][1:]
    assert len(later) >= 8
    (edge_mean, edge_sd), (radius_mean, radius_sd) = PUBLISHED[distance]
    radius = sum(t["min_radius_m"] for t in later) / len(later)
    edge = sum(t["max_edge_angle_deg"] for t in later) / len(later)
    assert radius == pytest.approx(summary["mean_min_radius_m"], rel=1e-12)
    assert abs(radius - radius_mean) <= 2 * radius_sd
    assert abs(edge - edge_mean) <= 2 * edge_sd
    # each turn within the controller's limits: the edge at most max_edge_angle (75 deg), the
    # cap of the commanded edge; the skis' measured edge follows it through the edging servo
    # (the 10 m course's first turn overshoots by 0.006 deg)
    assert all(t["max_edge_angle_deg"] <= 75.0 + 0.05 for t in summary["turns"])
    assert times[-1] < summary["course_time_s"] < times[-1] + 2.0
