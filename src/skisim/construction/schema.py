"""The construction form of the ``[ski]`` config section: a validated SI dict -> the specs.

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

    [core]                               # required: core thickness profile, EITHER the
    plateau_thickness = 0.0095           #   plateau form (form = "plateau", the default) [m]
    plateau_start_xi = 0.55              # [m]
    plateau_end_xi = 0.95                # [m]
    tail_thickness = 0.0012              # [m] reached at tail_xi, constant behind it
    tail_xi = 0.0                        # [m] (xt165: the tail end)
    shovel_thickness = 0.0015            # [m] reached at shovel_xi, constant ahead of it
    shovel_xi = 1.495                    # [m]
    # ... OR the spline form: control points joined by PCHIP (SplineCoreProfile)
    # form = "spline"
    # stations_xi = [0.0, 0.3, 0.6, 0.9, 1.2, 1.65]          # [m] strictly increasing, on the ski
    # thickness = [0.0012, 0.005, 0.0095, 0.009, 0.004, 0.0015]   # [m] one per station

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

The dict is validated at the io boundary (:class:`skisim.io.ski_section.ConstructionSection`:
unknown and missing keys, unit strings, types, material names); this module only maps it onto the
specs, whose own checks (positive, ordered, exactly one core layer, contact widths or the sidecut
radius, ...) raise :class:`~skisim.specs.SpecError` with dotted names under ``prefix`` ("ski"),
e.g. ``ski.layers[3].E``. Named materials are looked up in the ``materials`` mapping passed in
(:func:`skisim.construction.packaged_materials` for the packaged table).
"""

from __future__ import annotations

import dataclasses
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

from .profiles import CORE_FORMS, SplineCoreProfile

__all__ = ["construction_from_dict"]


def _material(field: str, spec, materials: Mapping[str, Material] | None) -> Material:
    """A named material of ``materials``, or a custom {E, G, rho[, name]} table."""
    if isinstance(spec, str):
        if materials is None or spec not in materials:
            valid = ", ".join(materials) if materials else "none (no materials table given)"
            raise SpecError(field, spec, f"unknown material; valid: {valid}")
        return dataclasses.replace(materials[spec], field=field)
    return Material(E=spec["E"], G=spec["G"], rho=spec["rho"],
                    name=str(spec.get("name", "custom")), field=field)


def _layer(field: str, d: Mapping, materials: Mapping[str, Material] | None) -> Layer:
    if "material" in d:
        mat = _material(f"{field}.material", d["material"], materials)
    else:
        mat = _material(field, {k: d[k] for k in ("E", "G", "rho", "name") if k in d},
                        materials)
    thickness = None if d["thickness"] == "core" else d["thickness"]
    side = None
    if "side_material" in d:
        side = _material(f"{field}.side_material", d["side_material"], materials)
    return Layer(material=mat, thickness=thickness, side_material=side,
                 side_width=d.get("side_width", 0.0), side_height=d.get("side_height"),
                 field=field)


def _core(d: Mapping, planform: PlanForm, field: str) -> CoreProfile | SplineCoreProfile:
    """The core profile of a core table: the plateau form (``form`` absent or "plateau") or
    the spline form (``form = "spline"``, ``stations_xi``, ``thickness``)."""
    d = dict(d)
    form = d.pop("form", "plateau")
    if form not in CORE_FORMS:
        raise SpecError(f"{field}.form", form, "unknown core form; valid: " + ", ".join(CORE_FORMS))
    if form == "plateau":
        return CoreProfile(**d, field=field)
    core = SplineCoreProfile(**d, field=field)
    core.check_on_ski(planform.length)
    return core


def construction_from_dict(d: Mapping, *, materials: Mapping[str, Material] | None = None,
                           prefix: str = "ski") -> Construction:
    """Map a validated construction dict (SI values) onto a :class:`Construction`.

    Parameters
    ----------
    d : mapping
        Keys ``name``, ``provenance`` (optional), ``planform``, ``core``, ``camber``
        (optional), ``layers`` as in the module docstring, already validated (by
        :mod:`skisim.io.config`, or a packaged preset file).
    materials : mapping of str to Material, optional
        The materials that layers may name (e.g. :func:`skisim.construction.packaged_materials`);
        None: only custom materials.
    prefix : str
        Dotted prefix of the field names in error messages.

    Returns
    -------
    Construction

    Raises
    ------
    SpecError
        From the specs' checks, naming the dotted field (``ski.layers[3].E``), the value and the
        reason; also for a dict of the wrong shape (validate it at the io boundary first).
    """
    try:
        planform = PlanForm(**d["planform"], field=f"{prefix}.planform")
        core = _core(d["core"], planform, f"{prefix}.core")
        camber = CamberProfile(**d.get("camber", {}), field=f"{prefix}.camber")
        layers = tuple(_layer(f"{prefix}.layers[{i}]", layer, materials)
                       for i, layer in enumerate(d["layers"]))
    except (KeyError, TypeError, AttributeError) as exc:
        raise SpecError(prefix, type(d).__name__,
                        f"is not a validated construction dict ({type(exc).__name__}: {exc}); "
                        "validate it with skisim.io.config.load_config") from None
    return Construction(planform=planform, core=core, camber=camber, layers=layers,
                        name=d.get("name", "custom"),
                        provenance=d.get("provenance", "user supplied construction"),
                        field=prefix)
