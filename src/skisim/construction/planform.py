"""Plan form of the running surface: width along the ski, sidecut radius and depth.

Coordinates: xi [m] along the ski from the tail end; the half-width h(xi) = width / 2 is the
distance of each edge from the ski's centre line (the outline is symmetric about eta = 0).
"""

from __future__ import annotations

import numpy as np

from skisim.specs.construction import PlanForm


def sidecut_circle(planform: PlanForm) -> tuple[float, float, float]:
    """Centre and radius of the circular arc of one edge between the contact points.

    Parameters
    ----------
    planform : PlanForm
        The outline.

    Returns
    -------
    xi_c : float
        Station of the circle's centre. [m]
    h_c : float
        Distance of the centre from the ski's centre line (outside the ski). [m]
    radius : float
        Sidecut radius. [m]

    Notes
    -----
    With ``sidecut_radius`` given the circle's lowest point (its tangent parallel to the ski
    axis) is the waist: xi_c = waist_xi, h_c = waist_width / 2 + r. With contact widths given it
    is the circle through the three edge points (tail contact, waist, shovel contact).
    """
    return planform.circle()


def contact_half_widths(planform: PlanForm) -> tuple[float, float]:
    """Half-widths at the tail and shovel contact points. [m]"""
    p = planform
    if p.sidecut_radius is None:
        return 0.5 * p.tail_contact_width, 0.5 * p.shovel_contact_width
    h = half_width(planform, np.array([p.tail_contact_xi, p.shovel_contact_xi]))
    return float(h[0]), float(h[1])


def half_width(planform: PlanForm, xi) -> np.ndarray:
    """Half-width of the running surface (edge distance from the centre line).

    Parameters
    ----------
    planform : PlanForm
        The outline.
    xi : array_like
        Stations from the tail end, within [0, length]. [m]

    Returns
    -------
    ndarray
        Half-width at each station. [m]

    Notes
    -----
    Between the contact points: the circular arc h = h_c - sqrt(r^2 - (xi - xi_c)^2) (see
    :func:`sidecut_circle`). Outside, a quarter ellipse with its axis at the contact point,
    h = h_end + (h_contact - h_end) sqrt(1 - u^2), u = (xi - xi_contact) / (xi_end - xi_contact),
    so the contact point is the widest point and the end is cut square at the end width.
    """
    p = planform
    xi = np.asarray(xi, dtype=float)
    xi_c, h_c, r = sidecut_circle(p)
    if p.sidecut_radius is None:
        ht, hs = 0.5 * p.tail_contact_width, 0.5 * p.shovel_contact_width
    else:
        ht = h_c - np.sqrt(r**2 - (p.tail_contact_xi - xi_c) ** 2)
        hs = h_c - np.sqrt(r**2 - (p.shovel_contact_xi - xi_c) ** 2)
    arc = h_c - np.sqrt(np.maximum(r**2 - (xi - xi_c) ** 2, 0.0))
    if p.tail_contact_xi > 0:
        u_t = np.clip((p.tail_contact_xi - xi) / p.tail_contact_xi, 0.0, 1.0)
    else:
        u_t = np.zeros_like(xi)
    h_tail_end = 0.5 * p.tail_end_width
    tail = h_tail_end + (ht - h_tail_end) * np.sqrt(1.0 - u_t**2)
    u_s = np.clip((xi - p.shovel_contact_xi) / (p.length - p.shovel_contact_xi), 0.0, 1.0)
    h_tip_end = 0.5 * p.tip_end_width
    shovel = h_tip_end + (hs - h_tip_end) * np.sqrt(1.0 - u_s**2)
    return np.where(xi < p.tail_contact_xi, tail, np.where(xi > p.shovel_contact_xi, shovel, arc))


def width(planform: PlanForm, xi) -> np.ndarray:
    """Full width of the running surface, edge to edge, at stations ``xi`` [m]. [m]"""
    return 2.0 * half_width(planform, xi)


def contact_length(planform: PlanForm) -> float:
    """Distance between the tail and shovel contact points along the ski. [m]"""
    return planform.shovel_contact_xi - planform.tail_contact_xi


def sidecut_radius(planform: PlanForm) -> float:
    """Radius of the circle through the edge at the contact points and the waist. [m]"""
    return sidecut_circle(planform)[2]


def waist_sidecut_depth(planform: PlanForm) -> float:
    """Sidecut depth at the waist: the chord through the contact-point edges minus the waist
    half-width, measured across the ski at ``waist_xi``; :attr:`skisim.specs.Ski.sidecut_depth`
    is the sagitta instead (:func:`sidecut_sagitta`), the s of Howe's formula. [m]"""
    p = planform
    ht, hs = contact_half_widths(p)
    frac = (p.waist_xi - p.tail_contact_xi) / contact_length(p)
    return float(ht + frac * (hs - ht) - 0.5 * p.waist_width)


def sidecut_sagitta(planform: PlanForm) -> float:
    """Largest distance of the arc from its chord (the sagitta), r - sqrt(r^2 - c^2 / 4) with
    chord length c between the contact-point edges. [m]

    Notes
    -----
    This is the depth s of the closed form r_s = c^2 / (8 s) + s / 2. For an asymmetric plan
    form (shovel wider than tail) it is slightly larger than :func:`waist_sidecut_depth`, which is
    measured at the waist: 21.8 mm vs 21.5 mm for xt165.
    """
    ht, hs = contact_half_widths(planform)
    chord = np.hypot(contact_length(planform), hs - ht)
    r = sidecut_radius(planform)
    return float(r - np.sqrt(r**2 - 0.25 * chord**2))
