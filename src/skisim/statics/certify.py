"""Independent check of a static solution before it is reported.

Newton drives the residual of its own assembly to zero, so re-checking that residual proves
nothing. Here the output fields (h, theta evaluated from the nodal solution, the ski's tables
interpolated afresh) are integrated as forces and moments, not through the residual vector:

1. on the model's quadrature stations (Gauss-Legendre, ``n_contact_points`` per element): the
   normal force, the moment about the transverse axis through the binding and the moment about
   the long axis must balance the applied loads (with the ski's weight) within
   :data:`TOLERANCE` of the load capacity scale (or :data:`ROUND_OFF_FACTOR` times the round-off
   floor of K u for near-rigid skis): this is ``equilibrium_error``;
2. on a fine independent rule (:data:`FINE_POINTS` points on :data:`FINE_SUBINTERVALS` parts of
   every element): the same balances measure the quadrature error of the mesh, which must stay
   below :data:`QUADRATURE_TOLERANCE`;
3. every field finite, |edge angle| < 90 deg everywhere.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..specs import GRAVITY
from . import kernel
from .mesh import gauss_legendre
from .problem import StaticProblem

#: Largest relative equilibrium error of a certified solution, on the model's own rule.
TOLERANCE = 1e-6
#: Near-rigid skis (EI ~ 1e9 N m^2) cannot balance better than the round-off of K u: the bound is
#: then this factor times Newton's round-off floor of the scaled residual (2.5e-16 |K| |u|, |u|
#: clipped to physical bounds so that a runaway state cannot widen it).
ROUND_OFF_FACTOR = 10.0
#: Largest relative difference between the model's rule and a 2 x 5-point rule per element on
#: the same output field: the quadrature error of the discretisation (measured 5e-4 on the
#: seed 000 case at 60 elements, where the linearly interpolated tables and the contact boundary
#: put kinks inside elements); beyond 1 % the mesh does not resolve the contact.
QUADRATURE_TOLERANCE = 1e-2
FINE_SUBINTERVALS = 2
FINE_POINTS = 5


@dataclass(frozen=True)
class Certificate:
    """Result of :func:`certify`."""

    certified: bool
    equilibrium_error: float  #: max relative error of the three balances, model's rule [-]
    quadrature_error: float  #: same on the fine rule: the discretisation's quadrature error [-]
    tolerance: float  #: bound applied to equilibrium_error [-]
    failed: str  #: which check failed ("" if certified)


def rule_points(nodes, subintervals: int, points: int):
    """Stations [m] and weights [m] of composite Gauss-Legendre with ``points`` points on each
    of ``subintervals`` equal parts of every element between ``nodes`` [m]."""
    cuts = np.linspace(nodes[:-1], nodes[1:], subintervals + 1, axis=1)
    lo, hi = cuts[:, :-1].ravel(), cuts[:, 1:].ravel()
    g, gw = gauss_legendre(points)
    x = (lo[:, None] + (hi - lo)[:, None] * (g + 1) / 2).ravel()
    w = ((hi - lo)[:, None] * gw / 2).ravel()
    return x, w


@dataclass(frozen=True, eq=False)
class Rule:
    """A quadrature rule along the ski with the output fields' shape functions and the ski's
    tables at its stations (built once per mesh from the shape functions and the tables, not
    from the residual's assembly tables)."""

    x: np.ndarray  #: stations [m]
    w: np.ndarray  #: weights [m]
    dofs: np.ndarray  #: the six global unknowns of each station's element
    n_h: np.ndarray  #: h at a station from those unknowns [m]
    n_theta: np.ndarray  #: theta likewise [rad]
    camber: np.ndarray  #: [m]
    half_width: np.ndarray  #: [m]
    weight_per_length: np.ndarray  #: g times mass per length [N/m]

    @classmethod
    def on(cls, mesh, subintervals: int, points: int) -> Rule:
        """The rule of ``points`` Gauss points on ``subintervals`` parts of every element."""
        def stations():
            x, w = rule_points(mesh.nodes, subintervals, points)
            return (x, w, *mesh.station_shapes(x))

        x, w, dofs, n_h, n_theta = mesh.shared("rule", subintervals, points, build=stations)
        ski = mesh.ski
        return cls(x, w, dofs, n_h, n_theta, ski.interp("camber", x),
                   ski.interp("width", x) / 2, GRAVITY * ski.interp("mass_per_length", x))

    def balances(self, problem: StaticProblem, u) -> tuple[float, float, float, float]:
        """The output fields of ``u`` integrated over the rule: net normal force [N], its
        moment about the binding [N m], the snow's torque about the long axis [N m] and
        max |theta| [rad] (:func:`skisim.statics.kernel.rule_balances`)."""
        return kernel.rule_balances(u, self.dofs, self.n_h, self.n_theta, self.w,
                                    self.x - problem.x_b, self.camber, self.half_width,
                                    self.weight_per_length, problem.k)


def _rules(mesh) -> tuple[Rule, Rule]:
    """The model's rule and the fine rule on ``mesh`` (built once per mesh)."""
    return mesh.own("rules", build=lambda: (Rule.on(mesh, 1, mesh.n_points),
                                            Rule.on(mesh, FINE_SUBINTERVALS, FINE_POINTS)))


def balance_errors(problem: StaticProblem, u, Mx: float, rule: Rule,
                   balances=None) -> tuple[float, float, float]:
    """Relative errors of the normal force, My about the binding and Mx about the long axis,
    integrating the output fields of ``u`` with ``rule`` (``balances``: its
    :meth:`Rule.balances` if already evaluated). Scales: the load capacities (Fz + weight),
    (Fz + weight) l_c / 2 and (Fz + weight) w_max."""
    ski = problem.mesh.ski
    force, moment, torque, _ = balances or rule.balances(problem, u)
    force_scale = problem.force_ref
    return (
        abs(force - problem.Fz) / force_scale,
        abs(moment - problem.My) / (force_scale * 0.5 * ski.contact_length),
        abs(torque + Mx) / (force_scale * float(ski.width.max()) / 2),
    )


def certify(problem: StaticProblem, u, Mx: float) -> Certificate:
    """Check a solution ``u`` under the moment ``Mx`` [N m] from its output fields."""
    if not (np.all(np.isfinite(u)) and math.isfinite(Mx)):
        return Certificate(False, math.inf, math.inf, TOLERANCE, "finite fields")
    model, fine = _rules(problem.mesh)
    fine_balances = fine.balances(problem, u)
    if not fine_balances[3] < math.pi / 2:
        return Certificate(False, math.inf, math.inf, TOLERANCE, "|edge angle| < 90 deg")
    errors = balance_errors(problem, u, Mx, model)
    quadrature = max(balance_errors(problem, u, Mx, fine, fine_balances))
    tolerance = max(TOLERANCE, ROUND_OFF_FACTOR * problem.residual_floor(u))
    names = ("normal force", "moment My about the binding", "moment Mx about the long axis")
    failed = [n for n, e in zip(names, errors, strict=True) if not e <= tolerance]
    if not quadrature <= QUADRATURE_TOLERANCE:
        failed.append("quadrature error of the mesh")
    return Certificate(not failed, max(errors), quadrature, tolerance, ", ".join(failed))
