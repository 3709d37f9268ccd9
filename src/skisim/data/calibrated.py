"""Calibrated values of unstated inputs, as named presets with their provenance.

Each ``calibrated_presets/<name>.toml`` was written by ``skisim calibrate-model`` (see
``docs/validation/calibration.md``): ``[values]`` maps dotted config keys to SI values,
``[provenance]`` says how they were obtained (study, fit half, held-out half, optimiser, the fit
and the prediction errors, the defaults' errors, skisim version, date). The defaults of the
model are not changed by a preset; apply one with ``--set`` (:func:`calibrated_overrides` gives
the strings) or as a study's ``--set`` options.
"""

from __future__ import annotations

import tomllib
from importlib import resources

from skisim.specs.ski import SpecError

#: The packaged calibrated presets.
CALIBRATED_PRESETS: tuple[str, ...] = ("seed001-narrow", "seed002-calibrated")


def calibrated_preset(name: str) -> dict:
    """The preset ``name``: ``{"name", "values": {dotted key: SI value}, "provenance": {...}}``.

    Raises
    ------
    SpecError
        ``calibrated_preset``: unknown name, with the valid names.
    """
    if name not in CALIBRATED_PRESETS:
        raise SpecError("calibrated_preset", name,
                        f"unknown preset; valid: {', '.join(CALIBRATED_PRESETS)}")
    path = resources.files(__package__).joinpath("calibrated_presets", f"{name}.toml")
    with path.open("rb") as handle:
        return tomllib.load(handle)


def calibrated_overrides(name: str) -> list[str]:
    """The preset's values as ``--set`` strings, ``["slope.inclination=0.21", ...]``."""
    return [f"{key}={value!r}" for key, value in calibrated_preset(name)["values"].items()]
