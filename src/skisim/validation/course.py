"""The racer on Reid et al. 2020's two slalom courses against the field's figures.

Per course (``examples/course_reid_10m.toml``, ``examples/course_reid_13m.toml``; their configs
are :data:`skisim.papers.reid2020_slalom.COURSE_CONFIGS`): the outcome (``finished`` is the
criterion), the gates passed (all of them), and the means over the turns after the first of the
per-turn minimum radius and maximum edge angle (``mean_min_radius_m``,
``mean_max_edge_angle_deg`` of :func:`skisim.analysis.course.course_summary`) against the
field's mean +- 2 SD. A run that does not finish, or has no turn after the first, fails the two
field criteria with the reason in the cell's note: the field's figures are those of finished
runs, so a partial run's turns are shown but not judged to agree.
"""

from __future__ import annotations

import copy
import math

from ..papers.reid2020_slalom import COURSE_CONFIGS, PUBLISHED
from ..specs.course import RacerControl

__all__ = ["SOURCE", "COURSE_STUDY", "COURSE_GOALS_PCT", "CARVE_LOAD_BW", "carve_config",
           "carved_radius", "carving_cells", "course_case", "course_cells", "course_cell_group"]

#: The ``seed`` field of the course cells (the page's and the figure's section title).
SOURCE = "Reid 2020"

#: The gates-passed criterion: every gate (|error| against the gate count <= 0 %).
COURSE_GOALS_PCT = {(SOURCE, "gates passed"): 0.0}

_DISTANCES = sorted(COURSE_CONFIGS)
_BASE = COURSE_CONFIGS[_DISTANCES[0]]

_RACER_KEYS = sorted({k for d in _DISTANCES for k in COURSE_CONFIGS[d].get("racer", {})})


def _racer_value(distance: float, key: str) -> float:
    """The course's ``[racer] key``, or the controller's default (SI) where it sets none."""
    return COURSE_CONFIGS[distance].get("racer", {}).get(key, getattr(RacerControl(), key))


#: Both courses as one study (cached in the validation's ``studies/validate-course``): the
#: 10 m course's config, the 13 m course's gate distance, offset, finish and controller gains
#: zipped onto it (a gain a course leaves unset at the controller's default).
COURSE_STUDY = {
    "name": "validate-course",
    "command": "course",
    "description": "Reid et al. 2020: the racer on the 10 m and 13 m slalom courses (19 deg)",
    "base": copy.deepcopy(_BASE),
    "axes": {"zip": [{
        "course.rhythm.gate_distance": [COURSE_CONFIGS[d]["course"]["rhythm"]["gate_distance"]
                                        for d in _DISTANCES],
        "course.rhythm.offset": [COURSE_CONFIGS[d]["course"]["rhythm"]["offset"]
                                 for d in _DISTANCES],
        "course.finish_x": [COURSE_CONFIGS[d]["course"]["finish_x"] for d in _DISTANCES],
        **{f"racer.{k}": [_racer_value(d, k) for d in _DISTANCES] for k in _RACER_KEYS},
    }]},
}


def course_case(command: str, config: dict) -> dict:
    """One course run: the scalars of its summary (None -> NaN, so a study stores them) plus
    ``turn_count`` and ``later_turn_count`` (the turns after the first)."""
    from .. import api

    summary, _ = api.run(command, config)
    flat = {k: (math.nan if v is None else v) for k, v in summary.items()
            if not isinstance(v, list | dict)}
    flat["turn_count"] = len(summary.get("turns", []))
    flat["later_turn_count"] = max(0, flat["turn_count"] - 1)
    return flat


def _number(value) -> float:
    return math.nan if value is None else float(value)


