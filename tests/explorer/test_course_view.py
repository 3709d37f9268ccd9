"""The Turn view's course run: the form is the shipped Reid 10 m course with the form's fields,
its caps are published and enforced (bad input next to its field), the API's result is
``run_course``'s, and the page shows the API's outcome and gates (headless Chromium)."""

from __future__ import annotations

import copy
import math
import time

import pytest
from explorer.explorerhelpers import EXAMPLES

from skisim.explorer.course import COURSE_BASE, DEFAULT_RACER_PRESET, course_config
from skisim.explorer.limits import MAX_COURSE_GATES, MAX_COURSE_SIMULATED_S
from skisim.explorer.pressure import FormError
from skisim.io.config import load_config

#: A short course the slow tests run (two gates, 0.6 s simulated).
SHORT = {"course.rhythm.count": "2", "course.duration": "0.6", "course.v0": "9",
         "snow.preset": "", "ski.preset": ""}


def course_form(**fields) -> dict:
    return {"model": "course", "fields": {**SHORT, **fields}}


def test_the_form_is_the_shipped_course_with_its_fields():
    import skisim.io.course_config  # noqa: F401
    from skisim.cases.course import course_specs
    from skisim.specs.course import RacerControl

    shipped = load_config(EXAMPLES / "course_reid_10m.toml", command="course")
    base = load_config(copy.deepcopy(COURSE_BASE), command="course")
    assert {k: v for k, v in base.items() if k not in ("course", "racer")} == \
        {k: v for k, v in shipped.items() if k not in ("course", "racer")}
    assert base["course"]["gates"] == shipped["course"]["gates"]
    # the gains the page's form starts at are the example's own; an empty field, the defaults
    opened = course_specs(course_config(course_form(**{"racer.preset": DEFAULT_RACER_PRESET})))
    assert opened["control"] == course_specs(shipped)["control"] != RacerControl()
    assert course_specs(course_config(course_form()))["control"] == RacerControl()
    cfg = course_config(course_form(**{"course.rhythm.gate_distance": "13",
                                       "course.rhythm.offset": "5", "course.rhythm.count": "3",
                                       "snow.preset": "race-soft", "ski.preset": "xt165"}))
    step = math.sqrt(13.0 ** 2 - 5.0 ** 2)
    xs = [g["x"] for g in cfg["course"]["gates"]]
    assert xs == pytest.approx([step, 2 * step, 3 * step])
    assert [g["pass"] for g in cfg["course"]["gates"]] == ["right", "left", "right"]
    assert cfg["course"]["finish_x"] == pytest.approx(4 * step)   # one step below the last
    assert cfg["course"]["v0"] == 9.0 and cfg["course"]["duration"] == 0.6
    assert cfg["snow"]["preset"] == "race-soft"


def test_the_design_in_use_is_the_racers_ski():
    from skisim.api import build_ski

    design = {"ski_preset": "carver170", "fields": {"ski.EI_scale": "1.2"}}
    cfg = course_config({**course_form(**{"ski.preset": "xt165"}), "design": design})
    ski = build_ski(cfg)
    plain = build_ski(course_config(course_form(**{"ski.preset": "carver170"})))
    assert ski.length == pytest.approx(1.70) and ski.name == plain.name
    assert ski.EI == pytest.approx(1.2 * plain.EI, rel=1e-12)


def test_the_racer_preset_is_the_13_m_courses_controller():
    """The form's controller gains ``reid-13m`` are the shipped 13 m course's controller; left
    empty, the controller's defaults."""
    from skisim.cases.course import course_specs
    from skisim.specs.course import RacerControl

    geometry = {"course.rhythm.gate_distance": "13", "course.rhythm.offset": "5"}
    chosen = course_specs(course_config(course_form(**geometry, **{"racer.preset": "reid-13m"})))
    shipped = course_specs(load_config(EXAMPLES / "course_reid_13m.toml", command="course"))
    assert chosen["control"] == shipped["control"]
    assert chosen["control"] != RacerControl()
    empty = course_specs(course_config(course_form(**geometry, **{"racer.preset": ""})))
    assert empty["control"] == RacerControl()


@pytest.mark.parametrize(("fields", "field", "start"), [
    ({"course.rhythm.count": str(MAX_COURSE_GATES + 1)}, "course.rhythm.count",
     f"error: course.rhythm.count = {MAX_COURSE_GATES + 1}: the explorer runs at most "
     f"{MAX_COURSE_GATES} gates"),
    ({"course.rhythm.count": "1e9"}, "course.rhythm.count", "error: course.rhythm.count = "),
    ({"course.duration": str(MAX_COURSE_SIMULATED_S + 1)}, "course.duration",
     "error: course.duration = 16.0: the explorer runs at most 15 s"),
    ({"course.v0": "nan"}, "course.v0", "error: course.v0 = nan"),
    ({"course.v0": "inf"}, "course.v0", "error: course.v0 = inf"),
    ({"course.rhythm.offset": "12"}, "course.rhythm.offset", "error: course.rhythm.offset = "),
    ({"snow.preset": "powder"}, "snow.preset", "error: snow.preset = 'powder'"),
    ({"racer.preset": "reid-12m"}, "racer.preset", "error: racer.preset = 'reid-12m'"),
])
def test_bad_course_input_names_its_field(fields, field, start):
    with pytest.raises(FormError) as caught:
        course_config(course_form(**fields))
    assert list(caught.value.errors) == [field]
    assert caught.value.errors[field].startswith(start)


