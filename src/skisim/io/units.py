"""Unit strings at the configuration boundary: "2 kN", "58 deg", "0.01 N/mm^3" -> SI floats.

Everything inside skisim is plain SI (N, m, s, kg, Pa) with angles in radians. Config files may
write a quantity either as a plain number, which is taken to be in SI units already (radians for
angles), or as a string "<number> <unit expression>", converted here once, with a check that the
unit has the dimension the field expects.

Unit expressions are products and quotients of unit symbols with optional integer exponents:
``"N/mm^3"``, ``"N m"``, ``"N*m^2"``, ``"kg m^-1"``, ``"km/h"``, ``"N/mm**3"``. Only the first
``/`` divides: everything after it is in the denominator (``"N/m/s"`` is not accepted).

Symbols (with their SI factor): length m, mm, cm, dm, km, um, µm, in, ft; mass kg, g, mg, t;
time s, ms, us, min, h; force N, mN, kN, MN, kgf; pressure Pa, hPa, kPa, MPa, GPa, bar;
energy J, kJ; angle rad, mrad, deg (also ° and "degree(s)"); frequency Hz; "1" (dimensionless).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

__all__ = [
    "DIMENSIONS",
    "Dimension",
    "UnitError",
    "parse_quantity",
    "parse_unit",
    "to_si",
]

# Dimension exponents: (mass, length, time, angle). Angle is kept as its own dimension so that a
# length given "58 deg" (or an angle given "2 m") is caught.
Dimension = tuple[int, int, int, int]

_M, _L, _T, _A = (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1)
_NONE: Dimension = (0, 0, 0, 0)
_FORCE: Dimension = (1, 1, -2, 0)
_PRESSURE: Dimension = (1, -1, -2, 0)
_ENERGY: Dimension = (1, 2, -2, 0)

_SYMBOLS: dict[str, tuple[float, Dimension]] = {
    # length
    "m": (1.0, _L), "mm": (1e-3, _L), "cm": (1e-2, _L), "dm": (1e-1, _L), "km": (1e3, _L),
    "um": (1e-6, _L), "µm": (1e-6, _L), "in": (0.0254, _L), "ft": (0.3048, _L),
    # mass
    "kg": (1.0, _M), "g": (1e-3, _M), "mg": (1e-6, _M), "t": (1e3, _M),
    # time
    "s": (1.0, _T), "ms": (1e-3, _T), "us": (1e-6, _T), "min": (60.0, _T), "h": (3600.0, _T),
    # force
    "N": (1.0, _FORCE), "mN": (1e-3, _FORCE), "kN": (1e3, _FORCE), "MN": (1e6, _FORCE),
    "kgf": (9.80665, _FORCE),
    # pressure
    "Pa": (1.0, _PRESSURE), "hPa": (1e2, _PRESSURE), "kPa": (1e3, _PRESSURE),
    "MPa": (1e6, _PRESSURE), "GPa": (1e9, _PRESSURE), "bar": (1e5, _PRESSURE),
    # energy
    "J": (1.0, _ENERGY), "kJ": (1e3, _ENERGY),
    # angle
    "rad": (1.0, _A), "mrad": (1e-3, _A), "deg": (math.pi / 180, _A), "°": (math.pi / 180, _A),
    "degree": (math.pi / 180, _A), "degrees": (math.pi / 180, _A),
    # frequency, dimensionless
    "Hz": (1.0, (0, 0, -1, 0)), "1": (1.0, _NONE), "%": (1e-2, _NONE),
}

#: Named dimensions used by config fields, with a human name and the SI unit for messages.
DIMENSIONS: dict[str, tuple[Dimension, str]] = {
    "dimensionless": (_NONE, "1"),
    "length": (_L, "m"),
    "area": ((0, 2, 0, 0), "m^2"),
    "mass": (_M, "kg"),
    "time": (_T, "s"),
    "angle": (_A, "rad"),
    "force": (_FORCE, "N"),
    "moment": (_ENERGY, "N m"),
    "pressure": (_PRESSURE, "Pa"),
    "foundation_stiffness": ((1, -2, -2, 0), "N/m^3"),
    "bending_stiffness": ((1, 3, -2, 0), "N m^2"),
    "mass_per_length": ((1, -1, 0, 0), "kg/m"),
    "density": ((1, -3, 0, 0), "kg/m^3"),
    "speed": ((0, 1, -1, 0), "m/s"),
    "acceleration": ((0, 1, -2, 0), "m/s^2"),
    "angular_speed": ((0, 0, -1, 1), "rad/s"),
    "inertia": ((1, 2, 0, 0), "kg m^2"),
    "slowness": ((0, -1, 1, 0), "s/m"),
    "line_load": ((1, 0, -2, 0), "N/m"),
    "damping_rotational": ((1, 2, -1, 0), "N m s"),
    "stiffness_rotational": ((1, 2, -2, -1), "N m/rad"),
    "frequency": ((0, 0, -1, 0), "Hz"),
}

_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?inf|nan)\s*(.*?)\s*$",
                     re.IGNORECASE)
_FACTOR = re.compile(r"^(.+?)(?:(?:\^|\*\*)([-+]?\d+)|([²³]))?$")


class UnitError(ValueError):
    """A unit string that cannot be read, or has the wrong dimension (message = the reason)."""


@dataclass(frozen=True)
class _Unit:
    factor: float
    dimension: Dimension


def _dimension_text(dim: Dimension) -> str:
    for name, (d, si) in DIMENSIONS.items():
        if d == dim:
            return f"{name.replace('_', ' ')} [{si}]"
    parts = []
    for sym, e in zip(("kg", "m", "s", "rad"), dim, strict=True):
        if e:
            parts.append(sym if e == 1 else f"{sym}^{e}")
    return " ".join(parts) or "dimensionless"


def _parse_product(text: str, sign: int) -> _Unit:
    factor, dim = 1.0, [0, 0, 0, 0]
    tokens = [t for t in re.split(r"[\s*·]+", text.replace("**", "^")) if t]
    for token in tokens:
        match = _FACTOR.match(token)
        symbol, exponent, superscript = match.group(1), match.group(2), match.group(3)
        power = int(exponent) if exponent else {"²": 2, "³": 3}.get(superscript, 1)
        if symbol not in _SYMBOLS:
            raise UnitError(f"unknown unit {symbol!r}")
        f, d = _SYMBOLS[symbol]
        factor *= f ** (power * sign)
        for i in range(4):
            dim[i] += d[i] * power * sign
    return _Unit(factor, tuple(dim))


def parse_unit(text: str) -> tuple[float, Dimension]:
    """SI factor and dimension of a unit expression such as ``"N/mm^3"``.

    Parameters
    ----------
    text : str
        Unit expression (see the module docstring).

    Returns
    -------
    factor : float
        Multiply a value in this unit by ``factor`` to get SI. [-]
    dimension : tuple of int
        Exponents of (mass, length, time, angle).
    """
    text = text.strip()
    if not text:
        return 1.0, _NONE
    if text.count("/") > 1:
        raise UnitError(f"unit {text!r}: use at most one '/' (write N/m^3, not N/m/m/m)")
    num, _, den = text.partition("/")
    top = _parse_product(num, +1) if num.strip() and num.strip() != "1" else _Unit(1.0, _NONE)
    bottom = _parse_product(den, -1) if den.strip() else _Unit(1.0, _NONE)
    dim = tuple(a + b for a, b in zip(top.dimension, bottom.dimension, strict=True))
    return top.factor * bottom.factor, dim


def parse_quantity(text: str) -> tuple[float, float, Dimension]:
    """Split ``"2 kN"`` into (2.0, 1000.0, force dimension)."""
    match = _NUMBER.match(text)
    if not match:
        raise UnitError(f"cannot read {text!r} as '<number> <unit>' (e.g. \"2 kN\")")
    number = float(match.group(1))
    factor, dim = parse_unit(match.group(2))
    return number, factor, dim


def to_si(value, dimension: str):
    """Convert a config value to a float in SI units, checking its dimension.

    Parameters
    ----------
    value : float, int or str
        A plain number (already SI; radians for angles) or a string "<number> <unit>".
    dimension : str
        Name of the expected dimension, a key of :data:`DIMENSIONS`.

    Returns
    -------
    float
        The value in SI units.

    Raises
    ------
    UnitError
        If the string cannot be read or its unit has another dimension. The message is the reason
        only (the caller names the field).
    """
    expected, si = DIMENSIONS[dimension]
    if isinstance(value, bool):
        raise UnitError("expected a number, got a boolean")
    if isinstance(value, int | float):
        return float(value)
    if not isinstance(value, str):
        raise UnitError(f"expected a number or a string like \"1.5 {si}\", "
                        f"got {type(value).__name__}")
    number, factor, dim = parse_quantity(value)
    if dim != expected:
        raise UnitError(
            f"wrong unit: expected {_dimension_text(expected)}, got {_dimension_text(dim)}")
    # round away the binary noise of the factors ("0.01 N/mm^3" -> 1e7, not 9999999.999999998)
    return float(f"{number * factor:.15g}")
