"""Reid, Haugen, Gilgien, Kipp, Smith, "Alpine Ski Motion Characteristics in Slalom", Frontiers
in Sports and Active Living 2:25 (2020): the field data of two slalom courses on 19 deg.

The published figures (abstract) and the two courses the validation runs, the same content as
``examples/course_reid_10m.toml`` and ``examples/course_reid_13m.toml`` (a test keeps them
equal). The courses' lateral offset, gate count, start speed, snow and ski are not the paper's:
chosen, as the example files say; so are the courses' controller gains (:data:`RACER_10M`,
:data:`RACER_13M`).
"""

from __future__ import annotations

__all__ = ["REFERENCE", "PUBLISHED", "COURSE_CONFIGS", "RACER_10M", "RACER_13M", "RACER_PRESETS"]

#: The citation the reports print.
REFERENCE = ("Reid, Haugen, Gilgien, Kipp, Smith, Alpine Ski Motion Characteristics in Slalom, "
             "Frontiers in Sports and Active Living 2:25 (2020) (slalom field data, 19 deg).")

#: Gate distance pole to pole [m] -> ((max edge angle mean, SD) [deg], (min turn radius mean,
#: SD) [m]), the abstract's figures.
PUBLISHED = {10.0: ((65.7, 1.7), (3.96, 0.23)), 13.0: ((71.0, 1.9), (4.94, 0.59))}


#: The controller's gains on the 13 m course (``[racer]``, SI units; the other gains are
#: :class:`skisim.specs.course.RacerControl`'s defaults): a random search of 160 sets of
#: twelve gains for a finished course, rounded to two digits (docs/validation/course.md, "The
#: 13 m course finished"). Chosen for finishing, not for the field's figures, which they are
#: then checked against.
RACER_13M = {"preview_time": 0.13, "reference_frequency": 11.0, "balance_frequency": 4.0,
             "heading_gain": 0.14, "plan_speed": 11.0, "speed_gain": 0.15,
             "pole_clearance": 0.4, "max_roll_acceleration": 45.0,
             "max_roll_rate_fraction": 0.9}

#: The controller's gains on the 10 m course (``[racer]``, SI units, ``max_lean`` and
#: ``max_slip`` in rad; the other gains are the defaults): a random search of thirteen gains
#: (``max_slip`` among them), a local search around its best finisher, the one of three
#: in-band finishers tried that finished all of its +- 2 % neighbours, rounded to two digits
#: (docs/validation/course.md, "The 10 m course finished"). Chosen for finishing, not for the
#: field's figures; it finishes 7 of 16 of its +- 3 % neighbours (the 13 m set 16 of 16).
RACER_10M = {"preview_time": 0.19, "reference_frequency": 8.4, "balance_frequency": 7.0,
             "balance_damping": 1.2, "lateral_gain": 0.025, "heading_gain": 0.18,
             "plan_speed": 9.5, "speed_gain": 0.44, "max_lean": 1.15, "pole_clearance": 0.27,
             "max_roll_acceleration": 41.0, "max_roll_rate_fraction": 0.87, "max_slip": 0.34}

#: Named gain sets, ``[racer] preset = NAME`` (the keys given beside it win).
RACER_PRESETS = {"reid-10m": RACER_10M, "reid-13m": RACER_13M}


def _course(gate_distance: float, offset: float, racer: dict | None = None) -> dict:
    config = {
        "title": f"slalom after Reid et al. 2020: 19 deg, {gate_distance:g} m gates",
        "ski": {"preset": "xt165"},
        "snow": {"preset": "race"},
        "slope": {"inclination": "19 deg"},
        "dynamics": {"timestep": 1e-4},
        "course": {"v0": 10.0, "finish_x": 10.0 * gate_distance, "duration": 20.0,
                   "rhythm": {"gate_distance": gate_distance, "offset": offset, "count": 10}},
    }
    if racer:
        config["racer"] = dict(racer)
    return config


#: Gate distance [m] -> the raw ``course`` config of that course (pass a deep copy to
#: :func:`skisim.io.config.load_config`).
COURSE_CONFIGS = {10.0: _course(10.0, 4.0, RACER_10M), 13.0: _course(13.0, 5.0, RACER_13M)}
