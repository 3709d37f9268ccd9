"""Seed 000's loads read three ways, and which reading (if any) gives its three numbers.

Seed 000 states Fz = 2 kN, My = 20 N m, Mx = 55 N m, "hard snow", an edge angle of 58 deg and a
peak pressure of 250 kPa; it does not say in which frame Fz and Mx act nor along which
direction the depth d of p = k d is measured. The readings (docs/theory/statics.md, "Seed 000's
loads: the readings"):

- ``"ski frame"`` (the model's, the default): Fz normal to the running surface, Mx about the
  ski's long axis at the base, d below the snow surface normal to it;
- ``"Fz normal to the snow"``: Fz is the component normal to the snow surface; the running
  surface carries its component Fz cos(theta) (the rest, Fz sin(theta) in the base plane, is
  what the edge's side wall takes, outside a pressure normal to the base); a resultant applied at
  boot height H above the base then adds Fz H sin(theta) to Mx;
- ``"d normal to the base"``: the plate of p = k d penetrates along the base normal, d = depth /
  cos(theta): the same problem as the ski-frame reading with k / cos(theta) (exact for the
  rigid roll; the elastic twist changes theta by less than a degree here).

They are the pressure case's ``[load] reading`` = "ski-frame", "snow-normal" and
"base-normal-depth" (:class:`skisim.specs.LoadReading`); :func:`solve_reading` goes the same
path as ``skisim pressure``. :func:`reading_at_seed_peak` finds, for a reading, the k at which
the model's peak at 58 deg is 250 kPa and the Mx that holds 58 deg there.
"""

from __future__ import annotations

import math

from ..specs import LOAD_READINGS
from .published import SEED000

__all__ = ["READINGS", "LOAD_READING_OF", "solve_reading", "reading_at_seed_peak"]

READINGS = ("ski frame", "Fz normal to the snow", "d normal to the base")

#: Each of :data:`READINGS` as the ``[load] reading`` that computes it
#: (:class:`skisim.specs.LoadReading`).
LOAD_READING_OF = dict(zip(READINGS, LOAD_READINGS, strict=True))


def solve_reading(ski, k: float, reading: str, edge_angle: float | None = None,
                  Mx: float | None = None, boot_height: float = 0.0) -> dict:
    """Seed 000's load (Fz = 2 kN, My = 20 N m) in one reading, on the foundation ``k``: the
    pressure case's own path (:func:`skisim.cases.pressure.solve_read`, ``[load] reading``).

    Parameters
    ----------
    ski : skisim.specs.Ski
    k : float
        Foundation stiffness of p = k d in that reading. [N/m^3]
    reading : str
        One of :data:`READINGS` (or its ``[load] reading`` name, :data:`LOAD_READING_OF`).
    edge_angle : float or None
        Prescribed edge angle (then Mx is the answer). [rad]
    Mx : float or None
        The seed's edging moment (then the edge angle is the answer; only the ski-frame reading,
        where the load does not depend on the angle). [N m]
    boot_height : float
        Height above the base of the point where a snow-normal Fz acts ("Fz normal to the snow"
        only): adds Fz H sin(theta) to the moment about the base's centre line. [m]

    Returns
    -------
    dict
        ``reading``, ``k``, ``Fz_base_N`` (the load normal to the base), ``edge_angle_deg``,
        ``Mx_Nm`` (the moment about the base's centre line that holds that angle),
        ``Mx_seed_equivalent_Nm`` (that moment less the boot-height couple: the Mx to compare
        with the seed's), ``peak_pressure_Pa``.

    Raises
    ------
    SpecError
        ``reading``: not a reading; ``load.reading``: another reading than the ski frame with
        ``Mx``; ``load.boot_height``: negative, or given with another reading than the
        snow-normal one.
    """
    from ..cases.pressure import solve_read
    from ..specs import LoadReading, Snow, SpecError, StaticLoad

    name = LOAD_READING_OF.get(reading, reading)
    if name not in LOAD_READINGS:
        raise SpecError("reading", reading, "must be one of " + ", ".join(READINGS))
    load = StaticLoad(Fz=SEED000["Fz_N"], My=SEED000["My_Nm"], Mx=Mx, edge_angle=edge_angle)
    solved = solve_read(ski, Snow(k=k), load, LoadReading(name, boot_height))
    out = solved.summary()
    Mx_solved = out["Mx_Nm"]
    angle_deg = out["edge_angle_deg"] if edge_angle is None else math.degrees(edge_angle)
    return {"reading": reading, "k": k, "Fz_base_N": out["Fz_N"], "edge_angle_deg": angle_deg,
            "Mx_Nm": Mx_solved,
            "Mx_seed_equivalent_Nm": out.get("Mx_seed_equivalent_Nm", Mx_solved),
            "peak_pressure_Pa": out["peak_pressure_Pa"]}


def reading_at_seed_peak(ski, reading: str, log10_k_range=(6.0, 9.0)) -> dict:
    """The k at which the peak at 58 deg is the seed's 250 kPa in ``reading`` (Brent's method
    on log10 k, to 1e-3), with the Mx that holds 58 deg there (:func:`solve_reading`)."""
    from scipy.optimize import brentq

    theta = math.radians(SEED000["edge_angle_deg"])
    target = SEED000["peak_pressure_Pa"]

    def excess(log_k):
        return solve_reading(ski, 10 ** log_k, reading, edge_angle=theta)["peak_pressure_Pa"] \
            - target

    log_k = brentq(excess, *log10_k_range, xtol=1e-3)
    return solve_reading(ski, 10 ** log_k, reading, edge_angle=theta)
