"""Packaged data: materials, ski presets, snow presets (each with its provenance).

Pure data and their readers, nothing built here (no import of skisim beyond
:mod:`skisim.specs`, the bottom layer):

- :data:`MATERIALS`, :func:`materials_table`, :func:`material` - ``materials.toml``;
- :data:`SKI_PRESETS`, :func:`ski_preset_dict` - ``skis/<name>.toml``, each in the construction
  form of the ``[ski]`` config section (SI units). The built presets are
  :func:`skisim.construction.ski_preset` (cached);
- :data:`SNOW_PRESETS`, :func:`snow_preset` (a :class:`~skisim.specs.Snow`; a snow preset is a
  handful of numbers, so it is a spec right away), :func:`snow_preset_values` - :mod:`.snow`.
"""

from __future__ import annotations

import copy
import functools
import tomllib
from importlib import resources

from skisim.specs.construction import Material
from skisim.specs.ski import SpecError

from .snow import SNOW_PRESETS, snow_preset, snow_preset_values

__all__ = ["MATERIALS", "SKI_PRESETS", "SNOW_PRESETS", "material", "materials_table",
           "ski_preset_dict", "snow_preset", "snow_preset_values"]

SKI_PRESETS: tuple[str, ...] = ("xt165", "carver170", "xt165_1ti")


def _read_toml(*parts: str) -> dict:
    with resources.files(__name__).joinpath(*parts).open("rb") as fh:
        return tomllib.load(fh)


@functools.lru_cache(maxsize=1)
def _materials_table() -> dict:
    return _read_toml("materials.toml")


def materials_table() -> dict:
    """The packaged materials as ``{name: {"E": Pa, "G": Pa, "rho": kg/m^3, ...}}`` (a copy)."""
    return copy.deepcopy(_materials_table())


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
    """The raw construction dict of a ski preset (a fresh copy; SI units).

    Raises
    ------
    SpecError
        ``ski.preset``: unknown name, with the valid names.
    """
    if name not in SKI_PRESETS:
        raise SpecError("ski.preset", name, f"unknown preset; valid: {', '.join(SKI_PRESETS)}")
    return _read_toml("skis", f"{name}.toml")


def __getattr__(name: str):
    if name == "MATERIALS":  # read on first use: importing skisim.data reads no file
        return tuple(_materials_table())
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
