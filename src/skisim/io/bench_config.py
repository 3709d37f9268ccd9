"""Config section ``[bench]``: the geometry of the virtual bench tests (skisim bench, calibrate,
compare).

Every key is optional; an unset key takes the documented default, which depends on the ski and is
filled in by :func:`skisim.workbench.bench_geometry`: supports at the tail and shovel contact
points, the three-point load at the mounting point, the clamp over the binding plate (mounting
point +- 0.15 m), the fore/aft loads at the shovel/tail contact points, ``load = 100 N`` and
``torque = 10 N m`` for the reported lines. Stations are measured from the tail end [m].
"""

from __future__ import annotations

from pydantic import model_validator

from skisim.io.config import ConfigSection, FieldProblem, Quantity, QuantityArray, register_section

__all__ = ["BenchSection"]


class BenchSection(ConfigSection):
    """``[bench]``: supports, clamp and load points of the bench tests (SI, from the tail end)."""

    supports_xi: QuantityArray("length", nonnegative=True) = None
    center_load_xi: Quantity("length", nonnegative=True) = None
    clamp_xi: QuantityArray("length", nonnegative=True) = None
    forebody_load_xi: Quantity("length", nonnegative=True) = None
    afterbody_load_xi: Quantity("length", nonnegative=True) = None
    load: Quantity("force", positive=True, hint="the point load of the reported lines") = 100.0
    torque: Quantity("moment", positive=True, hint="the torque of the reported lines") = 10.0

    @model_validator(mode="after")
    def _pairs(self):
        for name, words in (("supports_xi", "[rear, front] support"),
                            ("clamp_xi", "[start, end] of the clamp")):
            pair = getattr(self, name)
            if pair is None:
                continue
            if len(pair) != 2:
                raise FieldProblem(name, pair, f"must be two stations: {words} [m]")
            if not pair[0] < pair[1]:
                raise FieldProblem(name, pair, f"must be increasing: {words} from the tail end")
        return self


register_section("bench", BenchSection, commands=("bench", "calibrate", "compare"),
                 fill_default=True)
