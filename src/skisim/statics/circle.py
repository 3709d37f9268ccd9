"""Least-squares circle through points in a plane (used for the carved radius of the edge)."""

from __future__ import annotations

import numpy as np


def fit_circle(x, y, iterations: int = 20) -> tuple[float, float, float, float]:
    """Geometric least-squares circle through points (x, y).

    Parameters
    ----------
    x, y : array_like
        Coordinates of at least three points. [m]

    Returns
    -------
    (xc, yc, radius, rms) : floats
        Centre [m], radius [m] and the rms distance of the points from the circle [m].
        ``radius`` is inf for collinear points, NaN for fewer than three points.

    Notes
    -----
    Starts from the algebraic (Kasa) fit x^2 + y^2 + D x + E y + F = 0 on centred, scaled
    coordinates, then minimises sum (|p_i - c| - r)^2 by Gauss-Newton.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.size < 3:
        return float("nan"), float("nan"), float("nan"), float("nan")
    mx, my = x.mean(), y.mean()
    scale = max(np.ptp(x), np.ptp(y)) or 1.0
    u, v = (x - mx) / scale, (y - my) / scale
    # (nearly) collinear points: the smallest singular value of the centred cloud measures the
    # sagitta; below 1e-10 of the extent the radius exceeds ~1e9 extents: call it a line
    if np.linalg.svd(np.column_stack([u, v]), compute_uv=False)[-1] < 1e-10 * np.sqrt(x.size):
        return float("nan"), float("nan"), float("inf"), 0.0
    A = np.column_stack([u, v, np.ones_like(u)])
    rhs = -(u * u + v * v)
    sol, *_ = np.linalg.lstsq(A, rhs, rcond=None)
    uc, vc = -sol[0] / 2, -sol[1] / 2
    r2 = uc * uc + vc * vc - sol[2]
    if not np.isfinite(r2) or r2 <= 0 or np.hypot(uc, vc) > 1e6:
        return float("nan"), float("nan"), float("inf"), float("nan")
    r = np.sqrt(r2)
    start = (uc, vc, r)
    for _ in range(iterations):
        du, dv = u - uc, v - vc
        dist = np.hypot(du, dv)
        res = dist - r
        J = np.column_stack([-du / dist, -dv / dist, -np.ones_like(dist)])
        step, *_ = np.linalg.lstsq(J, -res, rcond=None)
        uc, vc, r = uc + step[0], vc + step[1], r + step[2]
        if not np.all(np.isfinite((uc, vc, r))):
            uc, vc, r = start
            break
        if np.max(np.abs(step)) < 1e-14 * max(1.0, r):
            break
    dist = np.hypot(u - uc, v - vc)
    rms = float(np.sqrt(np.mean((dist - r) ** 2)) * scale)
    return float(mx + uc * scale), float(my + vc * scale), float(abs(r) * scale), rms
