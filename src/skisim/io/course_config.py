"""Config sections of a race course (``skisim course``): ``[course]`` and ``[racer]``.

``[course]`` holds the start speed ``v0``, the gates ``gates = [{x, y, pass}, ...]`` (turning
poles in metres, x down the fall line from the start, y across the slope, + to the left looking
downhill; ``pass`` the side of the pole on which the path crosses the gate line) and the finish
line ``finish_x``; instead of ``gates`` a rhythmic course may be generated with
``rhythm = {gate_distance, offset, count}`` (optionally ``first_x``, ``first_pass``).
``[racer]`` sets the controller's gains and limits (:class:`skisim.specs.course.RacerControl`),
optionally from a named set, ``preset = "reid-13m"`` (the 13 m Reid course's gains,
:data:`skisim.papers.reid2020_slalom.RACER_PRESETS`; kept by name, the keys given beside it
win); the body is ``[skier]`` (shared with the seed-002 skier). The slope is ``[slope]``, the snow
``[snow]`` (``preset = "race"``), the ski ``[ski]``.

Checks that need the ski (two gates closer than a ski length) run when the case builds the
specs (:func:`skisim.cases.course.course_specs`); they name the field as well.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import ConfigDict, Field, model_validator

from skisim.papers.reid2020_slalom import RACER_PRESETS
from skisim.specs.course import MAX_COURSE_LENGTH

from .config import ConfigSection, FieldProblem, Quantity, register_section

__all__ = ["GateEntry", "RhythmEntry", "CourseSection", "RacerSection"]

_COURSE = ("course",)


class GateEntry(ConfigSection):
    """One gate of ``[course] gates``: ``{x = ..., y = ..., pass = "left" | "right"}``."""

    model_config = ConfigDict(extra="forbid", validate_default=False, populate_by_name=True)

    x: Quantity("length", hint="down the fall line from the start")
    y: Quantity("length", hint="across the slope, + to the left looking downhill")
    pass_: Literal["left", "right"] = Field(alias="pass")

    def as_dict(self) -> dict:
        return {"x": self.x, "y": self.y, "pass": self.pass_}


class RhythmEntry(ConfigSection):
    """``[course] rhythm``: a rhythmic course (:func:`skisim.specs.course.rhythmic_gates`)."""

    gate_distance: Quantity("length", positive=True, hint="pole to pole") = 10.0
    offset: Quantity("length", nonnegative=True, hint="lateral, pole to pole") = 3.0
    count: int = 10
    first_x: Quantity("length", positive=True) = None
    first_pass: Literal["left", "right"] = "right"
    # count and offset are checked where the gates are made (rhythmic_gates, naming the field)


class CourseSection(ConfigSection):
    """``[course]``: start speed, gates (or a rhythm) and the finish line."""

    v0: Quantity("speed", positive=True, hint="start speed") = 10.0
    gates: list[GateEntry] | None = None
    rhythm: RhythmEntry | None = None
    finish_x: Quantity("length", positive=True, upper=MAX_COURSE_LENGTH,
                       hint="finish line down the fall line") = None
    duration: Quantity("time", positive=True,
                       hint="longest simulated time (a run still going is 'timeout')") = 60.0

    @model_validator(mode="after")
    def _check(self):
        if self.gates is not None and self.rhythm is not None:
            raise FieldProblem("rhythm", "...", "give either gates or rhythm, not both")
        gates = self._gate_list()
        for i in range(1, len(gates)):
            if not gates[i]["x"] > gates[i - 1]["x"]:
                raise FieldProblem(f"gates[{i}].x", gates[i]["x"],
                                   f"gates must be ordered down the fall line (x > "
                                   f"{gates[i - 1]['x']:g} m of gates[{i - 1}])")
        if self.finish_x is None:
            raise FieldProblem("finish_x", None, "is required (the finish line, in metres "
                                                 "down the fall line)")
        if gates and not self.finish_x > gates[-1]["x"]:
            raise FieldProblem("finish_x", self.finish_x,
                               f"the finish must lie below the last gate (x = "
                               f"{gates[-1]['x']:g} m)")
        return self

    def _gate_list(self) -> list[dict]:
        if self.gates is not None:
            return [g.as_dict() for g in self.gates]
        if self.rhythm is not None:
            from skisim.specs.course import rhythmic_gates

            r = self.rhythm
            return [{"x": g.x, "y": g.y, "pass": g.side}
                    for g in rhythmic_gates(r.gate_distance, r.offset, r.count, r.first_x,
                                            r.first_pass)]
        return []

    def resolve(self) -> dict:
        out = self.resolved()
        out["gates"] = self._gate_list()
        out.pop("rhythm", None)
        return out


class RacerSection(ConfigSection):
    """``[racer]``: the racer's control gains and limits
    (:class:`skisim.specs.course.RacerControl`; unset keys take the preset's, then its
    defaults)."""

    preset: Literal[tuple(RACER_PRESETS)] | None = None
    pole_clearance: Quantity("length", nonnegative=True) = None
    line_radius: Quantity("length", positive=True) = None
    preview_time: Quantity("time", nonnegative=True) = None
    lateral_gain: Quantity("dimensionless", nonnegative=True, hint="1/m^2") = None
    heading_gain: Quantity("dimensionless", nonnegative=True, hint="1/(m rad)") = None
    lean_feedforward: Quantity("dimensionless", lower=0.0, upper=1.0) = None
    balance_gain: Quantity("dimensionless") = None
    balance_filter_time: Quantity("time", positive=True) = None
    support_half_width: Quantity("length", positive=True) = None
    fall_time: Quantity("time", positive=True) = None
    max_edge_angle: Quantity("angle", lower=0.0, upper=math.radians(85.0),
                             upper_open=True) = None
    max_angulation: Quantity("angle", lower=0.0, upper=math.radians(85.0),
                             upper_open=True) = None
    edge_rate: Quantity("dimensionless", positive=True, hint="rad/s") = None
    movement_time: Quantity("time", positive=True) = None
    outer_share: Quantity("dimensionless", lower=0.5, upper=1.0) = None
    load_gain: Quantity("speed", nonnegative=True, hint="leg-length rate per share error") = None
    max_leg_offset: Quantity("length", nonnegative=True) = None
    share_edge_angle: Quantity("angle", lower=0.0, upper=math.pi / 2) = None
    max_leg_force: Quantity("dimensionless", positive=True, hint="body weights") = None
    servo_gain: Quantity("dimensionless", nonnegative=True, hint="N m s") = None
    servo_angle_gain: Quantity("dimensionless", nonnegative=True, hint="N m/rad") = None
    servo_max_torque: Quantity("moment", nonnegative=True) = None
    control_interval: Quantity("time", positive=True) = None
    free_roll: bool | None = None
    balance_frequency: Quantity("dimensionless", positive=True, hint="rad/s") = None
    balance_damping: Quantity("dimensionless", positive=True) = None
    reference_frequency: Quantity("dimensionless", positive=True, hint="rad/s") = None
    max_roll_acceleration: Quantity("dimensionless", positive=True, hint="rad/s^2") = None
    max_roll_rate_fraction: Quantity("dimensionless", positive=True) = None
    support_frequency: Quantity("dimensionless", positive=True, hint="rad/s") = None
    line: Literal["smooth", "arcs", "quickest"] | None = None
    plan_speed: Quantity("speed", positive=True) = None
    transition_height: Quantity("length", positive=True) = None
    max_leg_length: Quantity("length", positive=True) = None
    speed_gain: Quantity("dimensionless", nonnegative=True, hint="rad per m/s") = None
    max_slip: Quantity("angle", lower=0.0, upper=math.pi / 2) = None
    max_lean: Quantity("angle", lower=0.0, upper=math.radians(85.0), upper_open=True) = None


register_section("course", CourseSection, commands=_COURSE, fill_default=False)
register_section("racer", RacerSection, commands=_COURSE, fill_default=True)
