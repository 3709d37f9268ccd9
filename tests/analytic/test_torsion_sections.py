"""Torsion of layered sections: Saint-Venant's rectangle, series convergence, FD refinement."""

import numpy as np
import pytest

from skisim.construction import (
    layered_rectangle_gj,
    prandtl_fd_gj,
    saint_venant_rectangle_gj,
    thin_strip_gj,
)

# xt165 waist, centre-line layering bottom to top: base, glass, titanal, core, titanal, glass,
# topsheet
WAIST_T = np.array([1.3, 1.0, 0.8, 9.5, 0.8, 0.8, 0.7]) * 1e-3
WAIST_G = np.array([0.3, 5.0, 26.5, 0.8, 26.5, 5.0, 0.7]) * 1e9
WAIST_B = 0.067


@pytest.mark.parametrize(("ratio", "beta"), [(1.0, 0.1406), (1.5, 0.1958), (2.0, 0.229),
                                              (3.0, 0.263), (5.0, 0.291), (10.0, 0.312)])
def test_saint_venant_beta_matches_timoshenko_table(ratio, beta):
    # Timoshenko & Goodier, Theory of Elasticity, table of k1: 3-4 printed digits
    gj = saint_venant_rectangle_gj(1.0, ratio, 1.0)      # = beta G a c^3 with c = 1
    assert gj / ratio == pytest.approx(beta, abs=6e-4)


@pytest.mark.parametrize("ratio", [1.0, 2.0, 4.5, 10.0, 40.0])
def test_one_layer_series_reproduces_saint_venant(ratio):
    G, t = 0.8e9, 0.01
    b = ratio * t
    exact = saint_venant_rectangle_gj(G, b, t, n_terms=2000)
    # the series across the width with its asymptotic tail is exact for one layer up to
    # exponentially small terms; 1e-6 is the brief's requirement
    assert layered_rectangle_gj([b], [[t]], [[G]])[0] == pytest.approx(exact, rel=1e-6)
    # splitting the layer into three of the same material changes nothing
    split = layered_rectangle_gj([b], [[0.2 * t, 0.5 * t, 0.3 * t]], [[G, G, G]])[0]
    assert split == pytest.approx(exact, rel=1e-6)


def test_series_converges_fast_on_a_ski_sandwich():
    reference = layered_rectangle_gj([WAIST_B], [WAIST_T], [WAIST_G], n_terms=4000)[0]

    def error(n, tail=True):
        value = layered_rectangle_gj([WAIST_B], [WAIST_T], [WAIST_G], n_terms=n,
                                     tail_correction=tail)[0]
        return abs(value / reference - 1)

    errors = {n: error(n) for n in (4, 8, 16, 32, 64)}
    raw = {n: error(n, tail=False) for n in (16, 32, 64)}
    # measured: 1.5e-3, 2.8e-4, 5.4e-5 (tail correction not yet valid: alpha t_min < 2),
    # then 3.6e-7, 1.6e-9 with it
    assert errors[4] < 3e-3          # "a handful of terms" give engineering accuracy
    assert errors[16] < 1e-4
    assert errors[64] < 1e-8         # the default for ski sections
    assert all(errors[a] > errors[b] for a, b in [(4, 8), (8, 16), (16, 32), (32, 64)])
    assert layered_rectangle_gj([WAIST_B], [WAIST_T], [WAIST_G])[0] == pytest.approx(
        reference, rel=1e-8)
    # without the tail the error falls only like n^-3 (terms ~ m^-4)
    assert raw[32] > 10 * errors[32] and raw[64] > 100 * errors[64]
    order = np.log2(raw[32] / raw[64])
    assert 2.5 < order < 3.2


def test_fd_prandtl_converges_to_the_series_at_second_order():
    series = layered_rectangle_gj([WAIST_B], [WAIST_T], [WAIST_G])[0]
    zeta_edges = np.concatenate([[0.0], np.cumsum(WAIST_T)])
    sizes = np.array([4e-4, 2e-4, 1e-4])
    fd = np.array([prandtl_fd_gj([0.0, WAIST_B / 2], zeta_edges, WAIST_G[None, :], h)
                   for h in sizes])
    err = np.abs(fd / series - 1)
    order = np.polyfit(np.log(sizes), np.log(err), 1)[0]
    # measured errors 1.54e-3, 3.96e-4, 9.95e-5: order 1.98; the cell-centred scheme with
    # interfaces on cell faces is second order
    assert 1.85 < order < 2.15
    assert err[-1] < 2e-4


