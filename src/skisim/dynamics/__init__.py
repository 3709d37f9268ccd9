"""Dynamics on MuJoCo: segmented skis, the snow-contact kernel, the seed-001 sledge.

The only skisim package that imports ``mujoco``; its modules are loaded lazily so that
``import skisim.dynamics`` stays cheap:

>>> from skisim.dynamics import simulate_turn            # doctest: +SKIP
>>> ds = simulate_turn(TurnScenario(), ski, snow, slope)  # doctest: +SKIP
"""

from __future__ import annotations

import importlib

_LAZY = {
    "simulate_turn": "skisim.dynamics.simulate",
    "prepare_sledge": "skisim.dynamics.simulate",
    "launch": "skisim.dynamics.simulate",
    "SkiPhysics": "skisim.dynamics.physics",
    "DivergenceError": "skisim.dynamics.physics",
    "build_sledge": "skisim.dynamics.model",
    "build_clamped_ski": "skisim.dynamics.model",
}

__all__ = list(_LAZY)


def __getattr__(name):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'skisim.dynamics' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)


def __dir__():
    return sorted(__all__)
