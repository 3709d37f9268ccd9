"""Sweeps over many loads on one ski and snow: one mesh, one set of load vectors, warm starts.

:func:`solve_batch` is the path of large statics studies: the mesh and the load vectors are built
once per (ski, solver, binding, plate), each case starts Newton from its predecessor's solution
(mirrored to the same edge) and falls back to the cold starts of :func:`skisim.statics.solve`,
and the result is the list of :meth:`PressureSolution.summary` dicts (no xarray).
"""

from __future__ import annotations

import time
from collections.abc import Iterable

import numpy as np

from ..specs import Ski, Snow, SpecError, StaticLoad
from .moment_mode import POLISH_ITERATIONS, HoldingPoint
from .newton import NewtonResult, SolverError, newton
from .problem import StaticProblem
from .solver import (
    PressureSolver,
    binding_station,
    certified_solution,
    check_load,
    mesh_for,
    solve_problem,
)
from .starts import MAX_ROLL


def _mirror(result: NewtonResult) -> NewtonResult:
    """The mirror image: theta -> -theta, Mx -> -Mx."""
    u = result.u.copy()
    u[2::3] = -u[2::3]
    return NewtonResult(u, -result.Mx, result.iterations, result.residual, result.jacobian)


def _positive(result: NewtonResult, problem) -> NewtonResult:
    """The solution mirrored to a non-negative edge angle at the binding."""
    return _mirror(result) if problem.theta_b(result.u) < 0 else result


def _warm_moment_solve(problem, Mx, previous: NewtonResult, solver):
    """Mx mode from the previous case's solution; None unless it lands on the stable branch."""
    try:
        result = newton(problem, previous.u, abs(Mx), None, solver.tolerance,
                        min(solver.max_iterations, POLISH_ITERATIONS))
    except SolverError:
        return None
    if 0 < problem.theta_b(result.u) < MAX_ROLL and result.holding_stiffness(problem) > 0:
        return result if Mx >= 0 else _mirror(result)
    return None


def _solve_case(problem, load, solver, previous):
    if previous is not None and load.Mx is not None and load.Mx != 0:
        warm = _warm_moment_solve(problem, load.Mx, previous, solver)
        if warm is not None:
            return warm
    warm_point = None
    if previous is not None and load.edge_angle is not None:
        theta = problem.theta_b(previous.u)
        warm_point = HoldingPoint(theta, previous.Mx, 0.0, np.zeros_like(previous.u), previous)
    return solve_problem(problem, load, solver, warm=warm_point)


def solve_batch(ski: Ski, snow: Snow, loads: Iterable[StaticLoad],
                solver: PressureSolver | None = None, *, errors: str = "raise") -> list[dict]:
    """Summaries of many static solves on one ski and snow, in the order of ``loads``.

    Parameters
    ----------
    ski : Ski
        The ski (one mesh for all cases).
    snow : Snow
        Uses ``snow.k``. [N/m^3]
    loads : iterable of StaticLoad
        The cases; neighbours should be close (a sweep) for the warm starts to pay.
    solver : PressureSolver, optional
        Numerical settings.
    errors : {"raise", "record"}
        "raise": the first SpecError / SolverError propagates. "record": the case's entry is
        ``{"error": message, "error_type": class name, "field": dotted field or None}``.

    Returns
    -------
    list of dict
        :meth:`PressureSolution.summary` per case (``certified`` is True for every solved case).
    """
    if errors not in ("raise", "record"):
        raise SpecError("errors", errors, "must be 'raise' or 'record'")
    solver = solver or PressureSolver()
    mesh = mesh_for(ski, solver)
    problems: dict = {}
    previous = None
    out = []
    for load in loads:
        t0 = time.perf_counter()
        x_b = binding_station(ski, load)
        try:
            base = problems.get((x_b, load.plate_length))
            if base is None:
                base = StaticProblem(mesh, snow.k, load.Fz, load.My, x_b, load.plate_length)
                problems[(x_b, load.plate_length)] = base
            problem = base.with_load(load.Fz, load.My)
            check_load(ski, load, x_b, problem.weight)
            result = _solve_case(problem, load, solver, previous)
            solution = certified_solution(problem, load, result, solver, t0)
        except (SpecError, SolverError) as exc:
            if errors == "raise":
                raise
            previous = None
            out.append({"error": str(exc), "error_type": type(exc).__name__,
                        "field": getattr(exc, "field", None)})
            continue
        previous = _positive(result, problem)
        out.append(solution.summary())
    return out
