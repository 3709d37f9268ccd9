"""The Turn view's course runs: the racer (``skisim course``) on a rhythmic slalom.

The form's ``model = "course"`` takes the course's few fields (``course.rhythm.gate_distance``,
``course.rhythm.offset``, ``course.rhythm.count``, ``course.v0``, ``course.duration``,
``snow.preset``, ``ski.preset`` or the Ski view's design, ``racer.preset``) over the base
:data:`COURSE_BASE` (the ``course_reid_10m`` example, simulated for 12 s, its gains taken out:
the page's form starts at :data:`DEFAULT_RACER_PRESET`, the same gains, and left empty the
field means the controller's defaults), each read like ``--set key=text``; the finish lies
one fall-line gate step below the last pole. The run goes through the same bounded worker
queue as a turn (:class:`skisim.explorer.turns.TurnJobs`) with the caps of
:mod:`skisim.explorer.limits` (:data:`~skisim.explorer.limits.MAX_COURSE_GATES` gates,
:data:`~skisim.explorer.limits.MAX_COURSE_SIMULATED_S` simulated), and the page draws
:func:`course_track` (the gates, the CoM path coloured by speed, the planned line) beside the
summary of :func:`skisim.cases.course.run_course`.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping

from skisim.papers.reid2020_slalom import COURSE_CONFIGS

from .limits import MAX_COURSE_GATES, MAX_COURSE_SIMULATED_S
from .pressure import FormError, error_message

__all__ = ["COURSE_BASE", "COURSE_FIELD_KEYS", "DEFAULT_DURATION_S", "DEFAULT_RACER_PRESET",
           "course_config", "course_track"]

#: The simulated time of a course form that leaves ``course.duration`` empty (the example's
#: 20 s is above the cap): long enough for the example's 10 gates (finished in 10.81 s). [s]
DEFAULT_DURATION_S = 12.0

#: The raw config a course form starts from: Reid et al. 2020's 10 m slalom, simulated for
#: :data:`DEFAULT_DURATION_S`, without its ``[racer]`` gains (``racer.preset`` chooses them:
#: explicit keys here would win over any preset the form names).
COURSE_BASE = copy.deepcopy(COURSE_CONFIGS[10.0])
COURSE_BASE["course"]["duration"] = DEFAULT_DURATION_S
COURSE_BASE.pop("racer", None)

#: The controller gains the page's course form starts at: the 10 m course's own, so that the
#: form as it opens runs ``examples/course_reid_10m.toml`` (for the duration).
DEFAULT_RACER_PRESET = "reid-10m"

#: The course form's fields (dotted ``--set`` keys).
COURSE_FIELD_KEYS = ("ski.preset", "snow.preset", "course.rhythm.gate_distance",
                     "course.rhythm.offset", "course.rhythm.count", "course.v0",
                     "course.duration", "racer.preset")


def _resolve(base: dict, overrides: list[str]) -> dict:
    from skisim.io.config import load_config
    from skisim.specs import SpecError

    from .pressure import field_of

    try:
        return load_config(copy.deepcopy(base), overrides, command="course",
                           on_unused=lambda lines: None)
    except SpecError as exc:
        raise FormError({field_of(exc, COURSE_FIELD_KEYS): error_message(exc)}) from None


def _cap(key: str, value, limit, what: str) -> None:
    from skisim.io.config import ConfigError

    if value > limit:
        shown = int(value) if key.endswith("count") and float(value).is_integer() else value
        raise FormError({key: error_message(ConfigError(
            key, shown, f"the explorer runs at most {limit:g} {what} (run longer courses with "
                        "`skisim course`)"))})


def course_config(form: Mapping) -> dict:
    """The resolved ``course`` config of a Turn form with ``model = "course"`` (module
    docstring).

    Raises
    ------
    FormError
        Bad input, with the CLI's message next to its field; a gate count above
        :data:`~skisim.explorer.limits.MAX_COURSE_GATES` on ``course.rhythm.count``, a duration
        above :data:`~skisim.explorer.limits.MAX_COURSE_SIMULATED_S` on ``course.duration``.
    """
    import skisim.io.course_config  # noqa: F401  (registers [course], [racer] before the fields)

    fields = form.get("fields") if isinstance(form.get("fields"), Mapping) else {}
    overrides = [f"{key}={fields[key].strip()}" for key in COURSE_FIELD_KEYS
                 if isinstance(fields.get(key), str) and fields[key].strip()]
    base = copy.deepcopy(COURSE_BASE)
    design = form.get("design")
    if isinstance(design, Mapping) and design:     # the Ski view's design is the racer's ski
        from .pressure import design_ski

        base["ski"] = design_ski(form)
        overrides = [item for item in overrides if not item.startswith("ski.preset=")]
    count = base["course"]["rhythm"]["count"]
    text = fields.get("course.rhythm.count")
    if isinstance(text, str) and text.strip():
        try:
            count = float(text)
        except ValueError:
            count = None                              # the config's own message follows
    if count is not None:
        _cap("course.rhythm.count", count, MAX_COURSE_GATES, "gates")
    # the finish far below first (the longest course): only to resolve the gates, then one
    # gate step below the last
    from skisim.specs.course import MAX_COURSE_LENGTH

    cfg = _resolve(base, overrides + [f"course.finish_x={MAX_COURSE_LENGTH!r}"])
    gates = cfg["course"]["gates"]
    step = gates[-1]["x"] - gates[-2]["x"] if len(gates) > 1 else gates[0]["x"]
    cfg = _resolve(base, overrides + [f"course.finish_x={gates[-1]['x'] + step!r}"])
    _cap("course.duration", cfg["course"]["duration"], MAX_COURSE_SIMULATED_S,
         "s simulated per run")
    return cfg


def course_track(ds) -> dict:
    """What the page draws of a course run's Dataset, SI: the skier body's CoM path (``x_m``,
    ``y_m``, as the ``course.png`` of ``skisim course --out``) with its speed, the feet's paths
    (``feet``: left, right, each ``x_m``, ``y_m``: the gates judge the feet), the gates
    (``gates``: x, y, pass), the finish line and the planned line."""
    import numpy as np

    from .pressure import json_floats as floats

    passes = ["left" if p > 0 else "right" for p in np.atleast_1d(ds["gate_pass"].values)]
    return {"time_s": floats(ds["time"].values), "x_m": floats(ds["x"].values),
            "y_m": floats(ds["y"].values),
            "speed_m_s": floats(np.hypot(ds["vx"].values, ds["vy"].values)),
            "feet": [{"ski": name, "x_m": floats(ds["foot_x"].values[:, k]),
                      "y_m": floats(ds["foot_y"].values[:, k])}
                     for k, name in enumerate(("left", "right"))],
            "gates": [{"x": float(x), "y": float(y), "pass": p} for x, y, p in
                      zip(np.atleast_1d(ds["gate_x"].values), np.atleast_1d(ds["gate_y"].values),
                          passes, strict=True)],
            "finish_x_m": float(ds.attrs["finish_x_m"]),
            "line_x_m": floats(ds["line_x"].values),
            "line_y_m": floats(ds["line_y_planned"].values)}
