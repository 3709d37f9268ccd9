"""Snow and slope specifications (SI units)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ._checks import positive as _positive
from .constants import DEFAULT_SLOPE_INCLINATION
from .ski import SpecError


@dataclass(frozen=True)
class Snow:
    """Snow properties used by the force laws.

    Parameters
    ----------
    k : float
        Foundation stiffness of the linear law p = k d used by the statics. [N/m^3]
    hardness : float
        Hypoplastic hardness H of F_p = H V used by the dynamics. [N/m^3]
    shear_strength : float
        Ultimate shear pressure p* of F_s = p* e L. [Pa]
    mu0, mu1 : float
        Friction coefficient mu(v) = mu0 + mu1 v. [-], [s/m]
    name, provenance : str
    """

    k: float = 1.0e8
    hardness: float = 1.0e7
    shear_strength: float = 3.0e4
    mu0: float = 0.08
    mu1: float = 0.004
    unloading_f1: float = 0.8
    unloading_f2: float = 0.9
    name: str = "custom"
    provenance: str = "user supplied"

    def __post_init__(self):
        object.__setattr__(self, "k", _positive("snow.k", self.k))
        object.__setattr__(self, "hardness", _positive("snow.hardness", self.hardness))
        object.__setattr__(self, "shear_strength",
                           _positive("snow.shear_strength", self.shear_strength, allow_zero=True))
        object.__setattr__(self, "mu0", _positive("snow.mu0", self.mu0, allow_zero=True))
        object.__setattr__(self, "mu1", _positive("snow.mu1", self.mu1, allow_zero=True))
        f1, f2 = float(self.unloading_f1), float(self.unloading_f2)
        if not (0 <= f1 < f2 <= 1):
            raise SpecError("snow.unloading_f1", (f1, f2), "need 0 <= f1 < f2 <= 1")

    def friction(self, speed):
        """Friction coefficient mu(v) = mu0 + mu1 v at speed ``speed`` [m/s]."""
        return self.mu0 + self.mu1 * speed


@dataclass(frozen=True)
class Slope:
    """A plane slope.

    Parameters
    ----------
    inclination : float
        Angle of the slope to the horizontal. [rad]
    """

    inclination: float = DEFAULT_SLOPE_INCLINATION

    def __post_init__(self):
        a = float(self.inclination)
        if not (math.isfinite(a) and 0 <= a < math.pi / 2):
            raise SpecError("slope.inclination", a, "must lie in [0, 90) deg")
        object.__setattr__(self, "inclination", a)