def test_the_api_publishes_the_caps_and_refuses_bad_input_by_field(client):
    from skisim.papers.reid2020_slalom import RACER_PRESETS

    status, body = client.json("/api/options")
    assert status == 200 and "course" in body["turn_models"]
    assert body["racer_presets"] == list(RACER_PRESETS)
    assert body["racer_preset"] == DEFAULT_RACER_PRESET in RACER_PRESETS
    assert body["caps"]["course"] == {"max_gates": MAX_COURSE_GATES,
                                      "max_simulated_s": MAX_COURSE_SIMULATED_S}
    for fields, field in (({"course.rhythm.count": "25"}, "course.rhythm.count"),
                          ({"course.v0": "nan"}, "course.v0")):
        status, body = client.json("/api/turn", course_form(**fields))
        assert status == 422 and list(body["errors"]) == [field], body


def wait_done(client, job, timeout_s=180.0) -> dict:
    deadline = time.monotonic() + timeout_s
    while job["state"] in ("queued", "running") and time.monotonic() < deadline:
        time.sleep(0.3)
        job = client.json(f"/api/turn/{job['id']}")[1]
    assert job["state"] == "done", job
    return job


@pytest.mark.slow
def test_the_api_course_result_is_run_courses(client):
    from skisim.cases.course import run_course

    status, job = client.json("/api/turn", course_form())
    assert status == 200, job
    job = wait_done(client, job)
    assert job["duration_s"] == 0.6
    result = job["result"]
    assert result["model"] == "course"
    summary, ds = run_course(course_config(course_form()))
    shown = result["summary"]
    # to round-off: the worker may run the kernels freshly compiled or loaded from numba's cache
    for key in ("status", "gates_passed", "gate_count"):
        assert shown[key] == summary[key], key
    assert shown["gate_times_s"] == pytest.approx(summary["gate_times_s"], rel=1e-9)
    if summary["course_time_s"] is None:
        assert shown["course_time_s"] is None
    else:
        assert shown["course_time_s"] == pytest.approx(summary["course_time_s"], rel=1e-9)
    track = result["track"]
    assert track["x_m"] == pytest.approx(ds["x"].values.tolist(), rel=1e-9, abs=1e-12)
    assert track["y_m"] == pytest.approx(ds["y"].values.tolist(), rel=1e-9, abs=1e-9)
    # the feet the gates judge, each ski's mounting segment
    assert [f["ski"] for f in track["feet"]] == ["left", "right"]
    for k, foot in enumerate(track["feet"]):
        assert foot["x_m"] == pytest.approx(ds["foot_x"].values[:, k].tolist(), rel=1e-9,
                                            abs=1e-12)
        assert foot["y_m"] == pytest.approx(ds["foot_y"].values[:, k].tolist(), rel=1e-9,
                                            abs=1e-9)
    assert [(g["x"], g["y"], g["pass"]) for g in track["gates"]] == \
        [(g["x"], g["y"], g["pass"]) for g in course_config(course_form())["course"]["gates"]]


def run_on_page(page) -> str:
    """Click Run on the Turn view, wait for the job to end done; its id."""
    page.click("#t-run")
    page.wait_for_function("() => ['done', 'failed'].includes(document.querySelector("
                           "'#t-status').dataset.state)", timeout=180_000)
    assert page.get_attribute("#t-status", "data-state") == "done", \
        page.text_content("#t-status")
    return page.evaluate("() => document.querySelector('#t-download-json')"
                         ".getAttribute('href').split('/')[3]")


