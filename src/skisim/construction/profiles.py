"""Profiles along the ski: core thickness and the unloaded camber / rise of the base.

Two forms of the core thickness profile: :class:`~skisim.specs.CoreProfile` (a plateau joined
to the tail and shovel thicknesses by zero-slope cosine tapers) and :class:`SplineCoreProfile`
(control points joined by a shape-preserving cubic, PCHIP).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import field as _dc_field

import numpy as np

from skisim.specs import SpecError
from skisim.specs.construction import CamberProfile, CoreProfile, PlanForm

#: The ``form`` keys of a core table: the plateau profile (the default) and the spline.
CORE_FORMS = ("plateau", "spline")
SPLINE_MIN_POINTS = 3


@dataclass(frozen=True)
class SplineCoreProfile:
    """Core thickness through control points, joined by a shape-preserving cubic (PCHIP).

    Parameters
    ----------
    stations_xi : tuple of float
        Stations of the control points from the tail end, strictly increasing, on the ski
        (0 <= xi <= length; checked against the plan form by
        :func:`skisim.construction.construction_from_dict`), at least 3. [m]
    thickness : tuple of float
        Core thickness at each station, positive. [m]
    field : str
        Dotted config name used in error messages (``ski.core``).

    Notes
    -----
    Between the control points the thickness is the piecewise cubic Hermite interpolant with
    the Fritsch-Carlson slopes (``scipy.interpolate.PchipInterpolator``): C1 smooth, and
    shape-preserving - monotone wherever the control points are, no overshoot beyond the
    neighbouring control values, a flat top at a local maximum. So the thinnest core is the
    thinnest control point, monotone control points give a monotone core (a profile a press can
    make) and the thickness stays positive; a natural or clamped cubic spline would ring
    between unevenly spaced or sharply changing points. Before the first and after the last
    station the thickness is constant.
    """

    stations_xi: tuple
    thickness: tuple
    field: str = _dc_field(default="core", compare=False, repr=False)

    def __post_init__(self):
        f = self.field
        xi = _float_tuple(f"{f}.stations_xi", self.stations_xi)
        t = _float_tuple(f"{f}.thickness", self.thickness)
        if len(xi) < SPLINE_MIN_POINTS:
            raise SpecError(f"{f}.stations_xi", list(xi),
                            f"a spline core needs at least {SPLINE_MIN_POINTS} control points")
        if len(t) != len(xi):
            raise SpecError(f"{f}.thickness", list(t), f"needs one thickness per station "
                            f"({len(xi)} stations_xi), got {len(t)}")
        if xi[0] < 0:
            raise SpecError(f"{f}.stations_xi", list(xi),
                            f"stations_xi[0] = {xi[0]:g} m lies behind the tail end (0)")
        for i in range(1, len(xi)):
            if not xi[i] > xi[i - 1]:
                raise SpecError(f"{f}.stations_xi", list(xi), f"must be strictly increasing: "
                                f"stations_xi[{i}] = {xi[i]:g} m <= stations_xi[{i - 1}] = "
                                f"{xi[i - 1]:g} m")
        for i, v in enumerate(t):
            if not v > 0:
                raise SpecError(f"{f}.thickness[{i}]", v, "must be positive")
        object.__setattr__(self, "stations_xi", xi)
        object.__setattr__(self, "thickness", t)

    def check_on_ski(self, length: float) -> None:
        """Raise SpecError unless the last station lies on a ski of ``length`` [m]."""
        if self.stations_xi[-1] > length * (1.0 + 1e-12):
            raise SpecError(f"{self.field}.stations_xi", list(self.stations_xi),
                            f"stations_xi[{len(self.stations_xi) - 1}] = "
                            f"{self.stations_xi[-1]:g} m lies beyond the tip end "
                            f"(planform.length = {length:g} m)")

    @property
    def min_thickness(self) -> float:
        """Thinnest core anywhere (the thinnest control point: PCHIP does not overshoot). [m]"""
        return min(self.thickness)


def _float_tuple(field: str, values) -> tuple:
    if isinstance(values, str | bytes) or not hasattr(values, "__len__"):
        raise SpecError(field, values, "must be an array of numbers")
    out = []
    for i, v in enumerate(values):
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise SpecError(f"{field}[{i}]", v, "must be a number") from None
        if not math.isfinite(x):
            raise SpecError(f"{field}[{i}]", v, "must be a finite number")
        out.append(x)
    return tuple(out)


def core_key_stations(core) -> tuple:
    """The stations where the core profile's shape changes (its key points). [m]"""
    if isinstance(core, SplineCoreProfile):
        return core.stations_xi
    return (core.tail_xi, core.plateau_start_xi, core.plateau_end_xi, core.shovel_xi)


