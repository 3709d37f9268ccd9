"""Virtual bench tests against closed forms (uniform beam) and an independent double integration
of the curvature (variable EI), plus geometry checks."""

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid
from skifactories import sidecut_ski, uniform_ski

from skisim.specs import SpecError
from skisim.workbench import BenchGeometry, bench_geometry, bench_lines, bench_response, bench_tests

EI, GJ = 300.0, 200.0
GEOMETRY = {"supports_xi": [0.2, 1.4], "center_load_xi": 0.8, "clamp_xi": [0.65, 0.95],
            "forebody_load_xi": 1.5, "afterbody_load_xi": 0.1, "load": 150.0, "torque": 12.0}


@pytest.fixture
def uniform():
    return uniform_ski(EI=EI, GJ=GJ)


def test_uniform_closed_forms(uniform):
    result = bench_tests(uniform, bench_geometry(uniform, GEOMETRY))
    span, fore, aft = 1.2, 1.5 - 0.95, 0.65 - 0.1
    assert result.center_stiffness == pytest.approx(48 * EI / span**3, rel=1e-12)
    assert result.forebody_stiffness == pytest.approx(3 * EI / fore**3, rel=1e-12)
    assert result.afterbody_stiffness == pytest.approx(3 * EI / aft**3, rel=1e-12)
    assert result.balance == pytest.approx(fore**3 / aft**3, rel=1e-12)
    assert result.forebody_torsion == pytest.approx(GJ / fore, rel=1e-12)
    assert result.afterbody_torsion == pytest.approx(GJ / aft, rel=1e-12)


def test_uniform_off_centre_load_and_overhang(uniform):
    """Off-centre load: w(c) = P a^2 b^2 / (3 EI L); the overhang lifts by the end slope."""
    geometry = bench_geometry(uniform, dict(GEOMETRY, center_load_xi=0.5))
    a, b, span, P = 0.3, 0.9, 1.2, 150.0
    w = bench_response(uniform, geometry, "three_point", 0.5, 0.5, P)[0]
    assert w == pytest.approx(P * a**2 * b**2 / (3 * EI * span), rel=1e-12)
    slope_front = P * a * (span**2 - a**2) / (6 * EI * span)  # rotation at the front support
    tip = bench_response(uniform, geometry, "three_point", 0.5, 1.6, P)[0]
    assert tip == pytest.approx(-slope_front * 0.2, rel=1e-12)


def _curvature_line(xi, moment, EI_fine, clamp_end=None, supports=None):
    """Deflection from integrating ``moment / EI`` twice on a fine grid (independent check)."""
    slope = cumulative_trapezoid(moment / EI_fine, xi, initial=0.0)
    w = cumulative_trapezoid(slope, xi, initial=0.0)
    if supports is not None:  # subtract the line through the supports
        wa, wb = np.interp(supports, xi, w)
        w = w - (wa + (wb - wa) * (xi - supports[0]) / (supports[1] - supports[0]))
    else:
        w0, s0 = np.interp(clamp_end, xi, w), np.interp(clamp_end, xi, slope)
        w = w - w0 - s0 * (xi - clamp_end)
    return w


