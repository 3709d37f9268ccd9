"""Spec builders shared by the cases: the sections of a resolved config -> frozen specs.

``build_ski(cfg)``, ``build_snow(cfg)``, ``build_load(cfg)`` and ``build_solver(cfg)`` turn the
``[ski]``, ``[snow]``, ``[load]`` and ``[solver]`` sections of a *resolved* config
(:func:`skisim.io.config.load_config`: SI numbers, radians) into the specs of
:mod:`skisim.specs`. ``given(section)`` is the one helper that drops a section's unset (None)
keys before they become a spec's keyword arguments, so the spec's own defaults apply.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Mapping
from functools import lru_cache

__all__ = ["build_load", "build_ski", "build_snow", "build_solver", "given", "CaseClock"]

#: Keys of ``[ski]`` that scale the stiffness tables instead of describing the ski.
SKI_SCALE_KEYS = ("stiffness_scale", "EI_scale", "GJ_scale")


def given(section: Mapping | None) -> dict:
    """The keys of a config section that are set (not None), as a new dict.

    Parameters
    ----------
    section : mapping or None
        A resolved config section (None: the section is absent).
    """
    return {k: v for k, v in (section or {}).items() if v is not None}


def _section(cfg: Mapping, name: str) -> dict:
    if name in cfg:
        return cfg[name]
    from skisim.io.config import load_config

    return load_config(cfg)[name]


def stiffness_factors(section: Mapping) -> tuple[float, float]:
    """(EI factor, GJ factor) of a resolved ``[ski]`` section: ``stiffness_scale`` times
    ``EI_scale`` and ``GJ_scale`` (THE way to scale a ski's stiffness, for every command). [-]"""
    both = section.get("stiffness_scale", 1.0)
    return both * section.get("EI_scale", 1.0), both * section.get("GJ_scale", 1.0)


@lru_cache(maxsize=64)
def _ski_from_json(section_json: str):
    """Build (and cache) the Ski of a resolved [ski] section, given as sorted JSON."""
    section = json.loads(section_json)
    scale_ei, scale_gj = stiffness_factors(section)
    if "preset" in section:
        from skisim.data import ski_preset

        ski = ski_preset(section["preset"])
    elif "table" in section:
        from skisim.specs import Ski

        ski = Ski(name=section.get("name", "table"), provenance="tables from the config",
                  **section["table"])
    else:
        from skisim.construction import build_ski as build_from_construction
        from skisim.construction import construction_from_dict

        construction = {k: v for k, v in section.items() if k not in SKI_SCALE_KEYS}
        ski = build_from_construction(construction_from_dict(construction))
    if "name" in section and ski.name != section["name"]:
        ski = ski.replace(name=section["name"])
    if (scale_ei, scale_gj) != (1.0, 1.0):
        ski = ski.scaled(EI=scale_ei, GJ=scale_gj)
    return ski


def build_ski(cfg: Mapping):
    """The :class:`skisim.specs.Ski` of a config's ``[ski]`` section (cached per section).

    Parameters
    ----------
    cfg : dict
        A resolved config (see :func:`skisim.io.config.load_config`); a raw one is resolved.
    """
    return _ski_from_json(json.dumps(_section(cfg, "ski"), sort_keys=True))


def build_snow(cfg: Mapping):
    """The :class:`skisim.specs.Snow` of a config's ``[snow]`` section: the preset's values with
    the explicit keys replacing them.

    Parameters
    ----------
    cfg : dict
        A resolved config; a raw one is resolved.
    """
    from skisim.specs import Snow

    section = dict(cfg.get("snow") or _section(cfg, "snow"))
    preset = section.pop("preset", None)
    if preset is None:
        return Snow(**section)
    from skisim.data import snow_preset

    base = snow_preset(preset)
    if not section:
        return base
    return dataclasses.replace(base, provenance=base.provenance + "; changed in the config: "
                               + ", ".join(sorted(section)), **section)


def build_load(cfg: Mapping):
    """The :class:`skisim.specs.StaticLoad` of a config's ``[load]`` section.

    Parameters
    ----------
    cfg : dict
        A resolved ``pressure`` config.
    """
    from skisim.specs import StaticLoad

    section = cfg.get("load")
    if section is None:
        from skisim.io.config import ConfigError

        raise ConfigError("load", None, "missing section: give [load] with Fz and Mx or "
                          "edge_angle")
    return StaticLoad(**section)


def build_solver(cfg: Mapping):
    """The :class:`skisim.statics.PressureSolver` of a config's ``[solver]`` section.

    Parameters
    ----------
    cfg : dict
        A resolved ``pressure`` config (``[solver]`` may be absent: the defaults).
    """
    from skisim.statics import PressureSolver

    return PressureSolver(**(cfg.get("solver") or {}))


class CaseClock:
    """Wall-clock phases of one case: ``mark(name)`` closes the phase since the last mark.

    ``elapsed()`` is the wall time since the clock started [s]; ``phases`` maps each marked
    phase to its duration [s].
    """

    def __init__(self):
        self.start = time.perf_counter()
        self._last = self.start
        self.phases: dict[str, float] = {}

    def mark(self, name: str) -> float:
        """Close the phase ``name`` (from the previous mark to now); returns its length. [s]"""
        now = time.perf_counter()
        self.phases[name] = now - self._last
        self._last = now
        return self.phases[name]

    def elapsed(self) -> float:
        """Wall time since the clock started. [s]"""
        return time.perf_counter() - self.start
