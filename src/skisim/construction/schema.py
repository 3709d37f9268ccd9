"""Validation of the construction form of the ``[ski]`` config section (plain dict -> spec).

Schema (all values SI, already converted from unit strings by the config layer)::

    name = "my ski"                      # optional, default "custom"
    provenance = "where the data come from"   # optional

    [planform]                           # required
    length = 1.65                        # [m] tail end (xi = 0) to tip end
    tail_contact_xi = 0.020              # [m] widest rear point
    waist_xi = 0.681                     # [m] narrowest point
    shovel_contact_xi = 1.495            # [m] widest front point
    tail_end_width = 0.096               # [m] full widths
    waist_width = 0.067
    tip_end_width = 0.070
    tail_contact_width = 0.102           # EITHER both contact widths (circle through the three
    shovel_contact_width = 0.120         #   edge points) ...
    # sidecut_radius = 12.5              # ... OR the radius [m] (lowest point at the waist)

    [core]                               # required: core thickness profile
    plateau_thickness = 0.0095           # [m]
    plateau_start_xi = 0.55              # [m]
    plateau_end_xi = 0.95                # [m]
    tail_thickness = 0.0012              # [m] reached at tail_xi, constant behind it
    tail_xi = 0.0                        # [m] (xt165: the tail end)
    shovel_thickness = 0.0015            # [m] reached at shovel_xi, constant ahead of it
    shovel_xi = 1.495                    # [m]

    [camber]                             # optional (defaults shown; assumed values)
    camber_height = 0.003                # [m] at mid contact length (negative = rocker)
    shovel_rise = 0.028                  # [m] at the tip end
    tail_rise = 0.010                    # [m] at the tail end

    [[layers]]                           # required, bottom (base) to top
    material = "pe_base"                 # a packaged material (skisim.data.MATERIALS) ...
    thickness = 0.0013                   # [m], or "core" for the one core layer
    side_material = "steel_edge"         # optional side inserts, named or {E, G, rho}
    side_width = 0.002                   # [m] each side
    side_height = 0.0022                 # [m] optional, default the layer thickness

    [[layers]]
    E = 70e9                             # ... or a custom material: E [Pa], G [Pa],
    G = 26.5e9                           #     rho [kg/m^3] (and optional name) instead of
    rho = 2810.0                         #     `material`
    thickness = 0.0008

Errors are :class:`~skisim.specs.SpecError` with dotted names under ``prefix`` ("ski"), e.g.
``ski.layers[3].E``; unknown keys are reported with the valid ones.
"""

from __future__ import annotations

from collections.abc import Mapping

from skisim.specs.construction import (
    CamberProfile,
    Construction,
    CoreProfile,
    Layer,
    Material,
    PlanForm,
)
from skisim.specs.ski import SpecError

PLANFORM_KEYS = ("length", "tail_contact_xi", "waist_xi", "shovel_contact_xi", "tail_end_width",
                 "waist_width", "tip_end_width", "tail_contact_width", "shovel_contact_width",
                 "sidecut_radius")
PLANFORM_REQUIRED = PLANFORM_KEYS[:7]
CORE_KEYS = ("plateau_thickness", "plateau_start_xi", "plateau_end_xi", "tail_thickness",
             "tail_xi", "shovel_thickness", "shovel_xi")
CAMBER_KEYS = ("camber_height", "shovel_rise", "tail_rise")
MATERIAL_KEYS = ("E", "G", "rho", "name")
LAYER_KEYS = ("material", "thickness", "side_material", "side_width", "side_height", *MATERIAL_KEYS)
TOP_KEYS = ("name", "provenance", "planform", "core", "camber", "layers")


def _check_keys(field: str, d, valid, required=()) -> None:
    if not isinstance(d, Mapping):
        raise SpecError(field, d, "must be a table (dict)")
    for key in d:
        if key not in valid:
            raise SpecError(f"{field}.{key}", d[key],
                            f"unknown key; valid: {', '.join(valid)}")
    for key in required:
        if key not in d:
            raise SpecError(f"{field}.{key}", None, "is required")


