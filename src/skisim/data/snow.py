"""Snow presets, each with its provenance.

The linear foundation stiffness k of the statics (p = k d) and the hypoplastic hardness H of the
dynamics (F_p = H V while loading) are the same loading stiffness for an edged ski: per unit
length the statics' normal force k e^2 / (2 sin theta) has the component k e^2 / (2 tan theta)
normal to the snow, exactly H V with V = e^2 / (2 tan theta). The presets therefore set k = H.

No seed gives k for seed 000's "hard snow". The choice below: published hardness values for
groomed slopes span H = 0.04 to 90 N/mm^3 (penetration tests quoted in the design notes from
the Innsbruck group's snow measurements); seed 002 calls H = 0.01 N/mm^3 "quite soft". We take
decade steps: "soft" = 0.01 N/mm^3 (seed 002), "medium" = 0.1 N/mm^3 (the low end of groomed
slopes), "hard" = 1 N/mm^3 (near the geometric centre, 1.9 N/mm^3, of the published range).
These are choices, not measurements; `skisim pressure` reports how the peak pressure scales with
k (peak ~ sqrt(k) for a narrow edge strip).
"""

from __future__ import annotations

from ..specs import Snow, SpecError

_PRESETS = {
    "hard": dict(k=1.0e9, hardness=1.0e9, shear_strength=0.036e6, mu0=0.04, mu1=0.0,
                 provenance="chosen: 1 N/mm^3, near the geometric centre of the published "
                            "groomed-slope range 0.04-90 N/mm^3; p* = seed 002 'large'; "
                            "mu 0.04 (hard, cold snow, assumed)"),
    "medium": dict(k=1.0e8, hardness=1.0e8, shear_strength=0.030e6, mu0=0.06, mu1=0.0,
                   provenance="chosen: 0.1 N/mm^3, low end of groomed slopes; p* = seed 002 "
                              "'medium'; mu 0.06 (assumed)"),
    "soft": dict(k=1.0e7, hardness=1.0e7, shear_strength=0.030e6, mu0=0.080, mu1=0.004,
                 provenance="seed 002: H = 0.01 N/mm^3 ('quite soft'), p* = 0.030 MPa, "
                            "mu = 0.080 + 0.004 v"),
    "seed002-small": dict(k=1.0e7, hardness=1.0e7, shear_strength=0.025e6, mu0=0.080,
                          mu1=0.004, provenance="seed 002, small shear strength"),
    "seed002-medium": dict(k=1.0e7, hardness=1.0e7, shear_strength=0.030e6, mu0=0.080,
                           mu1=0.004, provenance="seed 002, medium shear strength"),
    "seed002-large": dict(k=1.0e7, hardness=1.0e7, shear_strength=0.036e6, mu0=0.080,
                          mu1=0.004, provenance="seed 002, large shear strength"),
    "seed001": dict(k=1.0e7, hardness=1.0e7, shear_strength=0.030e6, mu0=0.07, mu1=0.0,
                    provenance="seed 001: mu = 0.07 (Kaps et al. 1996); H and p* not stated "
                               "there, taken from seed 002 (H = 0.01 N/mm^3, p* = 0.030 MPa)"),
}

SNOW_PRESETS: tuple[str, ...] = tuple(_PRESETS)


def snow_preset(name: str) -> Snow:
    """The named snow preset (see :data:`SNOW_PRESETS`)."""
    try:
        values = _PRESETS[name]
    except KeyError:
        raise SpecError("snow.preset", name,
                        "unknown preset; valid: " + ", ".join(SNOW_PRESETS)) from None
    return Snow(name=name, **values)


def snow_preset_values(name: str) -> dict:
    """The preset's parameters as a plain dict (for configs that override some of them)."""
    snow_preset(name)
    return dict(_PRESETS[name])
