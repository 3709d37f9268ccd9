"""Config glue of the dynamics: a resolved config dict -> specs -> simulate_turn -> summary.

``run_turn_config(cfg) -> (summary, Dataset)`` is what ``skisim.api.run("turn", cfg)``
dispatches to (a pure function of the config, so a study can run it in a worker process).
``sledge_mjcf(cfg) -> str`` is the MJCF of the configured sledge (``skisim model --mjcf``).
"""

from __future__ import annotations

from ..specs import Slope
from ..specs.dynamics import ContactSettings, DynamicsSolver, Sledge, TurnScenario

__all__ = ["specs_from_config", "run_turn_config", "sledge_mjcf"]


def _clean(section: dict | None) -> dict:
    return {k: v for k, v in (section or {}).items() if v is not None}


def specs_from_config(cfg: dict) -> dict:
    """The frozen specs of a resolved ``turn`` config.

    Returns a dict with ``scenario``, ``ski``, ``snow``, ``slope``, ``sledge``, ``solver``,
    ``contact``.
    """
    from skisim import api

    sledge_kw = _clean(cfg.get("sledge"))
    if "inertia" in sledge_kw:
        sledge_kw["inertia"] = tuple(sledge_kw["inertia"])
    return {
        "scenario": TurnScenario(**_clean(cfg.get("scenario"))),
        "ski": api.build_ski(cfg),
        "snow": api.build_snow(cfg),
        "slope": Slope(**_clean(cfg.get("slope"))),
        "sledge": Sledge(**sledge_kw),
        "solver": DynamicsSolver(**_clean(cfg.get("dynamics"))),
        "contact": ContactSettings(**_clean(cfg.get("contact"))),
    }


def run_turn_config(cfg: dict, progress=None):
    """Simulate the turn of a resolved config: ``(summary, Dataset)``.

    ``[scenario] model = "skier"`` runs seed 002's sequence of turns
    (:func:`skisim.dynamics.skier.run_skier_case`); the default, ``"sledge"``, seed 001's turn.
    """
    from skisim.analysis import turn_summary

    if (cfg.get("scenario") or {}).get("model", "sledge") == "skier":
        from .skier import run_skier_case

        return run_skier_case(cfg, progress=progress)

    from .simulate import simulate_turn

    s = specs_from_config(cfg)
    ds = simulate_turn(s["scenario"], s["ski"], s["snow"], s["slope"], s["sledge"],
                       s["solver"], s["contact"], progress=progress)
    summary = turn_summary(ds)
    return summary, ds


def sledge_mjcf(cfg: dict) -> str:
    """MJCF text of the configured sledge (or skier) at its start pose (viewable in MuJoCo's
    viewer)."""
    from .simulate import prepare_sledge

    if (cfg.get("scenario") or {}).get("model", "sledge") == "skier":
        from .skier import skier_mjcf

        return skier_mjcf(cfg)

    s = specs_from_config(cfg)
    ph = prepare_sledge(s["scenario"], s["ski"], s["snow"], s["slope"], s["sledge"],
                        s["solver"], s["contact"], settle=False)
    return ph.to_xml()
