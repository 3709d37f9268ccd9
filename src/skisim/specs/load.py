"""Static load on a ski (seed 000): Fz, Mx, My at the binding."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .ski import SpecError


@dataclass(frozen=True)
class StaticLoad:
    """Load applied through the binding, in the ski's frame.

    Fz acts normal to the running surface, pressing the ski into the snow (positive). Mx is the
    moment about the ski's long axis (positive presses the lower edge, at eta = -w, into the snow,
    i.e. increases the edge angle). My is the moment about the transverse axis (positive presses
    the forebody, towards the tip, into the snow). Exactly one of ``Mx`` and ``edge_angle`` is
    given: with ``edge_angle`` the solver finds the Mx that holds the ski at that angle.

    Parameters
    ----------
    Fz : float
        Normal force. [N]
    Mx : float or None
        Edging moment about the long axis. [N m]
    My : float
        Pitching moment about the transverse axis. [N m]
    edge_angle : float or None
        Prescribed edge angle at the binding, in (-pi/2, pi/2); a positive angle is a
        right-handed roll about the long axis (x to the tip) that lowers the right edge
        eta = -w, a negative one loads the left edge. [rad]
    binding_xi : float or None
        Station of the centre of the load (the binding's mounting point) from the tail end. [m]
        None: the ski's centre of contact length (set by the solver).
    plate_length : float
        Length over which the load is spread uniformly (boot / plate); 0 = point load. [m]
    """

    Fz: float = 2000.0
    Mx: float | None = None
    My: float = 0.0
    edge_angle: float | None = None
    binding_xi: float | None = None
    plate_length: float = 0.30

    def __post_init__(self):
        for name in ("Fz", "My", "plate_length"):
            v = float(getattr(self, name))
            if not math.isfinite(v):
                raise SpecError(f"load.{name}", v, "must be a finite number")
            object.__setattr__(self, name, v)
        if self.plate_length < 0:
            raise SpecError("load.plate_length", self.plate_length, "must not be negative")
        if (self.Mx is None) == (self.edge_angle is None):
            raise SpecError("load.Mx", self.Mx,
                            "give exactly one of load.Mx and load.edge_angle")
        if self.Mx is not None:
            v = float(self.Mx)
            if not math.isfinite(v):
                raise SpecError("load.Mx", v, "must be a finite number")
            object.__setattr__(self, "Mx", v)
        if self.edge_angle is not None:
            v = float(self.edge_angle)
            if not (math.isfinite(v) and abs(v) < math.pi / 2):
                raise SpecError("load.edge_angle", f"{math.degrees(v):g} deg",
                                "must lie in (-90, 90) deg")
            object.__setattr__(self, "edge_angle", v)
        if self.binding_xi is not None:
            v = float(self.binding_xi)
            if not math.isfinite(v):
                raise SpecError("load.binding_xi", v, "must be a finite number")
            object.__setattr__(self, "binding_xi", v)
