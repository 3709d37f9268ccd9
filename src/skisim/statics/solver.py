"""Static pressure distribution under an edged ski on a one-sided linear snow foundation.

See docs/theory/statics.md for the equations, the coordinates and the signs.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass

import numpy as np
import scipy.linalg
from scipy.optimize import brentq

from ..specs import Ski, Snow, SpecError, StaticLoad
from .circle import fit_circle
from .foundation import strip_integrals
from .mesh import BAND, BeamMesh

GRAVITY = 9.81  # [m/s^2]
MAX_ROLL = math.radians(89.0)


class SolverError(RuntimeError):
    """The static solver did not converge (not a problem of the input)."""


@dataclass(frozen=True)
class PressureSolver:
    """Numerical settings of the static solver (no physics here).

    Parameters
    ----------
    n_elements : int
        Beam elements over the whole ski length.
    n_contact_points : int
        Gauss points per element for the snow terms (resolve the contact boundary along xi).
    tolerance : float
        Newton tolerance on the scaled residual and on the scaled step. [-]
    max_iterations : int
        Newton iterations before giving up.
    n_eta : int
        Points across the width of the output grid (241: 0.5 mm on a 120 mm ski, enough to
        show the few-mm contact strip on hard snow).
    output_per_element : int
        Output stations per element along the ski.
    """

    n_elements: int = 60
    n_contact_points: int = 4
    tolerance: float = 1e-10
    max_iterations: int = 60
    n_eta: int = 241
    output_per_element: int = 4

    def __post_init__(self):
        checks = {
            "n_elements": (self.n_elements, 4),
            "n_contact_points": (self.n_contact_points, 1),
            "max_iterations": (self.max_iterations, 1),
            "n_eta": (self.n_eta, 3),
            "output_per_element": (self.output_per_element, 1),
        }
        for name, (value, low) in checks.items():
            if int(value) != value or value < low:
                raise SpecError(f"solver.{name}", value, f"must be an integer >= {low}")
        if not (0 < self.tolerance < 1e-3):
            raise SpecError("solver.tolerance", self.tolerance, "must lie in (0, 1e-3)")


_MESH_CACHE: dict = {}


def _mesh(ski: Ski, solver: PressureSolver) -> BeamMesh:
    key = (id(ski), solver.n_elements, solver.n_contact_points)
    hit = _MESH_CACHE.get(key)
    if hit is not None and hit[0] is ski:
        return hit[1]
    mesh = BeamMesh(ski, solver.n_elements, solver.n_contact_points)
    if len(_MESH_CACHE) > 32:
        _MESH_CACHE.clear()
    _MESH_CACHE[key] = (ski, mesh)
    return mesh


class _Problem:
    """Residual and Jacobian of the discretised beam-on-snow problem."""

    def __init__(self, mesh: BeamMesh, k: float, load: StaticLoad, x_b: float):
        self.mesh = mesh
        self.k = k
        self.load = load
        self.x_b = x_b
        self.f_fz, self.f_my, self.f_mx = mesh.load_vectors(x_b, load.plate_length)
        dofs, _, _, nth = mesh.shape_at(x_b)
        self.theta_b_vector = np.zeros(mesh.n_dofs)
        np.add.at(self.theta_b_vector, dofs, nth)
        self.weight_scale = GRAVITY * mesh.mass_per_length
        self.weight = float(np.sum(mesh.weight * mesh.mass_per_length) * GRAVITY)
        self.force_ref = max(abs(load.Fz) + self.weight, 1.0)
        scale = np.full(mesh.n_dofs, 1.0 / (self.force_ref * 0.05))
        scale[0::3] = 1.0 / self.force_ref
        self.row_scale = scale

    # snow and weight terms at the quadrature points
    def point_terms(self, u, jacobian: bool):
        m = self.mesh
        h, th = m.at_points(u)
        cos, sin = np.cos(th), np.sin(th)
        hc = h - m.camber
        s = strip_integrals(hc * cos, sin, m.half_width, self.k)
        qw = self.weight_scale * cos
        out = {"h": h, "theta": th, "strip": s, "qw": qw}
        if jacobian:
            da_dth = -hc * sin
            out["Fh"] = s["dF_da"] * cos
            out["Fth"] = s["dF_da"] * da_dth + s["dF_db"] * cos
            out["Th"] = s["dT_da"] * cos
            out["Tth"] = s["dT_da"] * da_dth + s["dT_db"] * cos
            out["qwth"] = -self.weight_scale * sin
        return out

    def residual(self, u, Mx: float, jacobian: bool = False):
        m = self.mesh
        t = self.point_terms(u, jacobian)
        W = m.weight
        s = t["strip"]
        re = (np.einsum("eq,eqj->ej", W * (s["F"] - t["qw"]), m.Nb)
              - np.einsum("eq,eqj->ej", W * s["T"], m.Nt))
        L = self.load
        R = (m.band_matvec(m.stiffness_band, u) + m.assemble_vector(re)
             - L.Fz * self.f_fz - L.My * self.f_my - Mx * self.f_mx)
        if not jacobian:
            return R, None, t
        Nb, Nt = m.Nb, m.Nt
        Je = (np.einsum("eq,eqa,eqb->eab", W * t["Fh"], Nb, Nb)
              + np.einsum("eq,eqa,eqb->eab", W * (t["Fth"] - t["qwth"]), Nb, Nt)
              - np.einsum("eq,eqa,eqb->eab", W * t["Th"], Nt, Nb)
              - np.einsum("eq,eqa,eqb->eab", W * t["Tth"], Nt, Nt))
        J = m.stiffness_band + m.assemble_band(Je)
        return R, J, t


def _edge_depth_solve(q: float, w: float, theta: float, k: float) -> float:
    """Uniform edge penetration e that carries the line load q on a section of half-width w.

    Narrow strip (e / sin theta <= 2 w): q = k e^2 / (2 sin theta); otherwise the whole width is
    in contact, q = 2 k w (e - w sin theta).
    """
    b = math.sin(theta)
    if b > 0:
        e = math.sqrt(2.0 * q * b / k)
        if e / b <= 2 * w:
            return e
    return q / (2 * k * w) + b * w


def _initial_guess(problem: _Problem, theta: float) -> np.ndarray:
    """The ski bent to the snow with a uniform edge penetration between its contact points
    (the fully conforming, "Howe" shape) at a uniform edge angle ``theta``."""
    m = problem.mesh
    ski = m.ski
    x = m.nodes
    w = ski.width_at(x) / 2
    c = ski.interp("camber", x)
    lc = ski.contact_length
    w_mean = float(np.mean(ski.width_at(np.linspace(ski.tail_contact_xi,
                                                      ski.shovel_contact_xi, 50)))) / 2
    e0 = _edge_depth_solve(problem.force_ref / lc, w_mean, abs(theta), problem.k)
    h = c - w * abs(math.tan(theta)) + e0 / math.cos(theta)
    inside = (x >= ski.tail_contact_xi) & (x <= ski.shovel_contact_xi)
    xi_in, h_in = x[inside], h[inside]
    if xi_in.size >= 2:
        slope_t = (h_in[1] - h_in[0]) / (xi_in[1] - xi_in[0])
        slope_s = (h_in[-1] - h_in[-2]) / (xi_in[-1] - xi_in[-2])
        rear = x < ski.tail_contact_xi
        front = x > ski.shovel_contact_xi
        h[rear] = h_in[0] + slope_t * (x[rear] - xi_in[0])
        h[front] = h_in[-1] + slope_s * (x[front] - xi_in[-1])
    u = np.zeros(m.n_dofs)
    u[0::3] = h
    u[1::3] = np.gradient(h, x)
    u[2::3] = theta
    return u


def _rigid_guess(problem: _Problem, theta: float) -> np.ndarray:
    """The unloaded (rigid) ski at a uniform edge angle, pressed into the snow just enough that
    the snow carries Fz plus its weight: the better start for light loads, which the ski
    carries near its contact points without bending to the snow."""
    m = problem.mesh
    cos, sin = math.cos(theta), math.sin(abs(theta))
    target = problem.load.Fz + float(np.sum(m.weight * problem.weight_scale)) * cos

    def excess(h0):
        a = (h0 - m.camber) * cos
        return float(np.sum(m.weight * strip_integrals(a, sin, m.half_width, problem.k)["F"]))

    lo = float(np.min(m.camber - m.half_width * sin / max(cos, 1e-9)))
    step = 1e-4
    while excess(lo + step) < target:
        step *= 2
        if step > 10:
            raise SpecError("snow.k", problem.k, "is far too soft to carry this load")
    h0 = brentq(lambda h: excess(h) - target, lo, lo + step, xtol=1e-14)
    u = np.zeros(m.n_dofs)
    u[0::3] = h0
    u[2::3] = theta
    return u


def _roll_estimate(problem: _Problem, ski: Ski) -> float:
    """Edge angle at which a uniformly loaded strip balances Mx (for the Newton start)."""
    L = problem.load
    lc = ski.contact_length
    q = problem.force_ref / lc
    w = float(ski.width_at(problem.x_b)) / 2
    k = problem.k

    def moment(theta):
        b = math.sin(abs(theta))
        e = _edge_depth_solve(q, w, abs(theta), k)
        s = strip_integrals(e - b * w, b, w, k)
        return -float(s["T"]) * lc * (1 if theta >= 0 else -1)

    target = L.Mx
    m_max = moment(MAX_ROLL)
    if abs(target) >= m_max:
        return math.copysign(MAX_ROLL * 0.98, target)
    if target == 0:
        return 0.0
    return math.copysign(brentq(lambda t: moment(t) - abs(target), 1e-9, MAX_ROLL, xtol=1e-10),
                         target)


def _check_load(ski: Ski, load: StaticLoad, x_b: float, weight: float):
    L = ski.length
    half = load.plate_length / 2
    if not (half <= x_b <= L - half):
        raise SpecError("load.binding_xi", x_b,
                        f"the plate ({load.plate_length:g} m) must lie on the ski (0 to {L:g} m)")
    if load.Fz + weight <= 0:
        raise SpecError("load.Fz", load.Fz,
                        "the snow cannot carry this load: Fz plus the ski's weight must press the "
                        "ski onto the snow (be positive)")
    lever = 0.5 * ski.contact_length
    if abs(load.My) >= (load.Fz + weight) * lever:
        raise SpecError("load.My", load.My,
                        "the snow cannot carry this load: |My| exceeds (Fz + weight) x half the "
                        f"contact length = {(load.Fz + weight) * lever:.4g} N m, the ski would "
                        "tip over its shovel or tail")
    if load.Mx is not None:
        w_max = float(ski.width.max()) / 2
        if abs(load.Mx) >= (load.Fz + weight) * w_max:
            raise SpecError("load.Mx", load.Mx,
                            "the snow cannot carry this load: |Mx| exceeds (Fz + weight) x "
                            f"half-width = {(load.Fz + weight) * w_max:.4g} N m, the ski would "
                            "roll over its edge")


def solve_pressure(ski: Ski, snow: Snow, load: StaticLoad, solver: PressureSolver | None = None):
    """Pressure under an edged ski on the linear foundation p = k d (seed 000).

    Parameters
    ----------
    ski : Ski
        Stiffness, mass and geometry tables.
    snow : Snow
        Uses ``snow.k``, the foundation stiffness. [N/m^3]
    load : StaticLoad
        Fz [N], Mx [N m] or edge_angle [rad], My [N m], binding_xi [m], plate_length [m].
    solver : PressureSolver, optional
        Numerical settings.

    Returns
    -------
    xarray.Dataset
        Fields along the ski (``xi``) and over the running surface (``xi``, ``eta``); the scalar
        summary in ``attrs`` (see :func:`pressure_summary`).

    Raises
    ------
    SpecError
        A load the snow cannot carry (Fz + weight <= 0, the ski rolls over its edge).
    SolverError
        Newton's method did not converge.
    """
    t0 = time.perf_counter()
    solver = solver or PressureSolver()
    mesh = _mesh(ski, solver)
    x_b = load.binding_xi
    if x_b is None:
        x_b = float(ski.extras.get("mounting_xi",
                                   0.5 * (ski.tail_contact_xi + ski.shovel_contact_xi)))
    problem = _Problem(mesh, snow.k, load, x_b)
    _check_load(ski, load, x_b, problem.weight)
    edge_mode = load.edge_angle is not None
    theta0 = load.edge_angle if edge_mode else _roll_estimate(problem, ski)
    try:
        u, Mx, iterations, rnorm = _newton_from(problem, _initial_guess, theta0, solver)
    except SolverError:
        try:
            u, Mx, iterations, rnorm = _newton_from(problem, _rigid_guess, theta0, solver)
        except SolverError:
            if edge_mode:
                raise
            u, Mx, iterations, rnorm = _solve_by_roll_bracketing(problem, ski, snow, load,
                                                                 x_b, solver)
    elapsed = time.perf_counter() - t0
    return _dataset(problem, u, Mx, iterations, rnorm, elapsed, solver)


def _newton_from(problem: _Problem, guess, theta0: float, solver: PressureSolver):
    """Newton's method from one of the starting shapes; in edge-angle mode the starting Mx is
    the snow's moment on that shape."""
    u = guess(problem, theta0)
    edge_mode = problem.load.edge_angle is not None
    if edge_mode:
        _, _, t = problem.residual(u, 0.0)
        Mx = float(np.sum(problem.mesh.weight * -t["strip"]["T"]))
    else:
        Mx = problem.load.Mx
    return _newton(problem, u, Mx, edge_mode, solver)


