"""Statics (seed 000): the ski as a free-free beam with torsion on a one-sided snow foundation."""

from .circle import fit_circle
from .foundation import penetration, strip_integrals
from .solver import SUMMARY_KEYS, PressureSolver, SolverError, pressure_summary, solve_pressure

__all__ = [
    "PressureSolver", "SolverError", "solve_pressure", "pressure_summary", "SUMMARY_KEYS",
    "strip_integrals", "penetration", "fit_circle",
]
