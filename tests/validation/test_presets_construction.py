"""Ski presets against the design notes and seed 001/002 geometry.

the design notes' figures come from an independent transformed-section calculation of the same layup
("within a few %"). Where this model's honest numbers differ, the test says by how much and why.
"""

import numpy as np
import pytest

from skisim.construction import (
    prandtl_fd_gj,
    section_grid,
    sidecut_radius,
    sidecut_sagitta,
    ski_preset,
    ski_preset_construction,
    ski_summary,
    width,
)
from skisim.construction.profiles import core_thickness
from skisim.data import SKI_PRESETS
from skisim.specs import SpecError


@pytest.fixture(scope="module")
def xt165():
    return ski_preset("xt165")


@pytest.fixture(scope="module")
def summary(xt165):
    return ski_summary(xt165)


def test_xt165_sidecut_radius_is_seed002s(xt165):
    plan = ski_preset_construction("xt165").planform
    # brief: 12.5 m to 0.5 %; the mm-rounded widths of the design notes give 12.505 m
    assert sidecut_radius(plan) == pytest.approx(12.5, rel=5e-3)
    assert xt165.sidecut_radius == pytest.approx(12.5, rel=5e-3)
    assert xt165.contact_length == pytest.approx(1.475, abs=1e-12)
    # the design notes' "sidecut depth 21.8 mm" is the sagitta of the arc (largest distance from the
    # chord), and so is Ski.sidecut_depth (from the width table: 2e-5 m of interpolation)
    assert sidecut_sagitta(plan) == pytest.approx(0.0218, abs=1e-4)
    assert xt165.sidecut_depth == pytest.approx(sidecut_sagitta(plan), abs=2e-5)
    assert ski_summary(xt165)["sidecut_sagitta_m"] == pytest.approx(sidecut_sagitta(plan),
                                                                     abs=1e-6)


def test_xt165_mass_and_cog_match_design(summary):
    # the design notes: 1.93 kg, CoG 0.85 m from the tail; measured 1.938 kg, 0.8486 m. 1 %: the
    # figures are given to 3 and 2 digits
    assert summary["mass_kg"] == pytest.approx(1.93, rel=1e-2)
    assert summary["cog_xi_m"] == pytest.approx(0.85, rel=1e-2)


def test_xt165_waist_stiffness_matches_design(summary):
    # design notes: EI about 420, GJ about 265 N m^2 "within a few %". Measured EI 417.5 (-0.6 %).
    assert summary["EI_waist_Nm2"] == pytest.approx(420.0, rel=0.03)
    # GJ: 272.0 with the steel edges and ABS sidewalls (2-D Prandtl factor 1.046), 259.9 from
    # the full-width layered series alone; the notes' 265 lies between the two (+2.6 % / -1.9 %)
    assert summary["GJ_waist_Nm2"] == pytest.approx(265.0, rel=0.04)
    assert summary["GJ_waist_Nm2"] == pytest.approx(272.0, rel=2e-3)     # our documented value


def test_xt165_contact_region_stiffness(xt165):
    tail = (xt165.interp("EI", xt165.tail_contact_xi), xt165.interp("GJ", xt165.tail_contact_xi))
    shovel = (xt165.interp("EI", xt165.shovel_contact_xi),
              xt165.interp("GJ", xt165.shovel_contact_xi))
    # the design notes: EI 40-55, GJ 30-48 N m^2 near the contact points. Measured: tail contact
    # EI 40.0, GJ 32.9; shovel contact EI 53.2, GJ 46.8. The tail contact sits at the lower
    # end of the EI range (its section is 6.6 mm thick and 102 mm wide; with the core's 1.2 mm
    # reached at the tail contact instead of the tail end it would be 39.3): allow the range
    # +-3 % ("a few %")
    for EI, GJ in (tail, shovel):
        assert 0.97 * 40 <= EI <= 1.03 * 55
        assert 0.97 * 30 <= GJ <= 1.03 * 48
    assert tail[0] == pytest.approx(40.0, rel=5e-3)     # our documented value


def test_one_titanal_variant_ratios(summary):
    one = ski_summary(ski_preset("xt165_1ti"))
    ei_ratio = one["EI_waist_Nm2"] / summary["EI_waist_Nm2"]
    gj_ratio = one["GJ_waist_Nm2"] / summary["GJ_waist_Nm2"]
    # the design notes: about 0.75x EI and 0.68x GJ. With the upper titanal replaced by glass
    # laminate we get 0.749 and 0.652: GJ 4 % below the notes' figure (its torsion method is
    # not stated; removing the sheet without replacement gives 0.56 / 0.46 instead)
    assert ei_ratio == pytest.approx(0.75, rel=0.02)
    assert gj_ratio == pytest.approx(0.68, rel=0.05)
    assert gj_ratio == pytest.approx(0.652, rel=5e-3)


def test_carver170_geometry_is_seed001s():
    ski = ski_preset("carver170")
    plan = ski_preset_construction("carver170").planform
    assert ski.length == pytest.approx(1.70)
    assert ski.contact_length == pytest.approx(1.46, abs=1e-12)
    assert ski.sidecut_radius == pytest.approx(12.5, rel=1e-3)
    # the design notes: sidecut depth about 21.3 mm (the sagitta c^2 / (8 r) for c = 1.46 m)
    assert sidecut_sagitta(plan) == pytest.approx(0.0213, abs=1e-4)


def test_series_plus_fd_matches_the_full_prandtl_solve(xt165):
    """The default GJ (series x FD insert factor) against a converged 2-D solve."""
    c = ski_preset_construction("xt165")
    xi = np.array([c.planform.tail_contact_xi, 0.3, c.planform.waist_xi, 1.2,
                   c.planform.shovel_contact_xi])
    grid = section_grid(c, width(c.planform, xi), core_thickness(c.core, xi))
    full = []
    for i in range(xi.size):
        coarse, fine = (prandtl_fd_gj(grid.eta_edges[i], grid.zeta_edges[i], grid.G[i], h)
                        for h in (2e-4, 1e-4))
        full.append(fine + (fine - coarse) / 3)       # Richardson, second-order scheme
    # measured differences <= 0.2 % at these stations (and at all of 41 stations along the
    # ski): the factor is computed on a 0.4 mm grid at 21 stations and interpolated along xi
    np.testing.assert_allclose(xt165.interp("GJ", xi), full, rtol=3e-3)


@pytest.mark.parametrize("name", SKI_PRESETS)
def test_presets_are_cached_and_carry_provenance(name):
    ski = ski_preset(name)
    assert ski_preset(name) is ski
    assert ski.name == name
    assert "DERIVED" in ski.provenance
    assert not ski.EI.flags.writeable
    assert np.all(ski.camber[[0, -1]] > 0)         # tail and shovel rise


def test_unknown_preset_lists_the_valid_names():
    with pytest.raises(SpecError) as info:
        ski_preset("xt999")
    assert info.value.field == "ski.preset"
    assert "unknown preset; valid: xt165, carver170" in str(info.value)