def _solve_by_roll_bracketing(problem: _Problem, ski, snow, load, x_b, solver):
    """Mx mode, robust fallback: find the edge angle whose holding moment is Mx by bracketing
    over prescribed-angle solves, then polish with Newton in Mx mode from there."""
    sign = 1.0 if load.Mx >= 0 else -1.0

    def holding(theta):
        trial = StaticLoad(Fz=load.Fz, My=load.My, edge_angle=theta, binding_xi=x_b,
                           plate_length=load.plate_length)
        sub = _Problem(problem.mesh, problem.k, trial, x_b)
        try:
            return _newton_from(sub, _initial_guess, theta, solver)
        except SolverError:
            return _newton_from(sub, _rigid_guess, theta, solver)

    # the holding moment rises with the angle, peaks (near 80 deg on the presets) and falls
    # again as the ski stands on its edge; the stable solution is the lowest angle that holds Mx
    angles = np.radians([2.0, 10, 20, 30, 40, 50, 60, 70, 75, 80, 84, 87])
    moments = []
    for th in angles:
        try:
            moments.append(sign * holding(sign * th)[1])
        except SolverError:
            moments.append(float("nan"))
    moments = np.array(moments)
    cap = np.nanmax(moments) if np.any(np.isfinite(moments)) else float("nan")
    target = abs(load.Mx)
    if not target < cap:
        raise SpecError("load.Mx", load.Mx,
                        "the snow cannot carry this load: the ski would roll over its edge; at "
                        f"Fz = {load.Fz:g} N the largest edging moment is about {cap:.4g} N m")
    above = np.nonzero(np.nan_to_num(moments, nan=-np.inf) >= target)[0][0]
    lo = 0.0 if above == 0 else angles[above - 1]
    theta = brentq(lambda th: sign * holding(sign * th)[1] - target, lo, angles[above],
                   xtol=1e-10)
    u, mx, it, r = holding(sign * theta)
    try:
        u, mx, it2, r = _newton(problem, u, load.Mx, False, solver)
        it += it2
    except SolverError:
        pass  # keep the bracketed solution: its Mx matches to the bracketing tolerance
    return u, mx, it, r


