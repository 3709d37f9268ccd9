"""The ``pressure`` case (seed 000's static pressure under an edged ski): config -> specs ->
statics -> ``(summary, Dataset)``.

``run_pressure(cfg)`` is what ``skisim.api.run("pressure", cfg)`` dispatches to;
``run_pressure(cfg, dataset=False)`` returns ``(summary, None)`` for callers that need only the
scalars (``skisim pressure --json`` without ``--out``). Every result goes through
:func:`solution`, the single place that calls the statics solver.
"""

from __future__ import annotations

from collections.abc import Mapping

from .common import build_load, build_ski, build_snow, build_solver

__all__ = ["run_pressure", "solution"]


def solution(cfg: Mapping):
    """The solved pressure case of a resolved config: an object with ``summary() -> dict`` and
    ``to_dataset() -> xarray.Dataset``.

    Parameters
    ----------
    cfg : dict
        A resolved ``pressure`` config (:func:`skisim.io.config.load_config`).
    """
    from skisim import statics

    specs = build_ski(cfg), build_snow(cfg), build_load(cfg), build_solver(cfg)
    return statics.solve(*specs)


def run_pressure(cfg: Mapping, *, progress=None, dataset: bool = True):
    """Seed 000's static case of a resolved config.

    Parameters
    ----------
    cfg : dict
        A resolved ``pressure`` config.
    progress : callable or None
        Ignored (the static solve takes milliseconds); accepted like every case.
    dataset : bool
        Build the full :class:`xarray.Dataset` (True) or return None in its place.

    Returns
    -------
    summary : dict
        :data:`skisim.statics.SUMMARY_KEYS` as plain values.
    dataset : xarray.Dataset or None
    """
    solved = solution(cfg)
    return solved.summary(), (solved.to_dataset() if dataset else None)
