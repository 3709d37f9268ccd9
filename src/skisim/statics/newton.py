"""Newton's method with a backtracking line search on the discretised statics.

Two modes share one iteration: with ``theta_target`` None the moment Mx is given (Mx mode); with
a ``theta_target`` the edge angle at the binding is prescribed and Mx is the extra unknown, a
bordered system solved by block elimination over the band solve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kernel
from .problem import StaticProblem


def band_solve(band: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve A x = rhs with A in LAPACK band storage (2 BAND + 1, n) and rhs (n,) or (n, m):
    banded LU with partial pivoting (:func:`skisim.statics.kernel.band_solve`).

    Raises
    ------
    numpy.linalg.LinAlgError
        A is singular.
    """
    matrix = rhs.reshape(rhs.shape[0], -1)
    x, info = kernel.band_solve(band, np.ascontiguousarray(matrix, dtype=float))
    if info != 0:
        raise np.linalg.LinAlgError(f"singular band matrix (zero pivot in column {info})")
    return x.reshape(rhs.shape)


class SolverError(RuntimeError):
    """The static solver did not converge or its result failed certification (not a problem of
    the input)."""


#: Largest Newton step allowed per iteration: |dh| [m] and |dtheta| [rad] (divergence guard).
MAX_STEP_H = 0.05
MAX_STEP_THETA = 0.35


@dataclass(frozen=True)
class NewtonResult:
    """A converged Newton solve."""

    u: np.ndarray  #: nodal unknowns (h, h', theta) per node [m, -, rad]
    Mx: float  #: moment about the long axis [N m]
    iterations: int  #: Newton iterations used
    residual: float  #: scaled residual at the solution [-]
    jacobian: np.ndarray  #: band-stored dR/du at the solution

    def path_tangent(self, problem: StaticProblem) -> tuple[float, np.ndarray]:
        """dMx/dtheta_b [N m/rad] and du/dtheta_b along the equilibrium path, from the bordered
        system at the solution. dMx/dtheta_b is positive on the stable branch and passes through
        zero at the fold (returned as 0.0 with a zero tangent where J is singular)."""
        try:
            y = band_solve(self.jacobian, problem.f_mx)
        except (np.linalg.LinAlgError, ValueError):
            return 0.0, np.zeros_like(self.u)
        compliance = float(problem.theta_b_vector @ y)
        if compliance == 0 or not np.all(np.isfinite(y)):
            return 0.0, np.zeros_like(self.u)
        return 1.0 / compliance, y / compliance

    def holding_stiffness(self, problem: StaticProblem) -> float:
        """dMx/dtheta_b [N m/rad] (see :meth:`path_tangent`)."""
        return self.path_tangent(problem)[0]


def newton(problem: StaticProblem, u, Mx: float, theta_target: float | None, tolerance: float,
           max_iterations: int) -> NewtonResult:
    """Solve R(u, Mx) = 0 (and theta_b(u) = ``theta_target`` in edge-angle mode).

    Parameters
    ----------
    problem : StaticProblem
        The discretised problem.
    u : ndarray
        Starting nodal unknowns. [m, -, rad]
    Mx : float
        Given moment (Mx mode) or its starting value (edge-angle mode). [N m]
    theta_target : float or None
        Prescribed edge angle at the binding, or None for the Mx mode. [rad]
    tolerance : float
        On the scaled residual. [-]
    max_iterations : int
        Iterations before a :class:`SolverError`.

    Raises
    ------
    SolverError
        Singular Jacobian, divergence, failed line search, stagnation or no convergence.
    """
    counter = [0]
    try:
        return _iterate(problem, u, Mx, theta_target, tolerance, max_iterations, counter)
    finally:
        problem.newton_iterations += counter[0]


def _iterate(problem, u, Mx, theta_target, tolerance, max_iterations, counter) -> NewtonResult:
    """The compiled iteration (:func:`skisim.statics.kernel.newton_iterate`); its failures as
    SolverErrors."""
    setup = kernel.NewtonSetup(problem.k, problem.applied, problem.f_mx,
                               problem.theta_b_vector, problem.row_scale, problem.state_bounds,
                               problem.abs_stiffness_band, problem.floor_bound, MAX_STEP_H,
                               MAX_STEP_THETA)
    bordered = theta_target is not None
    status, u, Mx, it, norm, J, (theta_max, depth_max) = kernel.newton_iterate(
        np.ascontiguousarray(u, dtype=float), float(Mx), bordered,
        float(theta_target) if bordered else 0.0, float(tolerance), int(max_iterations), setup,
        problem.tables)
    counter[0] = it
    if status == kernel.CONVERGED:
        return NewtonResult(u, Mx, it, norm, J)
    raise SolverError({
        kernel.SINGULAR: f"singular Jacobian at Newton iteration {it}: the ski has lost contact "
                         "with the snow",
        kernel.NON_FINITE_STEP: f"non-finite Newton step at iteration {it}",
        kernel.LINE_SEARCH_FAILED: f"line search failed at Newton iteration {it} "
                                   f"(scaled residual {norm:.3g})",
        kernel.DIVERGED: f"Newton's method diverged at iteration {it}: edge angle "
                         f"{math.degrees(theta_max):.4g} deg, |h cos theta| {depth_max:.3g} m",
        kernel.STAGNATED: f"Newton's method stagnated at iteration {it} "
                          f"(scaled residual {norm:.3g})",
    }.get(status, f"Newton's method did not converge in {max_iterations} iterations "
                  f"(scaled residual {norm:.3g}); try more iterations or a finer mesh"))