def _solve_step(problem, J, R, u, edge_mode, theta_target):
    if not edge_mode:
        return scipy.linalg.solve_banded((BAND, BAND), J, -R, check_finite=False), 0.0
    rhs = np.column_stack([-R, problem.f_mx])
    y = scipy.linalg.solve_banded((BAND, BAND), J, rhs, check_finite=False)
    c = problem.theta_b_vector
    r_c = c @ u - theta_target
    dmx = (-r_c - c @ y[:, 0]) / (c @ y[:, 1])
    return y[:, 0] + dmx * y[:, 1], dmx


def _merit(problem, R, u, edge_mode, theta_target):
    r = R * problem.row_scale
    val = float(r @ r)
    if edge_mode:
        val += float((problem.theta_b_vector @ u - theta_target) ** 2)
    return val


def _newton(problem: _Problem, u, Mx, edge_mode, solver: PressureSolver):
    theta_target = problem.load.edge_angle if edge_mode else 0.0
    tol = solver.tolerance
    R, J, _ = problem.residual(u, Mx, jacobian=True)
    merit = _merit(problem, R, u, edge_mode, theta_target)
    abs_band = np.abs(problem.mesh.stiffness_band)
    damped = 0  # consecutive iterations whose line search cut the step below 1/1000
    for it in range(1, solver.max_iterations + 1):
        # round-off floor of the residual: stiff skis (EI ~ 1e9 in the rigid limit) cannot
        # reach an absolute tolerance, so the test is relative to |K| |u|
        floor = 2.5e-16 * float(np.max(problem.mesh.band_matvec(abs_band, np.abs(u))
                                     * problem.row_scale))
        target = max(tol, floor)
        try:
            du, dmx = _solve_step(problem, J, R, u, edge_mode, theta_target)
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise SolverError(f"singular Jacobian at Newton iteration {it}: the ski has lost "
                              "contact with the snow") from exc
        if not np.all(np.isfinite(du)):
            raise SolverError(f"non-finite Newton step at iteration {it}")
        alpha = 1.0
        for _ in range(40):
            u_new = u + alpha * du
            Mx_new = Mx + alpha * dmx
            R_new, _, _ = problem.residual(u_new, Mx_new)
            merit_new = _merit(problem, R_new, u_new, edge_mode, theta_target)
            if merit_new <= (1 - 1e-4 * alpha) * merit or merit_new < target**2:
                break
            alpha *= 0.5
        else:
            if math.sqrt(merit) < 1e3 * target:  # stagnated at the round-off floor
                return u, Mx, it, math.sqrt(merit)
            raise SolverError(f"line search failed at Newton iteration {it} "
                              f"(scaled residual {math.sqrt(merit):.3g})")
        u, Mx, merit = u_new, Mx_new, merit_new
        damped = damped + 1 if alpha < 1e-3 else 0
        if damped >= 8:  # crawling: this start will not converge, let the caller try another
            raise SolverError(f"Newton's method stagnated at iteration {it} "
                              f"(scaled residual {math.sqrt(merit):.3g})")
        step = max(float(np.max(np.abs(alpha * du[0::3]))) / 1e-3,
                   float(np.max(np.abs(alpha * du[2::3]))))
        R, J, _ = problem.residual(u, Mx, jacobian=True)
        merit = _merit(problem, R, u, edge_mode, theta_target)
        if math.sqrt(merit) < target or (step < 1e-12 and math.sqrt(merit) < 1e3 * target):
            return u, Mx, it, math.sqrt(merit)
    raise SolverError(f"Newton's method did not converge in {solver.max_iterations} iterations "
                      f"(scaled residual {math.sqrt(merit):.3g}); try more iterations or a finer "
                      "mesh")