def core_min_thickness(core) -> float:
    """Thinnest core anywhere along the ski, either form. [m]"""
    if isinstance(core, SplineCoreProfile):
        return core.min_thickness
    return min(core.tail_thickness, core.plateau_thickness, core.shovel_thickness)


def _cosine_step(u):
    """0 at u <= 0, 1 at u >= 1, (1 - cos(pi u)) / 2 between (zero slope at both ends)."""
    u = np.clip(u, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * u))


def core_thickness(core: CoreProfile | SplineCoreProfile, xi) -> np.ndarray:
    """Thickness of the core at stations ``xi``.

    Parameters
    ----------
    core : CoreProfile or SplineCoreProfile
        The profile.
    xi : array_like
        Stations from the tail end. [m]

    Returns
    -------
    ndarray
        Core thickness. [m]

    Notes
    -----
    t = t_tail + (t_p - t_tail) S((xi - xi_tail) / (xi_p0 - xi_tail)) behind the plateau and
    t = t_shovel + (t_p - t_shovel) S((xi_shovel - xi) / (xi_shovel - xi_p1)) ahead of it, with
    the cosine step S(u) = (1 - cos(pi u)) / 2 clipped to [0, 1]; t = t_p on the plateau.
    A :class:`SplineCoreProfile`: PCHIP through its control points, constant beyond them.
    """
    xi = np.asarray(xi, dtype=float)
    if isinstance(core, SplineCoreProfile):
        from scipy.interpolate import PchipInterpolator

        stations = np.asarray(core.stations_xi)
        inside = np.clip(xi, stations[0], stations[-1])
        return PchipInterpolator(stations, np.asarray(core.thickness))(inside)
    c = core
    rear = c.tail_thickness + (c.plateau_thickness - c.tail_thickness) * _cosine_step(
        (xi - c.tail_xi) / (c.plateau_start_xi - c.tail_xi))
    front = c.shovel_thickness + (c.plateau_thickness - c.shovel_thickness) * _cosine_step(
        (c.shovel_xi - xi) / (c.shovel_xi - c.plateau_end_xi))
    return np.where(xi < c.plateau_start_xi, rear,
                    np.where(xi > c.plateau_end_xi, front, c.plateau_thickness))


def camber_height(camber: CamberProfile, planform: PlanForm, xi) -> np.ndarray:
    """Unloaded height of the base above the straight line through the two contact points.

    Parameters
    ----------
    camber : CamberProfile
        Camber height and end rises.
    planform : PlanForm
        Gives the contact points and the length.
    xi : array_like
        Stations from the tail end. [m]

    Returns
    -------
    ndarray
        Base height (the ``Ski.camber`` convention: positive under the waist for camber,
        positive rise beyond the contact points). [m]

    Notes
    -----
    Between the contacts z = c sin(pi s), s = (xi - xi_t) / (xi_s - xi_t); ahead of the shovel
    contact z = r_s u^2, u = (xi - xi_s) / (L - xi_s); behind the tail contact
    z = r_t u^2, u = (xi_t - xi) / xi_t. The profile is continuous with a kink at each contact
    point (the points where the unloaded ski touches a flat floor).
    """
    xi = np.asarray(xi, dtype=float)
    p = planform
    xt, xs, L = p.tail_contact_xi, p.shovel_contact_xi, p.length
    s = np.clip((xi - xt) / (xs - xt), 0.0, 1.0)
    middle = camber.camber_height * np.sin(np.pi * s)
    u_s = np.clip((xi - xs) / (L - xs), 0.0, 1.0)
    shovel = camber.shovel_rise * u_s**2
    if xt > 0:
        u_t = np.clip((xt - xi) / xt, 0.0, 1.0)
        tail = camber.tail_rise * u_t**2
    else:
        tail = np.zeros_like(xi)
    return np.where(xi < xt, tail, np.where(xi > xs, shovel, middle))