@pytest.mark.slow
@pytest.mark.parametrize(("width", "height"), [(1300, 1000), (390, 844)])
def test_the_page_shows_the_apis_outcome_and_gates(open_page, client, width, height):
    page = open_page(width, height)
    page.click("#tab-turn")
    page.select_option("#t-model", "course")
    assert page.is_visible("#course-count") and not page.is_visible("#t-scenario\\.v0")
    page.fill("#course-count", SHORT["course.rhythm.count"])
    page.fill("#course-duration", SHORT["course.duration"])
    page.fill("#course-v0", SHORT["course.v0"])
    job_id = run_on_page(page)
    status, job = client.json(f"/api/turn/{job_id}?watch=0")
    assert status == 200 and job["state"] == "done"
    summary = job["result"]["summary"]
    shown = page.eval_on_selector_all(
        "#course-numbers tr", "rows => Object.fromEntries(rows.map(r => "
        "[r.dataset.key, JSON.parse(r.children[1].dataset.value)]))")
    assert shown["status"] == summary["status"]
    assert shown["gates_passed"] == summary["gates_passed"]
    assert shown["gate_count"] == summary["gate_count"] == 2
    outcome = page.text_content("#course-outcome")
    assert outcome.startswith(summary["status"]) and \
        f"{summary['gates_passed']} of 2 gates" in outcome
    assert page.get_attribute("#course-plot", "data-revision") == "1"
    poles = page.evaluate("() => document.querySelectorAll('#course-plot .scatterlayer "
                          ".trace .point').length")
    assert poles >= 2 + len(job["result"]["track"]["x_m"])   # the path's and the poles
    # the feet drawn are the API's (the gates judge the feet)
    feet = page.evaluate("() => document.querySelector('#course-plot').data"
                         ".filter(t => t.name.endsWith(' foot')).map(t => [t.name, t.y])")
    track_feet = job["result"]["track"]["feet"]
    assert [name for name, _ in feet] == [f"{f['ski']} foot" for f in track_feet] == \
        ["left foot", "right foot"]
    for (_, ys), foot in zip(feet, track_feet, strict=True):
        assert ys == pytest.approx(foot["y_m"], rel=1e-12)
    assert not page.is_visible("#t-track")
    assert page.evaluate("() => document.documentElement.scrollWidth") <= width
    assert page.errors == []


@pytest.mark.slow
def test_the_pages_controller_preset_gives_the_presets_run(open_page, client):
    """Choosing the 13 m course's gains on the page runs them: three 13 m gates, 5 s; the
    page's outcome is the API's, which is ``run_course`` on the form with the preset, and the
    default controller on the same form misses a gate."""
    from skisim.cases.course import run_course

    fields = {"course.rhythm.gate_distance": "13", "course.rhythm.offset": "5",
              "course.rhythm.count": "3", "course.duration": "5", "course.v0": "10"}
    page = open_page(1300, 1000)
    page.click("#tab-turn")
    page.select_option("#t-model", "course")
    for key, value in fields.items():
        page.fill(f'.field[data-key="{key}"] input', value)
    page.select_option("#course-racer", "reid-13m")
    job_id = run_on_page(page)
    summary = client.json(f"/api/turn/{job_id}?watch=0")[1]["result"]["summary"]
    shown = page.eval_on_selector_all(
        "#course-numbers tr", "rows => Object.fromEntries(rows.map(r => "
        "[r.dataset.key, JSON.parse(r.children[1].dataset.value)]))")
    own, _ = run_course(course_config({"model": "course",
                                       "fields": {**fields, "racer.preset": "reid-13m"}}))
    assert shown["status"] == summary["status"] == own["status"] == "finished"
    assert shown["gates_passed"] == summary["gates_passed"] == own["gates_passed"] == 3
    assert summary["course_time_s"] == pytest.approx(own["course_time_s"], rel=1e-9)
    default, _ = run_course(course_config({"model": "course", "fields": fields}))
    assert default["status"] == "missed_gate" and default["gates_passed"] < 3
    assert page.errors == []


@pytest.mark.slow
def test_the_page_as_it_opens_runs_the_10_m_examples_controller(open_page, client):
    """The course form exactly as the page opens it (its gate count and simulated time, read
    from the page) is the CLI's run of ``examples/course_reid_10m.toml`` on that many gates
    (its own gains: it finishes); the form with the controller's defaults misses a gate."""
    from skisim.cases.course import run_course

    page = open_page(1300, 1000)
    page.click("#tab-turn")
    page.select_option("#t-model", "course")
    count = int(page.input_value("#course-count"))
    duration = float(page.input_value("#course-duration"))
    assert page.input_value("#course-racer") == DEFAULT_RACER_PRESET
    job_id = run_on_page(page)
    summary = client.json(f"/api/turn/{job_id}?watch=0")[1]["result"]["summary"]
    step = math.sqrt(10.0 ** 2 - 4.0 ** 2)
    cli, _ = run_course(load_config(
        EXAMPLES / "course_reid_10m.toml",
        [f"course.rhythm.count={count}", f"course.duration={duration!r}",
         f"course.finish_x={(count + 1) * step!r}"], command="course"))
    assert summary["status"] == cli["status"] == "finished"
    assert summary["gates_passed"] == cli["gates_passed"] == count
    assert summary["course_time_s"] == pytest.approx(cli["course_time_s"], rel=1e-9)
    assert summary["gate_times_s"] == pytest.approx(cli["gate_times_s"], rel=1e-9)
    fields = {"course.rhythm.count": str(count), "course.duration": str(duration)}
    default, _ = run_course(course_config({"model": "course", "fields": fields}))
    assert default["status"] == "missed_gate" and default["gates_passed"] < count
    assert page.errors == []
