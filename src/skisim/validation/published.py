"""The numbers the seed documents state, as data (cited by title; nothing computed here).

- Seed 000: "Static pressure distribution under an edged ski" (the statics source document):
  Fz = 2 kN, My = 20 N m and Mx = 55 N m on "hard snow" give an edge angle of 58 deg and a peak
  pressure of 250 kPa along the inner edge.
- Seed 001: Heinrich et al., "Influence of Ski Bending Stiffness on the Turning Radius of Alpine
  Skis at Different Edging Angles and Velocities": Table 1 (:data:`SEED001_TABLE1`), the
  smallest ski per edge angle and speed as the text states it (:data:`SEED001_SMALLEST`), the
  inner ski lifting off at 15 deg, v0 = 5 m/s with the real and the stiff ski, and the sledge
  mass "about 75 kg".
- Seed 002: Mössner, Heinrich, Kaps, Schretter, Nachbauer, "Effects of Ski Stiffness in a
  Sequence of Ski Turns": every number of its results section (:data:`SEED002`).
"""

from __future__ import annotations

from ..studies.seed001 import PUBLISHED as SEED001_TABLE1
from ..studies.seed002 import PUBLISHED_RADII as SEED002_PUBLISHED_RADII

__all__ = ["SEED000", "SEED001_TABLE1", "SEED001_SMALLEST", "SEED001_LIFT_OFF",
           "SEED001_SLEDGE_MASS_KG", "SEED002", "SEED002_SNOWS", "seed001_ranking"]

#: Seed 000's case: loads [N, N m], edge angle [deg], peak pressure [Pa].
SEED000 = {"Fz_N": 2000.0, "My_Nm": 20.0, "Mx_Nm": 55.0, "edge_angle_deg": 58.0,
           "peak_pressure_Pa": 250e3, "snow": "hard"}

#: Seed 001's text: the ski type with the smallest turn radius per (edge angle [deg], v0 [m/s]).
SEED001_SMALLEST = {(15, 1.0): "real", (35, 1.0): "real", (55, 1.0): "soft",
                    (15, 5.0): "soft", (35, 5.0): "real", (55, 5.0): "real"}

#: Seed 001's text: the inner ski lifted off the snow at 15 deg, v0 = 5 m/s (ski types).
SEED001_LIFT_OFF = {(15, 5.0): ("real", "stiff")}

#: Seed 001: "The mass of the sledge was about 75 kg". [kg]
SEED001_SLEDGE_MASS_KG = 75.0

#: Seed 002's shear strengths p* [Pa] -> name.
SEED002_SNOWS = {25e3: "small", 30e3: "medium", 36e3: "large"}

#: Seed 002's stated results. Ranges are (low, high); radii [m], speeds [m/s], depths [m],
#: forces [N], angles [deg], stiffness effects [%] on the third turn's radius.
SEED002 = {
    "turn_count": (3, 5),
    "speed_start_m_s": 6.0,
    "speed_end_m_s": 12.0,
    "fall_line_distance_m": 110.0,
    "penetration_range_m": (0.005, 0.010),
    "max_deviation_m": 0.13,
    # "increased ... from 13.5-23.6 m, ... 12.2-18.8 m, and ... 11.7-15.8 m" read as r1 -> r3
    # (Table 1 lists the first three turns)
    "radius_first_m": {SEED002_SNOWS[p]: r[0] for p, r in SEED002_PUBLISHED_RADII.items()},
    "radius_third_m": {SEED002_SNOWS[p]: r[1] for p, r in SEED002_PUBLISHED_RADII.items()},
    "lateral_excess_end_N": (100.0, 200.0),
    # medium snow, first -> last turn
    "bending_radius_loaded_m": (25.6, 18.8),
    "bending_radius_unloaded_m": (43.6, 33.6),
    "torsion_deg": (0.8, 2.1),
    "edge_radius_loaded_m": (9.8, 8.9),
    "edge_radius_unloaded_m": (11.0, 10.5),
    # third turn, 20 % stiffer / softer ski, per snow [%]
    "stiffer_third_turn_pct": {"small": -8.0, "medium": -5.0, "large": -1.0},
    "softer_third_turn_pct": {"small": 8.0, "medium": 5.0, "large": 1.0},
}


def seed001_ranking(table: dict) -> dict:
    """The ski type with the smallest radius per (edge angle [deg], v0 [m/s]).

    Parameters
    ----------
    table : dict
        (ski type, edge angle [deg]) -> (r_1, r_5, ...) [m], like :data:`SEED001_TABLE1`.

    Returns
    -------
    dict
        (edge angle [deg], v0 [m/s]) -> ski type.
    """
    out = {}
    for theta in sorted({t for _, t in table}):
        for column, v0 in ((0, 1.0), (1, 5.0)):
            radii = {ski: values[column] for (ski, t), values in table.items() if t == theta}
            out[(theta, v0)] = min(radii, key=radii.get)
    return out
