"""Design comparison: the numbers, their differences, and ``skisim compare``'s files."""

import json

import pytest
from cli.clihelpers import EXAMPLES

from skisim.data import ski_preset
from skisim.specs import SpecError
from skisim.workbench import bench_geometry, bench_tests
from skisim.workbench.compare import COMPARE_METRICS, compare_numbers, design_numbers


def test_design_numbers_and_differences():
    a = ski_preset("xt165")
    b = a.scaled(EI=2.0, name="stiff")
    numbers = [design_numbers(s, bench_geometry(s)) for s in (a, b)]
    assert set(numbers[0]) == {key for key, *_ in COMPARE_METRICS}
    assert numbers[0]["center_stiffness_N_per_m"] == bench_tests(
        a, bench_geometry(a)).center_stiffness
    # swing weight: the yaw inertia about the centre of mass, int m (x - x_cg)^2 dx for a
    # slender ski (the width adds m w^2 / 12, under 1 % here)
    import numpy as np

    x_cg = a.centre_of_mass_xi
    slender = float(np.trapezoid(a.mass_per_length * (a.xi - x_cg) ** 2, a.xi))
    assert numbers[0]["swing_weight_kg_m2"] == pytest.approx(slender, rel=0.01)
    diff = compare_numbers(["xt165", "stiff"], numbers)
    centre = diff["metrics"]["center_stiffness_N_per_m"]
    assert centre["relative_difference"][1] == pytest.approx(1.0, rel=1e-12)
    assert diff["metrics"]["mass_kg"]["difference"][1] == 0.0
    assert diff["metrics"]["forebody_torsion_N_m_per_rad"]["relative_difference"][1] == 0.0
    with pytest.raises(SpecError):
        compare_numbers(["xt165"], numbers[:1])


def test_compare_cli(cli, tmp_path):
    status, out, _ = cli("compare", EXAMPLES / "compare_xt165.toml",
                         EXAMPLES / "compare_carver170.toml", "--edge-angles-deg", "30", "60",
                         "--map-angles-deg", "45", "--out", tmp_path)
    assert status == 0 and "swing weight" in out
    result = json.loads((tmp_path / "compare.json").read_text())
    assert result["designs"] == ["xt165", "carver170"]
    assert result["metrics"]["length_m"]["difference"][1] == pytest.approx(0.05)
    assert len(result["carving_curves"]["carver170"]["carved_radius_m"]) == 2
    page = (tmp_path / "compare.html").read_text()
    assert page.count("data:image/png;base64,") == 4  # designs, curves, two pressure maps
    assert "src='figures" not in page  # self-contained


def test_compare_needs_two(cli):
    status, _, err = cli("compare", EXAMPLES / "compare_xt165.toml")
    assert status == 2 and err.startswith("error: configs")
