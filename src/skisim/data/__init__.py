"""Packaged data: materials, ski presets (TOML files with provenance) and their loaders.

- :data:`MATERIALS`, :func:`material` - ``materials.toml``;
- :data:`SKI_PRESETS`, :func:`ski_preset`, :func:`ski_preset_construction` - ``skis/<name>.toml``,
  each in the construction form of the ``[ski]`` config section, built with
  :func:`skisim.construction.build_ski` (cached: a preset is built once per process);
- ``snow_preset`` / ``SNOW_PRESETS`` are forwarded lazily from :mod:`skisim.data.snow`.

This is the only package below the CLI that reads files, and it reads only its own package data.
"""

from __future__ import annotations

import functools
import importlib
import tomllib
from importlib import resources

from skisim.specs.construction import Construction, Material
from skisim.specs.ski import Ski, SpecError

SKI_PRESETS: tuple[str, ...] = ("xt165", "carver170", "xt165_1ti")


def _read_toml(*parts: str) -> dict:
    with resources.files(__name__).joinpath(*parts).open("rb") as fh:
        return tomllib.load(fh)


@functools.lru_cache(maxsize=1)
def _materials_table() -> dict:
    return _read_toml("materials.toml")


def _material_names() -> tuple[str, ...]:
    return tuple(_materials_table())


def material(name: str) -> Material:
    """A packaged material by name (see ``materials.toml``).

    Raises
    ------
    SpecError
        ``material`` unknown name, with the valid names.
    """
    table = _materials_table()
    if name not in table:
        raise SpecError("material", name, f"unknown material; valid: {', '.join(table)}")
    entry = table[name]
    return Material(E=entry["E"], G=entry["G"], rho=entry["rho"], name=name,
                    field=f"material.{name}")


def ski_preset_dict(name: str) -> dict:
    """The raw construction dict of a ski preset (a fresh copy; SI units)."""
    if name not in SKI_PRESETS:
        raise SpecError("ski.preset", name, f"unknown preset; valid: {', '.join(SKI_PRESETS)}")
    return _read_toml("skis", f"{name}.toml")


@functools.lru_cache(maxsize=16)
def ski_preset_construction(name: str) -> Construction:
    """The validated :class:`Construction` of a ski preset."""
    from skisim.construction import construction_from_dict

    return construction_from_dict(ski_preset_dict(name), prefix=f"data.skis.{name}")


@functools.lru_cache(maxsize=16)
def ski_preset(name: str) -> Ski:
    """A packaged ski preset, built from its layup (cached).

    Parameters
    ----------
    name : str
        One of :data:`SKI_PRESETS`: ``"xt165"`` (seed 002's ski, two titanal sheets),
        ``"carver170"`` (seed 001's ski, same layup), ``"xt165_1ti"`` (xt165 without the upper
        titanal sheet).

    Returns
    -------
    Ski
        Frozen; its arrays are read-only, so sharing the cached object is safe.

    Raises
    ------
    SpecError
        ``ski.preset``: unknown name, with the valid names.
    """
    if name not in SKI_PRESETS:
        raise SpecError("ski.preset", name, f"unknown preset; valid: {', '.join(SKI_PRESETS)}")
    from skisim.construction import build_ski

    return build_ski(ski_preset_construction(name))


def __getattr__(name: str):
    if name == "MATERIALS":
        return _material_names()
    if name in ("snow_preset", "SNOW_PRESETS"):
        return getattr(importlib.import_module(f"{__name__}.snow"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
