"""Config sections of the seed-002 skier: ``[skier]`` and ``[program]``, and the specs they give.

Importing this module registers both sections for the ``turn`` command (they are optional:
unset keys take the defaults of :class:`skisim.specs.skier.Skier` and
:class:`skisim.specs.skier.EdgeProgram`). :func:`specs_from_config` turns a resolved config
(SI units, radians) into the keyword arguments of
:func:`skisim.dynamics.skier.simulate_sequence`. The sequence's run settings are read from
``[scenario]`` (``duration``, ``v0``, ``first_turn``, ``stiffness_scale``/``EI_scale``,
``GJ_scale``), whose section model belongs to the dynamics config.
"""

from __future__ import annotations

import math

from skisim.io.config import ConfigSection, Quantity, register_section

__all__ = ["SkierSection", "ProgramSection", "specs_from_config"]


class SkierSection(ConfigSection):
    """``[skier]``: body and binding geometry (:class:`skisim.specs.skier.Skier`)."""

    mass: Quantity("mass", positive=True) = None
    com_height: Quantity("length", positive=True) = None
    com_offset: Quantity("length") = None
    stance_width: Quantity("length", positive=True) = None
    mounting_xi: Quantity("length", positive=True) = None
    boot_sole_length: Quantity("length", positive=True) = None
    stand_height: Quantity("length", positive=True) = None
    part_mass: Quantity("mass", positive=True) = None
    drag_area: Quantity("area", nonnegative=True) = None
    leg_extension: bool | None = None
    max_leg_factor: Quantity("dimensionless", lower=1.0) = None
    groove_shear: bool | None = None


class ProgramSection(ConfigSection):
    """``[program]``: the edge-angle program and the yaw servo
    (:class:`skisim.specs.skier.EdgeProgram`)."""

    outer: Quantity("angle", lower=0.0, upper=math.pi / 2, upper_open=True) = None
    inner: Quantity("angle", lower=0.0, upper=math.pi / 2, upper_open=True) = None
    growth: Quantity("dimensionless", positive=True) = None
    change_beta: Quantity("angle") = None
    change_duration: Quantity("time", positive=True) = None
    servo_gain: Quantity("dimensionless", nonnegative=True, hint="N m s") = None
    servo_angle_gain: Quantity("dimensionless", nonnegative=True, hint="N m/rad") = None
    servo_after: Quantity("time", nonnegative=True) = None
    servo_max_torque: Quantity("moment", nonnegative=True) = None
    max_edge_angle: Quantity("angle", lower=0.0, upper=math.pi / 2, upper_open=True) = None


register_section("skier", SkierSection, commands=("turn",))
register_section("program", ProgramSection, commands=("turn",))


def _given(section) -> dict:
    return {k: v for k, v in (section or {}).items() if v is not None}


def specs_from_config(cfg: dict) -> dict:
    """Keyword arguments of ``simulate_sequence`` from a resolved config dict (SI units).

    Returns ``ski``, ``snow``, ``slope``, ``skier``, ``program``, ``scenario``, ``solver``
    (the ``[dynamics]`` keys of :class:`DynamicsSolver` over the skier's defaults) and
    ``contact`` (``[contact]``).
    """
    from skisim.api import build_ski, build_snow
    from skisim.specs import Slope
    from skisim.specs.dynamics import ContactSettings
    from skisim.specs.skier import EdgeProgram, SequenceScenario, Skier, default_skier_solver

    scenario_cfg = _given(cfg.get("scenario"))
    scenario_keys = {"duration": "duration", "v0": "v0", "first_turn": "first_turn",
                     "stiffness_scale": "stiffness_scale_EI", "EI_scale": "stiffness_scale_EI",
                     "GJ_scale": "stiffness_scale_GJ"}
    scenario = SequenceScenario(**{scenario_keys[k]: v for k, v in scenario_cfg.items()
                                   if k in scenario_keys})
    slope_cfg = _given(cfg.get("slope"))
    solver_fields = {"timestep", "integrator", "segments", "segment_layout",
                     "joint_damping_ratio", "settle_time", "settle_damping",
                     "settle_joint_damping_factor", "record_interval", "check_interval",
                     "max_speed"}
    solver = default_skier_solver(**{k: v for k, v in _given(cfg.get("dynamics")).items()
                                     if k in solver_fields})
    contact = ContactSettings(**_given(cfg.get("contact")))
    return {
        "ski": build_ski(cfg),
        "snow": build_snow(cfg),
        "slope": Slope(slope_cfg.get("inclination", math.radians(15.0))),
        "skier": Skier(**_given(cfg.get("skier"))),
        "program": EdgeProgram(**_given(cfg.get("program"))),
        "scenario": scenario,
        "solver": solver,
        "contact": contact,
    }