def course_cell_group(record: dict, gate_distance: float, offset: float) -> list[dict]:
    """The cells of one course from its :func:`course_case` record.

    Parameters
    ----------
    record : dict
        ``status``, ``message``, ``gates_passed``, ``gate_count``, ``course_time_s``,
        ``mean_min_radius_m``, ``mean_max_edge_angle_deg``, ``later_turn_count``.
    gate_distance, offset : float
        The course's pole-to-pole distance (the field's key) and lateral offset. [m]
    """
    from .table import cell

    (edge_mean, edge_sd), (radius_mean, radius_sd) = PUBLISHED[float(gate_distance)]
    case = f"{gate_distance:g} m gates, {offset:g} m offset"
    status = str(record["status"])
    later = int(record["later_turn_count"])
    finished = status == "finished"
    reason = ("" if finished else f"criterion failed: the run ended {status} "
              f"({record.get('message', '')}); ")
    if later == 0:
        reason += "no turn after the first; "
    time = _number(record.get("course_time_s"))
    cells = [
        cell(SOURCE, "slalom course", "outcome", case, status, "finished", "-",
             note=(f"course time {time:.2f} s" if finished and math.isfinite(time)
                   else str(record.get("message", "")))),
        cell(SOURCE, "slalom course", "gates passed", case, float(record["gates_passed"]),
             float(record["gate_count"]), "-", goal_pct=0.0,
             note="paper column: the course's gate count"),
    ]
    for quantity, key, mean, sd, unit in (
            ("min radius, mean of turns 2..", "mean_min_radius_m", radius_mean, radius_sd, "m"),
            ("max edge angle, mean of turns 2..", "mean_max_edge_angle_deg", edge_mean, edge_sd,
             "deg")):
        value = _number(record.get(key))
        c = cell(SOURCE, "slalom course", quantity, case, value,
                 (round(mean - 2 * sd, 9), round(mean + 2 * sd, 9)), unit,
                 note=reason + f"field {mean:g} +- {sd:g} {unit} (range: mean +- 2 SD); "
                      f"{later} turn(s) after the first")
        if not finished or later == 0:
            c["agrees"] = False
        if not math.isfinite(value):
            c["error"] = math.nan
        cells.append(c)
    return cells


def course_cells(dataset) -> list[dict]:
    """The cells of both courses from the study Dataset of :data:`COURSE_STUDY` run with
    :func:`course_case`."""
    cells = []
    for i in range(dataset.sizes["case"]):
        case = dataset.isel(case=i)
        record = {name: case[name].values.item() for name in case.data_vars
                  if case[name].ndim == 0}
        cells += course_cell_group(record, float(case["course.rhythm.gate_distance"].values),
                                   float(case["course.rhythm.offset"].values))
    return cells


#: The load on the ski of the carving-curve cells: this many times the racer's weight (73 kg
#: with equipment), about what the racer's outer ski carries at a slalom turn's peak
#: (docs/validation/course.md).
CARVE_LOAD_BW = 2.0


def carve_config(preset: str, snow: str, sidecut_radius: float | None = None) -> dict:
    """The resolved ``carve`` config of the ski ``preset`` on the snow preset ``snow``, the
    plan form's sidecut radius replaced by ``sidecut_radius`` [m] if given (the preset then
    becomes its construction, as ``--set ski.planform.sidecut_radius=R`` makes it)."""
    from ..io.config import load_config

    overrides = {} if sidecut_radius is None else {"ski.planform.sidecut_radius": sidecut_radius}
    return load_config({"ski": {"preset": preset}, "snow": {"preset": snow}}, overrides,
                       command="carve")


def carved_radius(preset: str, snow: str, load_bw: float, angle_deg: float,
                  sidecut_radius: float | None = None) -> float:
    """The static carved radius [m] of the ski of :func:`carve_config` at the edge angle
    ``angle_deg`` [deg] under ``load_bw`` times the racer's weight (73 kg with equipment):
    ``skisim carve``'s ``carved_radius_m``."""
    from .. import api
    from ..specs import GRAVITY
    from ..specs.skier import Skier
    from ..workbench.carve import carving_curve

    cfg = carve_config(preset, snow, sidecut_radius)
    curve = carving_curve(api.build_ski(cfg), api.build_snow(cfg),
                          Fz=load_bw * Skier().mass * GRAVITY, edge_angles_deg=[angle_deg],
                          solver=api.build_solver(cfg))
    return float(curve["carved_radius_m"][0])


def carving_cells() -> list[dict]:
    """Per course: the course's ski carving, statically, at the field's maximum edge angle on
    the course's snow under :data:`CARVE_LOAD_BW` body weights, against the field's radius band
    (mean +- 2 SD). No racer enters: what a carving ski of the courses reaches whatever the
    racer does (docs/validation/course.md, "What the ski allows")."""
    from .table import cell

    cells = []
    for distance in _DISTANCES:
        raw = COURSE_CONFIGS[distance]
        (edge_mean, _), (radius_mean, radius_sd) = PUBLISHED[distance]
        ski, snow = raw["ski"]["preset"], raw["snow"]["preset"]
        cells.append(cell(
            SOURCE, "the ski's carving curve", "carved radius at the field's max edge angle",
            f"{distance:g} m gates: {ski} at {edge_mean:g} deg, {snow} snow, "
            f"{CARVE_LOAD_BW:g} body weights", carved_radius(ski, snow, CARVE_LOAD_BW, edge_mean),
            (round(radius_mean - 2 * radius_sd, 9), round(radius_mean + 2 * radius_sd, 9)), "m",
            note=f"statics (skisim carve), no racer; field {radius_mean:g} +- {radius_sd:g} m "
                 "(range: mean +- 2 SD), the per-turn minimum radius at the per-turn maximum "
                 "edge angle"))
    return cells
