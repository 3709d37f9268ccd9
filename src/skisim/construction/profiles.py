"""Profiles along the ski: core thickness and the unloaded camber / rise of the base."""

from __future__ import annotations

import numpy as np

from skisim.specs.construction import CamberProfile, CoreProfile, PlanForm


def _cosine_step(u):
    """0 at u <= 0, 1 at u >= 1, (1 - cos(pi u)) / 2 between (zero slope at both ends)."""
    u = np.clip(u, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * u))


def core_thickness(core: CoreProfile, xi) -> np.ndarray:
    """Thickness of the core at stations ``xi``.

    Parameters
    ----------
    core : CoreProfile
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
    """
    xi = np.asarray(xi, dtype=float)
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
