"""construction_from_dict: the construction form of [ski] and its error messages."""

import copy

import pytest

from skisim.construction import build_ski, construction_from_dict
from skisim.data import SKI_PRESETS, ski_preset_dict
from skisim.specs import SpecError


@pytest.fixture
def layup():
    return ski_preset_dict("xt165")


def _error(d) -> SpecError:
    with pytest.raises(SpecError) as info:
        construction_from_dict(d)
    return info.value


@pytest.mark.parametrize("name", SKI_PRESETS)
def test_preset_files_are_valid_construction_dicts(name):
    c = construction_from_dict(ski_preset_dict(name))
    assert c.name == name
    assert "DERIVED" in c.provenance and "not measured" in c.provenance
    assert sum(layer.is_core for layer in c.layers) == 1


def test_custom_materials_and_defaults(layup):
    d = copy.deepcopy(layup)
    d["layers"][2] = {"E": 70e9, "G": 26.5e9, "rho": 2810.0, "thickness": 0.0008,
                      "name": "my titanal"}
    d["layers"][0]["side_material"] = {"E": 206e9, "G": 80e9, "rho": 7850.0}
    del d["camber"]
    del d["name"]
    c = construction_from_dict(d)
    assert c.layers[2].material.name == "my titanal"
    assert c.name == "custom"
    assert c.camber.camber_height == pytest.approx(0.003)   # documented default
    reference = build_ski(construction_from_dict(layup), n_stations=31, torsion="series")
    same = build_ski(c, n_stations=31, torsion="series")
    # identical numbers given inline: identical stiffness (camber default = preset's value)
    assert same.EI == pytest.approx(reference.EI, rel=1e-12)


@pytest.mark.parametrize(("change", "field", "reason"), [
    (lambda d: d.update(colour="red"), "ski.colour", "unknown key; valid: name, provenance"),
    (lambda d: d["planform"].pop("waist_width"), "ski.planform.waist_width", "is required"),
    (lambda d: d["planform"].update(waist_width=-0.067), "ski.planform.waist_width",
     "must be positive"),
    (lambda d: d["planform"].update(waist_width="wide"), "ski.planform.waist_width",
     "must be a number"),
    (lambda d: d["planform"].update(sidecut_radius=12.5), "ski.planform.sidecut_radius",
     "not both"),
    (lambda d: d["planform"].update(waist_xi=1.6), "ski.planform.waist_xi", "need 0 <="),
    (lambda d: d["planform"].update(tail_contact_width=0.05), "ski.planform.tail_contact_width",
     "must exceed the waist width"),
    (lambda d: d["planform"].update(tail_end_width=0.11), "ski.planform.tail_end_width",
     "widest"),
    (lambda d: (d["planform"].pop("tail_contact_width"), d["planform"].pop(
        "shovel_contact_width"), d["planform"].update(sidecut_radius=12.5, tip_end_width=0.13)),
     "ski.planform.tip_end_width", "widest"),
    (lambda d: (d["planform"].pop("tail_contact_width"), d["planform"].pop(
        "shovel_contact_width"), d["planform"].update(sidecut_radius=0.7)),
     "ski.planform.sidecut_radius", "must exceed the distance from waist to contact"),
    (lambda d: d["planform"].update(tail_contact_width=3.0, shovel_contact_width=3.0,
                                    tail_end_width=1.0, tip_end_width=1.0),
     "ski.planform.waist_width", "too tight"),
    (lambda d: d["planform"].update(sidcut_radius=12.5), "ski.planform.sidcut_radius",
     "valid: length"),
    (lambda d: d["core"].update(plateau_thickness=float("nan")), "ski.core.plateau_thickness",
     "finite"),
    (lambda d: d["camber"].update(shovel_rise=-0.01), "ski.camber.shovel_rise",
     "must not be negative"),
    (lambda d: d["layers"][3].update(material="balsa"), "ski.layers[3].material",
     "unknown material; valid: pe_base"),
    (lambda d: d["layers"].__setitem__(3, {"E": -1e9, "G": 1e9, "rho": 500.0,
                                           "thickness": "core"}),
     "ski.layers[3].E", "must be positive"),
    (lambda d: d["layers"].__setitem__(3, {"E": 1e9, "rho": 500.0, "thickness": "core"}),
     "ski.layers[3].G", "is required"),
    (lambda d: d["layers"][1].update(E=1e9), "ski.layers[1].E", "not both"),
    (lambda d: d["layers"][1].update(thickness="cor"), "ski.layers[1].thickness", '"core"'),
    (lambda d: d["layers"][1].update(thickness=0.0), "ski.layers[1].thickness",
     "must be positive"),
    (lambda d: d["layers"][1].update(thickness="core"), "ski.layers", "exactly one core"),
    (lambda d: d["layers"][0].update(side_material="balsa"), "ski.layers[0].side_material",
     "unknown material"),
    (lambda d: d["layers"][0].update(side_width=0.0), "ski.layers[0].side_width",
     "together"),
    (lambda d: d["layers"][0].update(side_height=0.001), "ski.layers[0].side_height",
     "at least the layer thickness"),
    (lambda d: d["layers"][0].update(side_width=0.04), "ski.layers[0].side_width",
     "less than half the smallest width"),
    (lambda d: d["layers"][0].update(colour="red"), "ski.layers[0].colour",
     "valid: material, thickness"),
    (lambda d: d.update(layers={"material": "titanal"}), "ski.layers", "array of tables"),
])
def test_bad_construction_names_the_field(layup, change, field, reason):
    d = copy.deepcopy(layup)
    change(d)
    err = _error(d)
    assert err.field == field
    assert reason in err.reason
    assert str(err).startswith(field)


def test_prefix_is_used_in_field_names(layup):
    d = copy.deepcopy(layup)
    d["layers"][2]["thickness"] = -1.0
    with pytest.raises(SpecError) as info:
        construction_from_dict(d, prefix="skis[1]")
    assert info.value.field == "skis[1].layers[2].thickness"