def test_fd_homogeneous_rectangle_matches_saint_venant():
    G, b, t = 1.0e9, 0.05, 0.01
    exact = saint_venant_rectangle_gj(G, b, t, n_terms=2000)
    fd = prandtl_fd_gj([0.0, b / 2], [0.0, t], [[G]], 2.5e-4)
    # 40 cells through the thickness: discretisation error ~ (h/t)^2 ~ 1e-3
    assert fd == pytest.approx(exact, rel=2e-3)


def test_thin_strip_overestimates_the_sandwich_and_is_the_wide_limit():
    series = layered_rectangle_gj([WAIST_B], [WAIST_T], [WAIST_G])[0]
    strip = thin_strip_gj([WAIST_B], [WAIST_T], [WAIST_G])[0]
    # the design notes: the thin-strip formula overestimates by 40-60 % at ski widths (soft core,
    # stiff skins); measured here +60 % on the xt165 waist
    assert 1.4 < strip / series < 1.65
    ratios = [thin_strip_gj([f * WAIST_B], [WAIST_T], [WAIST_G])[0] / layered_rectangle_gj(
        [f * WAIST_B], [WAIST_T], [WAIST_G])[0] - 1 for f in (10, 20, 40)]
    # the edge zones' share falls like (decay length) / width: halving with each doubling
    assert ratios[0] > ratios[1] > ratios[2] > 0
    assert ratios[1] / ratios[2] == pytest.approx(2.0, rel=0.05)
    assert ratios[2] < 0.03


def test_fd_full_section_inserts_add_stiffness():
    """Stiff steel corners and ABS sidewalls (stiffer in shear than wood) raise GJ a little."""
    zeta = np.concatenate([[0.0], np.cumsum(WAIST_T)])
    plain = np.tile(WAIST_G, (2, 1))
    with_inserts = plain.copy()
    with_inserts[1, 0] = 80e9      # outer 2 mm column: steel in the base level
    with_inserts[1, 3] = 1.1e9     # and ABS beside the core (2 mm here for simplicity)
    eta = [0.0, WAIST_B / 2 - 0.002, WAIST_B / 2]
    gj_plain = prandtl_fd_gj(eta, zeta, plain, 2e-4)
    gj_inserts = prandtl_fd_gj(eta, zeta, with_inserts, 2e-4)
    assert 1.0 < gj_inserts / gj_plain < 1.1


def test_series_is_symmetric_in_the_stacking_order_and_linear_in_g():
    gj = layered_rectangle_gj([WAIST_B], [WAIST_T], [WAIST_G])[0]
    flipped = layered_rectangle_gj([WAIST_B], [WAIST_T[::-1]], [WAIST_G[::-1]])[0]
    scaled = layered_rectangle_gj([WAIST_B], [WAIST_T], [3.0 * WAIST_G])[0]
    # turning the section upside down is a rigid motion; the equation is linear in G
    assert flipped == pytest.approx(gj, rel=1e-12)
    assert scaled == pytest.approx(3.0 * gj, rel=1e-12)


def test_fd_full_ski_section_converges_at_second_order():
    """Edges and sidewalls create material corners; the scheme keeps (nearly) second order."""
    from skisim.construction import section_grid, ski_preset_construction

    c = ski_preset_construction("xt165")
    grid = section_grid(c, [0.067], [0.0095])
    gj = [prandtl_fd_gj(grid.eta_edges[0], grid.zeta_edges[0], grid.G[0], h)
          for h in (4e-4, 2e-4, 1e-4)]
    order = np.log2((gj[0] - gj[1]) / (gj[1] - gj[2]))
    # measured 272.37, 272.03, 271.94 N m^2: order 1.9
    assert 1.6 < order < 2.3
    assert abs(gj[2] - gj[1]) / gj[2] < 1e-3


def test_insert_factor_is_one_when_inserts_match_their_layer():
    from dataclasses import replace

    from skisim.construction import ski_preset_construction
    from skisim.construction.build import insert_factor

    c = ski_preset_construction("xt165")
    same = tuple(replace(layer, side_material=layer.material) if layer.side_material else layer
                 for layer in c.layers)
    # an insert of the layer's own material changes the grid, not the section; the edge of
    # the base (2.2 mm) is higher than its layer, so it also replaces glass: keep it flush
    same = (replace(same[0], side_height=None),) + same[1:]
    factor = insert_factor(replace(c, layers=same), [0.02, 0.681, 1.495])
    np.testing.assert_allclose(factor, 1.0, rtol=1e-12)
    real = insert_factor(c, [0.681])
    assert real[0] == pytest.approx(1.0463, abs=1e-3)    # documented 4.6 % at the waist
