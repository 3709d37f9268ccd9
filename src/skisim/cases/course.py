"""The ``course`` case: a resolved config -> the specs of the racer and the course -> the run
-> ``(summary, Dataset)``.

``run_course(cfg, progress=None)`` is what ``skisim.api.run("course", cfg)`` dispatches to (a
pure function of the config, so a study can run it in a worker process). The body is
``[skier]`` (the seed-002 skier's keys), the controller ``[racer]``, the numerics
``[dynamics]`` (the skier's solver keys over :func:`default_skier_solver`).

The time step and the number of segments are checked against the dynamics' validity range
before any model is built (:func:`skisim.dynamics.validity.check_solver`, as the skier's
``turn`` case does, exit 2 naming ``dynamics.timestep`` or ``dynamics.segments``): with the
skier's mass, and the bound's flattest edge angle (10 deg), because the racer starts on flat
skis and passes through flat at every edge change, where the edge contact is stiffest.
"""

from __future__ import annotations

from collections.abc import Mapping

from skisim.specs import Slope
from skisim.specs.course import Course, Gate, RacerControl
from skisim.specs.dynamics import ContactSettings
from skisim.specs.skier import Skier, default_skier_solver

from .common import CaseClock, build_ski, build_snow, given
from .turn import SKIER_SOLVER_KEYS, _check_validity

__all__ = ["course_specs", "racer_control", "run_course"]


def racer_control(cfg: Mapping) -> RacerControl:
    """The controller of a resolved ``course`` config: ``[racer]``'s keys over its ``preset``'s
    gains (:data:`skisim.papers.reid2020_slalom.RACER_PRESETS`) over the defaults."""
    from skisim.papers.reid2020_slalom import RACER_PRESETS

    racer = dict(given(cfg.get("racer")))
    name = racer.pop("preset", None)
    return RacerControl(**{**(RACER_PRESETS[name] if name else {}), **racer})


def course_specs(cfg: Mapping) -> dict:
    """The frozen specs of a resolved ``course`` config (SI units): ``ski``, ``snow``,
    ``slope``, ``course`` (gates checked against the ski's length), ``skier``, ``control``,
    ``solver``, ``contact``, ``duration`` (the keyword arguments of
    :func:`skisim.dynamics.racer.simulate_racer`), checked against the dynamics' validity
    range (SpecError naming ``dynamics.timestep`` or ``dynamics.segments``)."""
    ski = build_ski(cfg)
    c = dict(cfg["course"])
    gates = tuple(Gate(g["x"], g["y"], g["pass"]) for g in c.get("gates", ()))
    course = Course(gates, c["finish_x"], c.get("v0", 10.0), min_gate_distance=ski.length)
    solver_kw = {k: v for k, v in given(cfg.get("dynamics")).items() if k in SKIER_SOLVER_KEYS}
    specs = {
        "ski": ski,
        "snow": build_snow(cfg),
        "slope": Slope(**given(cfg.get("slope"))),
        "course": course,
        "skier": Skier(**given(cfg.get("skier"))),
        "control": racer_control(cfg),
        "solver": default_skier_solver(**solver_kw),
        "contact": ContactSettings(**given(cfg.get("contact"))),
        "duration": float(c.get("duration", 60.0)),
    }
    # edge angle 0: the bound's floor, the flat skis of the start and of each edge change
    _check_validity(specs, specs["skier"].mass, 0.0)
    return specs


def run_course(cfg: Mapping, *, progress=None, dataset: bool = True):
    """Run the racer down the course of a resolved config.

    Returns
    -------
    summary : dict
        :func:`skisim.analysis.course.course_summary` plus the case's wall times
        (``wall_time_s`` the whole case, ``build_s``, ``settle_s``, ``run_s``).
    dataset : xarray.Dataset
    """
    from skisim.analysis.course import course_summary
    from skisim.dynamics.racer import simulate_racer

    clock = CaseClock()
    specs = course_specs(cfg)
    clock.mark("build")
    ds = simulate_racer(progress=progress, **specs)
    summary = course_summary(ds)
    summary["wall_time_s"] = clock.elapsed()
    summary["build_s"] = clock.phases["build"]
    summary["settle_s"] = float(ds.attrs["settle_wall_time_s"])
    summary["run_s"] = float(ds.attrs["run_wall_time_s"])
    ds.attrs["wall_time_s"] = summary["wall_time_s"]
    return summary, ds