def _material(field: str, spec) -> Material:
    """A named packaged material, or a custom {E, G, rho[, name]} table."""
    from skisim.data import MATERIALS, material

    if isinstance(spec, str):
        if spec not in MATERIALS:
            raise SpecError(field, spec, f"unknown material; valid: {', '.join(MATERIALS)}")
        mat = material(spec)
        return Material(E=mat.E, G=mat.G, rho=mat.rho, name=mat.name, field=field)
    _check_keys(field, spec, MATERIAL_KEYS, required=("E", "G", "rho"))
    return Material(E=spec["E"], G=spec["G"], rho=spec["rho"],
                    name=str(spec.get("name", "custom")), field=field)


def _layer(field: str, d) -> Layer:
    _check_keys(field, d, LAYER_KEYS, required=("thickness",))
    custom = [k for k in ("E", "G", "rho") if k in d]
    if "material" in d:
        if custom:
            raise SpecError(f"{field}.{custom[0]}", d[custom[0]],
                            "give either material or custom E, G, rho, not both")
        mat = _material(f"{field}.material", d["material"])
    else:
        if not custom:
            raise SpecError(f"{field}.material", None,
                            "is required (a material name) unless E, G and rho are given")
        mat = _material(field, {k: d[k] for k in MATERIAL_KEYS if k in d})
    thickness = d["thickness"]
    if isinstance(thickness, str):
        if thickness != "core":
            raise SpecError(f"{field}.thickness", thickness, 'must be a length [m] or "core"')
        thickness = None
    side = None
    if "side_material" in d:
        side = _material(f"{field}.side_material", d["side_material"])
    return Layer(material=mat, thickness=thickness, side_material=side,
                 side_width=d.get("side_width", 0.0), side_height=d.get("side_height"),
                 field=field)


def construction_from_dict(d: Mapping, prefix: str = "ski") -> Construction:
    """Validate a plain dict (parsed TOML, SI values) of the construction form of ``[ski]``.

    Parameters
    ----------
    d : mapping
        Keys ``name``, ``provenance`` (optional), ``planform``, ``core``, ``camber``
        (optional), ``layers`` as in the module docstring.
    prefix : str
        Dotted prefix of the field names in error messages.

    Returns
    -------
    Construction

    Raises
    ------
    SpecError
        Naming the dotted field (``ski.layers[3].E``), the value and the reason.
    """
    _check_keys(prefix, d, TOP_KEYS, required=("planform", "core", "layers"))
    pf = d["planform"]
    _check_keys(f"{prefix}.planform", pf, PLANFORM_KEYS, required=PLANFORM_REQUIRED)
    planform = PlanForm(**pf, field=f"{prefix}.planform")
    core_d = d["core"]
    _check_keys(f"{prefix}.core", core_d, CORE_KEYS, required=CORE_KEYS)
    core = CoreProfile(**core_d, field=f"{prefix}.core")
    camber_d = d.get("camber", {})
    _check_keys(f"{prefix}.camber", camber_d, CAMBER_KEYS)
    camber = CamberProfile(**camber_d, field=f"{prefix}.camber")
    layers_d = d["layers"]
    if isinstance(layers_d, (str, bytes, Mapping)) or not hasattr(layers_d, "__iter__"):
        raise SpecError(f"{prefix}.layers", layers_d, "must be an array of tables")
    layers = tuple(_layer(f"{prefix}.layers[{i}]", layer) for i, layer in enumerate(layers_d))
    for name in ("name", "provenance"):
        if name in d and not isinstance(d[name], str):
            raise SpecError(f"{prefix}.{name}", d[name], "must be a string")
    return Construction(planform=planform, core=core, camber=camber, layers=layers,
                        name=d.get("name", "custom"),
                        provenance=d.get("provenance", "user supplied construction"),
                        field=prefix)