def _dataset(problem: _Problem, u, Mx, iterations, rnorm, elapsed, solver: PressureSolver):
    import xarray as xr

    from .. import __version__

    mesh, k, load, x_b = problem.mesh, problem.k, problem.load, problem.x_b
    ski = mesh.ski
    t = problem.point_terms(u, jacobian=False)
    s = t["strip"]
    W = mesh.weight
    # --- scalars from the quadrature (consistent with equilibrium)
    normal_force = float(np.sum(W * s["F"]))
    arm = mesh.x - x_b
    equilibrium = {
        "weight_normal_N": float(np.sum(W * t["qw"])),
        "snow_moment_y_Nm": float(np.sum(W * s["F"] * arm)),
        "weight_moment_y_Nm": float(np.sum(W * t["qw"] * arm)),
        "snow_torque_Nm": float(np.sum(W * s["T"])),
    }
    area = float(np.sum(W * s["width"]))
    length = float(np.sum(W * (s["width"] > 0)))
    # --- output grid
    xi = np.linspace(0.0, ski.length, solver.n_elements * solver.output_per_element + 1)
    ev = mesh.evaluate(u, xi)
    h, th = ev["h"], ev["theta"]
    w = ski.width_at(xi) / 2
    c = ski.interp("camber", xi)
    a = (h - c) * np.cos(th)
    b = np.sin(th)
    w_max = float(ski.width.max()) / 2
    eta = np.linspace(-w_max, w_max, solver.n_eta)
    d = np.maximum(0.0, a[:, None] - b[:, None] * eta[None, :])
    outside = np.abs(eta[None, :]) > w[:, None] * (1 + 1e-12)
    d = np.where(outside, np.nan, d)
    pressure = k * d
    so = strip_integrals(a, b, w, k)
    lower = np.where(th >= 0, -1.0, 1.0)  # eta of the loaded edge / w
    edge_depth = a - b * lower * w
    # peak: the deepest point is always on an edge (d is linear in eta)
    hq, thq = t["h"].ravel(), t["theta"].ravel()
    wq = mesh.half_width.ravel()
    aq = (hq - mesh.camber.ravel()) * np.cos(thq)
    bq = np.sin(thq)
    lq = np.where(thq >= 0, -1.0, 1.0)
    dq = aq - bq * lq * wq
    cand_d = np.concatenate([dq, edge_depth])
    cand_x = np.concatenate([mesh.x.ravel(), xi])
    cand_eta = np.concatenate([lq * wq, lower * w])
    i_peak = int(np.argmax(cand_d))
    peak_depth = max(float(cand_d[i_peak]), 0.0)
    # carved radius: the loaded edge projected on the snow surface, where it is in contact
    edge_y = (h - c) * np.sin(th) + lower * w * np.cos(th)
    touching = edge_depth > 0
    if np.count_nonzero(touching) >= 3:
        _, _, carved, _ = fit_circle(xi[touching], edge_y[touching])
    else:
        carved = float("nan")
    theta_b = float(problem.theta_b_vector @ u)
    line = np.interp(xi, [ski.tail_contact_xi, ski.shovel_contact_xi],
                     np.interp([ski.tail_contact_xi, ski.shovel_contact_xi], xi, h))
    summary = {
        "edge_angle_deg": math.degrees(theta_b),
        "peak_pressure_Pa": k * peak_depth,
        "peak_xi_m": float(cand_x[i_peak]),
        "peak_eta_m": float(cand_eta[i_peak]),
        "contact_area_m2": area,
        "contact_length_m": length,
        "normal_force_N": normal_force,
        "max_penetration_m": peak_depth,
        "Mx_Nm": float(Mx),
        "My_Nm": load.My,
        "Fz_N": load.Fz,
        "ski_weight_N": problem.weight,
        "carved_radius_m": carved,
        "howe_radius_m": ski.sidecut_radius * math.cos(theta_b),
        "sidecut_radius_m": ski.sidecut_radius,
        "binding_xi_m": x_b,
        "twist_range_deg": math.degrees(float(np.ptp(th))),
        "k_N_m3": k,
        "iterations": int(iterations),
        "scaled_residual": rnorm,
        "solve_time_s": elapsed,
    }

    def var(dims, values, units, long_name):
        return (dims, np.asarray(values), {"units": units, "long_name": long_name})

    ds = xr.Dataset(
        {
            "pressure": var(("xi", "eta"), pressure, "Pa",
                            "snow pressure on the running surface (NaN outside the ski)"),
            "penetration": var(("xi", "eta"), d, "m",
                               "penetration normal to the snow surface (NaN outside the ski)"),
            "displacement": var("xi", h, "m", "base centre line displacement towards the snow "
                                "along the base normal (rigid motion included)"),
            "deflection": var("xi", h - line, "m", "bending deflection towards the snow relative "
                              "to the line through the contact points"),
            "edge_angle": var("xi", th, "rad", "edge angle"),
            "twist": var("xi", th - theta_b, "rad", "torsion twist relative to the binding"),
            "line_load": var("xi", so["F"], "N/m", "snow line load (integral of p across width)"),
            "torque": var("xi", so["T"], "N m/m",
                          "snow torque per length about the long axis (integral of p eta)"),
            "contact_width": var("xi", so["width"], "m", "width of the contact strip"),
            "half_width": var("xi", w, "m", "half-width of the running surface"),
            "camber": var("xi", c, "m", "unloaded base height above the contact-point line"),
            "edge_x": var("xi", xi, "m", "loaded edge projected on the snow: along the ski"),
            "edge_y": var("xi", edge_y, "m", "loaded edge projected on the snow: across"),
            "edge_penetration": var("xi", np.maximum(edge_depth, 0), "m",
                                    "penetration of the loaded edge"),
        },
        coords={
            "xi": ("xi", xi, {"units": "m", "long_name": "distance from the tail end"}),
            "eta": ("eta", eta, {"units": "m",
                                 "long_name": "across the base, right edge (-) to left edge (+)"}),
        },
    )
    ds.attrs.update({key: (float(v) if isinstance(v, float) else v) for key, v in summary.items()})
    ds.attrs.update(equilibrium)
    ds.attrs["skisim_version"] = __version__
    ds.attrs["model"] = "seed 000 static beam on p = k d foundation"
    ds.attrs["ski_name"] = ski.name
    ds.attrs["solver"] = json.dumps(asdict(solver))
    return ds


SUMMARY_KEYS = (
    "edge_angle_deg", "peak_pressure_Pa", "peak_xi_m", "peak_eta_m", "contact_area_m2",
    "contact_length_m", "normal_force_N", "max_penetration_m", "Mx_Nm", "My_Nm", "Fz_N",
    "ski_weight_N", "carved_radius_m", "howe_radius_m", "sidecut_radius_m", "binding_xi_m",
    "twist_range_deg", "k_N_m3", "iterations", "scaled_residual", "solve_time_s",
)


def pressure_summary(ds) -> dict:
    """The scalar results of :func:`solve_pressure` as a plain dict (JSON-ready)."""
    return {key: ds.attrs[key] for key in SUMMARY_KEYS}