def test_variable_EI_matches_double_integration():
    ski = sidecut_ski()
    geometry = bench_geometry(ski, {"load": 100.0})
    lines = bench_lines(ski, geometry)
    kinks = [*geometry.supports_xi, *geometry.clamp_xi, geometry.center_load_xi,
             geometry.forebody_load_xi]
    xi = np.union1d(np.linspace(0.0, ski.length, 400_001), kinks)  # kinks on the grid
    EI_fine = ski.interp("EI", xi)
    a, b = geometry.supports_xi
    c, P = geometry.center_load_xi, geometry.load
    Ra, Rb = P * (b - c) / (b - a), P * (c - a) / (b - a)
    moment = Ra * np.maximum(xi - a, 0) + Rb * np.maximum(xi - b, 0) - P * np.maximum(xi - c, 0)
    # deflection w in the load direction (down): w'' = -M / EI with sagging M positive
    expected = _curvature_line(xi, -moment, EI_fine, supports=(a, b))
    at = lines["xi"]  # compare at the ski's stations (the fine grid contains them)
    assert np.max(np.abs(lines["three_point"] - np.interp(at, xi, expected))) < 1e-7 * np.max(
        np.abs(expected))
    # forebody cantilever: hogging moment M = -P (f - x) between the clamp end and the load
    c1, f = geometry.clamp_xi[1], geometry.forebody_load_xi
    moment = np.where((xi >= c1) & (xi <= f), -P * (f - xi), 0.0)
    expected = _curvature_line(xi, -moment, EI_fine, clamp_end=c1)
    fore = at >= c1
    assert np.max(np.abs(lines["cantilever_fore"] - np.interp(at, xi, expected))[fore]) < (
        1e-7 * np.max(np.abs(expected)))
    # torsion fore: phi(s) = T int_{c1}^{min(s, f)} dx / GJ
    compliance = cumulative_trapezoid(1.0 / ski.interp("GJ", xi), xi, initial=0.0)
    phi = geometry.torque * (np.interp(np.minimum(at, f), xi, compliance)
                             - np.interp(c1, xi, compliance))
    assert np.max(np.abs(lines["torsion_fore"] - phi)[fore]) < 1e-7 * np.max(phi)


def test_reciprocity_and_linearity():
    ski = sidecut_ski()
    geometry = bench_geometry(ski)
    for test in ("three_point", "cantilever_fore", "cantilever_aft", "torsion_fore"):
        s, t = {"three_point": (0.4, 1.1), "cantilever_fore": (1.1, 1.4),
                "cantilever_aft": (0.1, 0.4), "torsion_fore": (1.0, 1.3)}[test]
        w_st = bench_response(ski, geometry, test, s, t)[0]
        w_ts = bench_response(ski, geometry, test, t, s)[0]
        assert w_st == pytest.approx(w_ts, rel=1e-10)
        assert bench_response(ski, geometry, test, s, t, 3.0)[0] == pytest.approx(3 * w_st)


def test_defaults_follow_the_ski():
    ski = sidecut_ski()
    g = bench_geometry(ski)
    assert g.supports_xi == (ski.tail_contact_xi, ski.shovel_contact_xi)
    mount = 0.5 * (ski.tail_contact_xi + ski.shovel_contact_xi)
    assert g.center_load_xi == pytest.approx(mount)
    assert g.clamp_xi == pytest.approx((mount - 0.15, mount + 0.15))
    assert (g.forebody_load_xi, g.afterbody_load_xi) == (ski.shovel_contact_xi,
                                                         ski.tail_contact_xi)
    stiffer = bench_tests(ski.scaled(EI=2.0, GJ=3.0), g)
    base = bench_tests(ski, g)
    assert stiffer.center_stiffness == pytest.approx(2 * base.center_stiffness)
    assert stiffer.afterbody_torsion == pytest.approx(3 * base.afterbody_torsion)


@pytest.mark.parametrize(("change", "field"), [
    ({"center_load_xi": 1.45}, "bench.center_load_xi"),
    ({"forebody_load_xi": 0.9}, "bench.forebody_load_xi"),
    ({"afterbody_load_xi": 0.7}, "bench.afterbody_load_xi"),
    ({"supports_xi": [1.0, 0.5]}, "bench.supports_xi"),
    ({"clamp_xi": [0.6, 1.7]}, "bench.clamp_xi"),
])
def test_bad_geometry_names_the_field(uniform, change, field):
    with pytest.raises(SpecError) as info:
        bench_geometry(uniform, dict(GEOMETRY, **change))
    assert info.value.field == field


def test_geometry_as_dict_keys():
    g = BenchGeometry((0.1, 1.5), 0.8, (0.65, 0.95), 1.5, 0.1)
    assert set(g.as_dict()) == {"supports_xi_m", "center_load_xi_m", "clamp_xi_m",
                                "forebody_load_xi_m", "afterbody_load_xi_m"}
