"""The Python facade used by the CLI and the study runner: config dict -> specs -> results.

>>> from skisim.io.config import load_config
>>> from skisim import api
>>> cfg = load_config("examples/seed000_pressure.toml")            # doctest: +SKIP
>>> summary, ds = api.run("pressure", cfg)                           # doctest: +SKIP
>>> summary["peak_pressure_Pa"]                                      # doctest: +SKIP

``run(command, cfg)`` runs one case and returns ``(summary, dataset)``: a dict of plain scalars
(JSON-ready) and the full :class:`xarray.Dataset`. Commands are looked up in a registry:
``register_command(name, target)`` with a callable ``f(cfg) -> (dict, Dataset)`` or a lazy
``"module:function"`` string (resolved at the first call, so worker processes need no set-up).
Built in: "pressure" (statics, seed 000) and "turn" (dynamics,
``skisim.dynamics.run:run_turn_config(cfg) -> (summary, Dataset)``, resolved lazily).

``build_ski(cfg)``, ``build_snow(cfg)``, ``build_load(cfg)`` and ``build_solver(cfg)`` turn the
sections of a resolved config into the frozen specs of :mod:`skisim.specs`.
"""

from __future__ import annotations

import importlib
import json
from collections.abc import Callable
from functools import lru_cache

__all__ = [
    "COMMANDS",
    "build_load",
    "build_ski",
    "build_snow",
    "build_solver",
    "register_command",
    "resolve",
    "run",
    "run_pressure",
]

#: command name -> callable(cfg) -> (summary, Dataset), or a lazy "module:function" string.
COMMANDS: dict[str, Callable | str] = {
    "pressure": "skisim.api:run_pressure",
    "turn": "skisim.dynamics.run:run_turn_config",
}


def register_command(name: str, target: Callable | str) -> None:
    """Register the case function of a command: ``target(cfg) -> (summary, Dataset)``.

    Parameters
    ----------
    name : str
        Command name as used by ``run`` and the study files ("pressure", "turn", ...).
    target : callable or str
        The function, or ``"package.module:function"`` imported lazily at the first call.
    """
    COMMANDS[name] = target


def _command(name: str) -> Callable:
    from skisim.specs import SpecError

    target = COMMANDS.get(name)
    if target is None:
        raise SpecError("command", name, "unknown command; valid: " + ", ".join(COMMANDS))
    if isinstance(target, str):
        module_name, _, func_name = target.partition(":")
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name is not None and module_name.startswith(exc.name):
                raise SpecError("command", name, f"is not available yet ({target} is missing)"
                                ) from None
            raise
        target = getattr(module, func_name)
        COMMANDS[name] = target
    return target


def resolve(cfg, command: str | None = None) -> dict:
    """The resolved config (:func:`skisim.io.config.load_config`) of a path or dict."""
    from skisim.io.config import load_config

    return load_config(cfg, command=command)


def run(command: str, cfg) -> tuple[dict, object]:
    """Run one case.

    Parameters
    ----------
    command : str
        "pressure" (statics) or another registered command ("turn").
    cfg : dict or path
        A config (raw or resolved; it is resolved again, which is idempotent and cheap).

    Returns
    -------
    summary : dict
        Scalar results, plain Python values (JSON-ready; NaN where undefined).
    dataset : xarray.Dataset
        The full result, with the resolved config as a JSON string in ``attrs["config"]``.
    """
    func = _command(command)
    resolved = resolve(cfg, command)
    summary, ds = func(resolved)
    ds.attrs["config"] = json.dumps(resolved, sort_keys=True)
    ds.attrs["command"] = command
    return summary, ds


# --------------------------------------------------------------------------- specs
@lru_cache(maxsize=64)
def _ski_from_json(section_json: str):
    """Build (and cache) the Ski of a resolved [ski] section, given as sorted JSON."""
    section = json.loads(section_json)
    scale_ei = section.get("stiffness_scale", 1.0) * section.get("EI_scale", 1.0)
    scale_gj = section.get("stiffness_scale", 1.0) * section.get("GJ_scale", 1.0)
    if "preset" in section:
        from skisim.construction import ski_preset

        ski = ski_preset(section["preset"])
    elif "table" in section:
        from skisim.specs import Ski

        ski = Ski(name=section.get("name", "table"), provenance="tables from the config",
                  **section["table"])
    else:
        from skisim.construction import build_ski as build_from_construction
        from skisim.construction import construction_from_dict, packaged_materials

        own = ("stiffness_scale", "EI_scale", "GJ_scale")
        construction = {k: v for k, v in section.items() if k not in own}
        ski = build_from_construction(construction_from_dict(construction,
                                                             materials=packaged_materials()))
    if "name" in section and ski.name != section["name"]:
        ski = ski.replace(name=section["name"])
    if (scale_ei, scale_gj) != (1.0, 1.0):
        ski = ski.scaled(EI=scale_ei, GJ=scale_gj)
    return ski


def build_ski(cfg) -> object:
    """The :class:`skisim.specs.Ski` of a config's ``[ski]`` section (cached per section).

    Parameters
    ----------
    cfg : dict
        A resolved config (see :func:`skisim.io.config.load_config`).
    """
    section = cfg.get("ski") if "ski" in cfg else resolve(cfg)["ski"]
    return _ski_from_json(json.dumps(section, sort_keys=True))


def build_snow(cfg) -> object:
    """The :class:`skisim.specs.Snow` of a config's ``[snow]`` section: the preset's values with
    the explicit keys replacing them."""
    import dataclasses

    from skisim.specs import Snow

    section = dict(cfg.get("snow") or resolve(cfg)["snow"])
    preset = section.pop("preset", None)
    if preset is None:
        return Snow(**section)
    from skisim.data import snow_preset

    base = snow_preset(preset)
    if not section:
        return base
    return dataclasses.replace(base, provenance=base.provenance + "; changed in the config: "
                               + ", ".join(sorted(section)), **section)


def build_load(cfg) -> object:
    """The :class:`skisim.specs.StaticLoad` of a config's ``[load]`` section."""
    from skisim.io.config import ConfigError
    from skisim.specs import StaticLoad

    section = cfg.get("load")
    if section is None:
        raise ConfigError("load", None, "missing section: give [load] with Fz and Mx or "
                          "edge_angle")
    return StaticLoad(**section)


def build_solver(cfg) -> object:
    """The :class:`skisim.statics.PressureSolver` of a config's ``[solver]`` section."""
    from skisim.statics import PressureSolver

    return PressureSolver(**(cfg.get("solver") or {}))


def run_pressure(cfg: dict) -> tuple[dict, object]:
    """The seed 000 static case of a resolved config: (summary, Dataset)."""
    from skisim.statics import pressure_summary, solve_pressure

    ds = solve_pressure(build_ski(cfg), build_snow(cfg), build_load(cfg), build_solver(cfg))
    return pressure_summary(ds), ds
