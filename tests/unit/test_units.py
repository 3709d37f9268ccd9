"""Unit strings at the config boundary (skisim.io.units)."""

import math

import pytest

from skisim.io.units import UnitError, parse_unit, to_si


@pytest.mark.parametrize(
    ("text", "dimension", "expected"),
    [
        ("2 kN", "force", 2000.0),
        ("58 deg", "angle", math.radians(58)),
        ("0.01 N/mm^3", "foundation_stiffness", 1e7),
        ("0.1 N/mm^3", "foundation_stiffness", 1e8),
        ("0.025 MPa", "pressure", 25e3),
        ("170 cm", "length", 1.7),
        ("1.5e7 N/m^3", "foundation_stiffness", 1.5e7),
        ("20 N m", "moment", 20.0),
        ("20 N*m", "moment", 20.0),
        ("0.5 kN m", "moment", 500.0),
        ("420 N m^2", "bending_stiffness", 420.0),
        ("420 N*m**2", "bending_stiffness", 420.0),
        ("36 km/h", "speed", 10.0),
        ("1.2 kg/m", "mass_per_length", 1.2),
        ("1200 g/m", "mass_per_length", 1.2),
        ("0.004 s/m", "slowness", 0.004),
        ("0.6 m²", "area", 0.6),
        ("-3 mm", "length", -0.003),
        ("7 %", "dimensionless", 0.07),
        ("250 kPa", "pressure", 250e3),
    ],
)
def test_unit_strings_convert_to_si(text, dimension, expected):
    # 1e-12 relative: the conversion is one multiplication by an exact-ish decimal factor
    assert to_si(text, dimension) == pytest.approx(expected, rel=1e-12)


def test_decimal_factors_leave_no_binary_noise():
    # "0.01 N/mm^3" is exactly 1e7 to the user; 0.01 * 1e9 in binary is 9999999.999999998
    assert to_si("0.01 N/mm^3", "foundation_stiffness") == 1e7


def test_plain_numbers_are_si_and_untouched():
    assert to_si(2000, "force") == 2000.0
    assert to_si(1.0122, "angle") == 1.0122  # radians: no degree guessing


@pytest.mark.parametrize(
    ("text", "dimension", "words"),
    [
        ("2 kN", "length", "expected length [m], got force [N]"),
        ("58 deg", "length", "got angle [rad]"),
        ("2 m", "angle", "expected angle [rad], got length [m]"),
        ("1e8 N/m^2", "foundation_stiffness", "expected foundation stiffness [N/m^3]"),
    ],
)
def test_wrong_dimension_is_named(text, dimension, words):
    with pytest.raises(UnitError, match="wrong unit") as info:
        to_si(text, dimension)
    assert words in str(info.value)


@pytest.mark.parametrize("text", ["2 furlong", "kN", "two kN", "1 N/m/m"])
def test_unreadable_strings_fail(text):
    with pytest.raises(UnitError):
        to_si(text, "force")


def test_parse_unit_dimensions():
    factor, dim = parse_unit("N/mm^3")
    assert dim == (1, -2, -2, 0)
    assert factor == pytest.approx(1e9, rel=1e-12)  # exact power of ten up to rounding


def test_booleans_are_not_numbers():
    with pytest.raises(UnitError):
        to_si(True, "force")
