"""Configuration files: TOML -> validated, fully resolved plain dict in SI units.

This is the boundary where user input is read, unit strings are converted and every value is
checked. Below it, skisim sees plain SI numbers only (and its frozen specs in :mod:`skisim.specs`).

Public API
----------
``load_config(source, overrides=(), *, command=None) -> dict``
    ``source`` is a TOML file path or an already parsed dict; ``overrides`` are ``--set`` strings
    (``"load.Fz=2.5 kN"``) or a ``{dotted.key: value}`` dict. Returns the resolved config: a
    JSON-serialisable dict in SI units, presets kept by name, defaults filled, unset optional keys
    left out. Resolving a resolved config gives the same dict (idempotent).
``apply_overrides(cfg, overrides) -> dict``
    Sets dotted keys on a (resolved) config and returns it resolved again. Unknown keys are
    rejected with the list of valid ones.
``valid_keys(cfg) -> list[str]``
    Every dotted key that may be set on ``cfg``.
``parse_override("a.b=value") -> (key, value)``
    The ``--set`` syntax: the value is read as a TOML value (``2e8``, ``[1, 2]``, ``"2.5 kN"``,
    ``true``); anything that is not valid TOML is taken as a bare string (``2.5 kN``, ``xt165``).

Errors are :class:`ConfigError` (a :class:`skisim.specs.SpecError`) naming the dotted field, the
value and the reason.

Units and angles
----------------
A plain number is SI: N, m, Pa, N/m^3, N m^2, kg/m, s, and **radians** for angles. A string
``"<number> <unit>"`` is converted (see :mod:`skisim.io.units`) after checking that the unit has the
field's dimension. For convenience an angle field ``X`` may instead be written as ``X_deg`` with a
plain number in degrees (``edge_angle_deg = 58`` is ``edge_angle = "58 deg"``); the resolved config
holds ``X`` in radians.

Sections and how to add one
---------------------------
Each top-level table (``[ski]``, ``[snow]``, ``[load]``, ...) is validated by a pydantic model
registered with :func:`register_section`::

    from skisim.io.config import ConfigSection, Quantity, register_section

    class SlopeSection(ConfigSection):
        inclination: Quantity("angle", lower=0.0, upper=math.pi / 2, upper_open=True,
                              hint="the slope's angle to the horizontal") = math.radians(15)

    register_section("slope", SlopeSection, commands=("turn",), fill_default=True)

``commands`` lists the commands that use the section (``None``: every command); with
``fill_default=True`` the section's defaults are filled in when the file omits it and the config is
loaded for one of those commands (``load_config(..., command="turn")``); with ``command=None`` only
sections used by every command are filled. Sections present in a file are always validated.

Modules that register sections are imported on demand from :data:`SECTION_MODULES` (a module that
does not exist yet is skipped), so a config with ``[scenario]`` loads in a fresh worker process
without anybody importing the dynamics first. ``ConfigSection`` forbids unknown keys (the error
lists the valid ones), converts ``X_deg`` aliases of angle fields, and turns validation failures
into ConfigError with dotted names. Build fields with :func:`Quantity` (a float with a dimension and
bounds) and :func:`QuantityArray`; a model may set ``exclusive_groups`` (tuples of keys of which at
most one is kept when an override sets one of them, e.g. ``("Mx", "edge_angle")``) and raise
:class:`FieldProblem` from validators to name a field relative to the section.
"""

from __future__ import annotations

import copy
import importlib
import math
import re
import tomllib
import typing
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, ClassVar

from pydantic import BaseModel, BeforeValidator, ConfigDict, ValidationError, model_validator

from skisim.specs import SpecError

from .units import DIMENSIONS, UnitError, to_si

__all__ = [
    "ConfigError",
    "ConfigSection",
    "FieldProblem",
    "Quantity",
    "QuantityArray",
    "SECTIONS",
    "SECTION_MODULES",
    "apply_overrides",
    "load_config",
    "parse_override",
    "register_section",
    "valid_keys",
]

#: Top-level keys that are not sections (free text kept in the resolved config).
META_KEYS = ("title", "description")

#: Modules imported on demand because they register sections (skipped while they do not exist).
SECTION_MODULES: tuple[str, ...] = ("skisim.io.dynamics_config", "skisim.io.skier_config",
                                    "skisim.io.bench_config")


class ConfigError(SpecError):
    """Invalid configuration input: names the dotted field, the value and the reason."""


class FieldProblem(ValueError):
    """Raised inside section validators: ``field`` is relative to the section ("table.xi")."""

    def __init__(self, field: str, value, reason: str):
        self.field, self.value, self.reason = field, value, reason
        super().__init__(reason)


# --------------------------------------------------------------------------- field types
@dataclass(frozen=True)
class UnitTag:
    """Marker in a field's metadata: the field's physical dimension (a key of DIMENSIONS)."""

    dimension: str


def _check_number(x: float, *, positive, nonnegative, lower, upper, upper_open, hint,
                  dimension) -> float:
    si = DIMENSIONS[dimension][1]
    if math.isnan(x):
        raise ValueError("is NaN: give a finite number")
    if not math.isfinite(x):
        raise ValueError("must be a finite number")
    if positive and x <= 0:
        raise ValueError("must be positive" + (f" ({hint})" if hint else ""))
    if nonnegative and x < 0:
        raise ValueError("must not be negative" + (f" ({hint})" if hint else ""))
    if dimension == "angle" and (lower is not None or upper is not None):
        lo = -math.inf if lower is None else lower
        hi = math.inf if upper is None else upper
        inside = lo <= x and (x < hi if upper_open else x <= hi)
        if not inside:
            interval = (f"[{math.degrees(lo):g}, {math.degrees(hi):g}{')' if upper_open else ']'}"
                        " deg")
            raise ValueError(
                f"must lie in {interval}, got {math.degrees(x):g} deg (a plain number is radians:"
                " write e.g. \"58 deg\", or a plain number of degrees under the key + _deg)")
        return x
    if lower is not None and x < lower:
        raise ValueError(f"must be at least {lower:g} {si}" + (f" ({hint})" if hint else ""))
    if upper is not None and (x >= upper if upper_open else x > upper):
        word = "below" if upper_open else "at most"
        raise ValueError(f"must be {word} {upper:g} {si}" + (f" ({hint})" if hint else ""))
    return x


def Quantity(dimension: str, *, positive: bool = False, nonnegative: bool = False,  # noqa: N802
             lower: float | None = None, upper: float | None = None, upper_open: bool = False,
             hint: str | None = None):
    """A float field with a physical dimension: plain SI number or unit string, checked.

    Parameters
    ----------
    dimension : str
        Key of :data:`skisim.io.units.DIMENSIONS` ("length", "force", "angle", ...).
    positive, nonnegative : bool
        Require x > 0, or x >= 0.
    lower, upper : float, optional
        Bounds in SI units (radians for angles); ``upper_open`` excludes the upper bound.
    hint : str, optional
        Extra words for the error message.

    Returns
    -------
    typing.Annotated
        A type for a pydantic field that accepts ``None`` (an unset optional field) too.
    """
    if dimension not in DIMENSIONS:
        raise KeyError(f"unknown dimension {dimension!r}; valid: {', '.join(DIMENSIONS)}")

    def convert(value):
        if value is None:
            return None
        try:
            x = to_si(value, dimension)
        except UnitError as exc:
            raise ValueError(str(exc)) from None
        return _check_number(x, positive=positive, nonnegative=nonnegative, lower=lower,
                             upper=upper, upper_open=upper_open, hint=hint, dimension=dimension)

    return Annotated[float | None, BeforeValidator(convert), UnitTag(dimension)]


def QuantityArray(dimension: str, *, positive: bool = False,  # noqa: N802
                  nonnegative: bool = False, hint: str | None = None):
    """A list-of-floats field with a physical dimension (each element number or unit string)."""

    def convert(value):
        if value is None:
            return None
        if isinstance(value, str | bytes) or not isinstance(value, Iterable):
            raise ValueError("must be an array of numbers, e.g. [0.0, 0.5, 1.0]")
        out = []
        for i, item in enumerate(value):
            try:
                x = to_si(item, dimension)
                out.append(_check_number(x, positive=positive, nonnegative=nonnegative,
                                         lower=None, upper=None, upper_open=False, hint=hint,
                                         dimension=dimension))
            except (UnitError, ValueError) as exc:
                raise ValueError(f"element [{i}] = {item!r} {exc}") from None
        return out

    return Annotated[list[float] | None, BeforeValidator(convert), UnitTag(dimension)]


def _section_model(annotation):
    """The ConfigSection subclass inside ``annotation`` (``X`` or ``X | None``), else None."""
    for candidate in (annotation, *typing.get_args(annotation)):
        if isinstance(candidate, type) and issubclass(candidate, ConfigSection):
            return candidate
    return None


def _unit_tag(field_info) -> UnitTag | None:
    for meta in field_info.metadata:
        if isinstance(meta, UnitTag):
            return meta
    return None


class ConfigSection(BaseModel):
    """Base of every config section: unknown keys forbidden, ``X_deg`` aliases for angles."""

    model_config = ConfigDict(extra="forbid", validate_default=False)

    #: Tuples of mutually exclusive keys: an override of one drops the others.
    exclusive_groups: ClassVar[tuple[tuple[str, ...], ...]] = ()

    @classmethod
    def angle_fields(cls) -> list[str]:
        return [name for name, info in cls.model_fields.items()
                if (tag := _unit_tag(info)) is not None and tag.dimension == "angle"]

    @model_validator(mode="before")
    @classmethod
    def _degree_aliases(cls, data):
        if not isinstance(data, Mapping):
            return data
        data = dict(data)
        for name in cls.angle_fields():
            alias = f"{name}_deg"
            if alias not in data:
                continue
            if name in data:
                raise FieldProblem(alias, data[alias], f"give either {name} or {alias}, not both")
            value = data.pop(alias)
            if isinstance(value, bool) or not isinstance(value, int | float | str):
                raise FieldProblem(alias, value, "must be a number of degrees")
            if isinstance(value, str):
                try:
                    data[name] = to_si(value, "angle")
                except UnitError as exc:
                    raise FieldProblem(alias, value, str(exc)) from None
            else:
                data[name] = math.radians(value) if math.isfinite(value) else value
        return data

    @classmethod
    def keys(cls) -> list[str]:
        """Dotted keys (relative to the section) that may be set."""
        out = []
        for name, info in cls.model_fields.items():
            sub = _section_model(info.annotation)
            if sub is not None:
                out.extend(f"{name}.{k}" for k in sub.keys())
            else:
                out.append(name)
        return out

    def resolved(self) -> dict:
        """The section as a plain dict; unset optional keys left out."""
        return self.model_dump(exclude_none=True)


@dataclass(frozen=True)
class SectionSpec:
    name: str
    model: type[ConfigSection]
    commands: tuple[str, ...] | None
    fill_default: bool


#: The registered sections, by name.
SECTIONS: dict[str, SectionSpec] = {}


def register_section(name: str, model: type[ConfigSection], *,
                     commands: Iterable[str] | None = None, fill_default: bool = False) -> None:
    """Register (or replace) the model that validates the config section ``[name]``.

    Parameters
    ----------
    name : str
        Section (top-level table) name.
    model : type
        A :class:`ConfigSection` subclass. It may define ``resolve(self) -> dict`` instead of the
        default ``resolved()`` (see the ski section) and ``exclusive_groups``.
    commands : iterable of str, optional
        Commands that use the section; None: all.
    fill_default : bool
        Fill the section's defaults when a config for one of ``commands`` omits it.
    """
    SECTIONS[name] = SectionSpec(name, model, None if commands is None else tuple(commands),
                                 fill_default)


def _import_section_modules() -> None:
    for module in SECTION_MODULES:
        try:
            importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name != module:
                raise


# --------------------------------------------------------------------------- [ski]
class SkiTableSection(ConfigSection):
    """``[ski.table]``: the ski as tables along its length (external checks use this form)."""

    xi: QuantityArray("length")
    width: QuantityArray("length", positive=True)
    EI: QuantityArray("bending_stiffness", positive=True)
    GJ: QuantityArray("bending_stiffness", positive=True)
    mass_per_length: QuantityArray("mass_per_length", nonnegative=True)
    thickness: QuantityArray("length", positive=True) = None
    camber: QuantityArray("length") = None
    centroid_height: QuantityArray("length", nonnegative=True) = None
    tail_contact_xi: Quantity("length", nonnegative=True) = None
    shovel_contact_xi: Quantity("length", nonnegative=True) = None

    @model_validator(mode="after")
    def _consistent(self):
        xi = self.xi
        if len(xi) < 3:
            raise FieldProblem("xi", xi, "needs at least 3 stations")
        if abs(xi[0]) > 1e-12:
            raise FieldProblem("xi", xi, "must start at 0 (the tail end)")
        for i in range(1, len(xi)):
            if xi[i] <= xi[i - 1]:
                raise FieldProblem("xi", xi, f"must be strictly increasing (tail end = 0 to tip):"
                                   f" xi[{i}] = {xi[i]:g} <= xi[{i - 1}] = {xi[i - 1]:g}")
        for name in ("width", "EI", "GJ", "mass_per_length", "thickness", "camber",
                     "centroid_height"):
            arr = getattr(self, name)
            if arr is not None and len(arr) != len(xi):
                raise FieldProblem(name, arr,
                                   f"must have the same length as xi ({len(xi)}), got {len(arr)}")
        for name in ("tail_contact_xi", "shovel_contact_xi"):
            v = getattr(self, name)
            if v is not None and v > xi[-1]:
                raise FieldProblem(name, v, f"must lie on the ski, within [0, {xi[-1]:g}] m")
        return self


_SKI_OWN_KEYS = ("preset", "table", "name", "stiffness_scale", "EI_scale", "GJ_scale")


class SkiSection(ConfigSection):
    """``[ski]``: a preset, a table (``[ski.table]``) or a construction (the other keys).

    ``stiffness_scale`` multiplies EI and GJ; ``EI_scale`` and ``GJ_scale`` multiply them further.
    """

    model_config = ConfigDict(extra="allow")

    preset: str | None = None
    table: SkiTableSection | None = None
    name: str | None = None
    stiffness_scale: Quantity("dimensionless", positive=True) = 1.0
    EI_scale: Quantity("dimensionless", positive=True) = 1.0
    GJ_scale: Quantity("dimensionless", positive=True) = 1.0

    @model_validator(mode="after")
    def _one_form(self):
        extra = dict(self.model_extra or {})
        if self.preset is not None and self.table is not None:
            raise FieldProblem("preset", self.preset,
                               "give either ski.preset or [ski.table], not both")
        if self.preset is not None or self.table is not None:
            if extra:
                key = sorted(extra)[0]
                form = "preset" if self.preset is not None else "table"
                raise FieldProblem(key, extra[key], f"unknown key for a {form} ski; valid keys: "
                                   + ", ".join(f"ski.{k}" for k in type(self).keys()))
        if self.preset is not None:
            _check_preset(self.preset, "SKI_PRESETS")
        return self

    @property
    def form(self) -> str:
        if self.preset is not None:
            return "preset"
        if self.table is not None:
            return "table"
        return "construction" if self.model_extra else "default"

    def resolve(self) -> dict:
        out = self.model_dump(exclude_none=True, exclude=set(self.model_extra or {}))
        form = self.form
        if form == "default":
            out["preset"] = DEFAULT_SKI_PRESET
        elif form == "construction":
            construction = _construction_si(dict(self.model_extra))
            if self.name is not None:
                construction.setdefault("name", self.name)
                out.pop("name")
            _validate_construction(construction)
            out.update(construction)
        return out


DEFAULT_SKI_PRESET = "xt165"


#: Dimensions of the construction form's values (skisim.construction.schema), for unit strings.
_CONSTRUCTION_TABLE_DIMENSIONS = {"planform": "length", "core": "length", "camber": "length"}
_LAYER_DIMENSIONS = {"thickness": "length", "side_width": "length", "side_height": "length",
                     "E": "pressure", "G": "pressure", "rho": "density"}


def _convert(value, dimension: str, field: str):
    if not isinstance(value, str):
        return value
    try:
        return to_si(value, dimension)
    except UnitError as exc:
        raise ConfigError(field, value, str(exc)) from None


def _construction_si(d: dict) -> dict:
    """Unit strings of a construction-form [ski] converted to SI, with the dimension checked
    (lengths in [planform], [core], [camber]; layer thicknesses and widths; E, G, rho)."""
    out = copy.deepcopy(d)
    for table, dimension in _CONSTRUCTION_TABLE_DIMENSIONS.items():
        if isinstance(out.get(table), dict):
            for key, value in out[table].items():
                out[table][key] = _convert(value, dimension, f"ski.{table}.{key}")
    layers = out.get("layers")
    if isinstance(layers, list):
        for i, layer in enumerate(layers):
            if not isinstance(layer, dict):
                continue
            for key, dimension in _LAYER_DIMENSIONS.items():
                if key in layer and not (key == "thickness" and layer[key] == "core"):
                    layer[key] = _convert(layer[key], dimension, f"ski.layers[{i}].{key}")
            for key in ("material", "side_material"):
                if isinstance(layer.get(key), dict):
                    for sub, dimension in (("E", "pressure"), ("G", "pressure"),
                                           ("rho", "density")):
                        if sub in layer[key]:
                            layer[key][sub] = _convert(layer[key][sub], dimension,
                                                       f"ski.layers[{i}].{key}.{sub}")
    return out


def _validate_construction(construction: dict) -> None:
    try:
        from skisim.construction import construction_from_dict
    except ImportError:
        raise ConfigError("ski", sorted(construction),
                          "the construction form of [ski] needs "
                          "skisim.construction.construction_from_dict, which is not available; "
                          "use ski.preset or [ski.table]") from None
    try:
        construction_from_dict(construction)
    except SpecError as exc:
        top = exc.field.count(".") == 1 and exc.field.startswith("ski.")
        if top and exc.reason.startswith("unknown key"):  # e.g. a misspelt "preset"
            raise ConfigError(exc.field, exc.value, "unknown key; valid keys: "
                              + ", ".join(f"ski.{k}" for k in _SKI_OWN_KEYS)
                              + " (or a construction: " + exc.reason.split("valid: ")[-1]
                              + ")") from None
        raise


# --------------------------------------------------------------------------- [snow]
DEFAULT_SNOW_PRESET = "hard"


class SnowSection(ConfigSection):
    """``[snow]``: a preset (default "hard") and/or explicit values, which override the preset's."""

    preset: str | None = None
    k: Quantity("foundation_stiffness", positive=True,
                hint="foundation stiffness of p = k d") = None
    hardness: Quantity("foundation_stiffness", positive=True,
                       hint="hypoplastic hardness H of F = H V") = None
    shear_strength: Quantity("pressure", nonnegative=True) = None
    mu0: Quantity("dimensionless", nonnegative=True) = None
    mu1: Quantity("slowness", nonnegative=True) = None
    unloading_f1: Quantity("dimensionless", lower=0.0, upper=1.0) = None
    unloading_f2: Quantity("dimensionless", lower=0.0, upper=1.0) = None

    @model_validator(mode="after")
    def _known_preset(self):
        if self.preset is not None:
            _check_preset(self.preset, "SNOW_PRESETS")
        return self

    def resolve(self) -> dict:
        out = self.resolved()
        out.setdefault("preset", DEFAULT_SNOW_PRESET)
        return out


# --------------------------------------------------------------------------- [load]
class LoadSection(ConfigSection):
    """``[load]``: the static load at the binding (seed 000). Exactly one of Mx and edge_angle."""

    exclusive_groups: ClassVar = (("Mx", "edge_angle"),)

    Fz: Quantity("force") = 2000.0  # the solver checks Fz + weight > 0 (it knows the weight)
    Mx: Quantity("moment") = None
    My: Quantity("moment") = 0.0
    edge_angle: Quantity("angle", lower=0.0, upper=math.pi / 2, upper_open=True) = None
    binding_xi: Quantity("length", nonnegative=True, hint="measured from the tail end") = None
    plate_length: Quantity("length", nonnegative=True, hint="0 = point load") = 0.30

    @model_validator(mode="after")
    def _one_of_mx_edge_angle(self):
        if (self.Mx is None) == (self.edge_angle is None):
            value = "neither given" if self.Mx is None else {"Mx": self.Mx,
                                                              "edge_angle": self.edge_angle}
            raise FieldProblem("Mx", value, "give exactly one of load.Mx and load.edge_angle")
        return self


class SolverSection(ConfigSection):
    """``[solver]``: numerical settings of the static solver (skisim.statics.PressureSolver).

    Unset keys take the solver's defaults. The dynamics may extend this model (subclass it and
    register the subclass) with its own settings.
    """

    n_elements: int | None = None
    n_contact_points: int | None = None
    tolerance: Quantity("dimensionless", positive=True) = None
    max_iterations: int | None = None
    n_eta: int | None = None
    output_per_element: int | None = None


register_section("ski", SkiSection, fill_default=True)
register_section("snow", SnowSection, fill_default=True)
register_section("load", LoadSection, commands=("pressure",), fill_default=True)
register_section("solver", SolverSection)


# --------------------------------------------------------------------------- reading
def _read_source(source) -> dict:
    if isinstance(source, Mapping):
        return copy.deepcopy(dict(source))
    path = Path(source)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError("config", str(path), "file not found") from None
    except OSError as exc:
        raise ConfigError("config", str(path), f"cannot be read ({exc.strerror})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("config", str(path), f"is not valid TOML: {exc}") from None


def parse_override(text: str) -> tuple[str, Any]:
    """Split a ``--set`` string ``"dotted.key=value"`` into the key and the parsed value.

    The value is read as a TOML value; if it is not valid TOML it is kept as a bare string, so
    ``load.Fz=2.5 kN``, ``load.Fz="2.5 kN"``, ``snow.k=2e8`` and ``ski.preset=xt165`` all work.
    """
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ConfigError("--set", text, "expected dotted.key=value, e.g. load.Fz=\"2.5 kN\"")
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def _as_override_dict(overrides) -> dict[str, Any]:
    if overrides is None:
        return {}
    if isinstance(overrides, Mapping):
        return dict(overrides)
    out: dict[str, Any] = {}
    for item in overrides:
        if isinstance(item, str):
            key, value = parse_override(item)
        else:
            key, value = item
        out[key] = value
    return out


def _section_keys(name: str, section: Mapping | None) -> list[str]:
    spec = SECTIONS[name]
    keys = list(spec.model.keys())
    for angle in spec.model.angle_fields():
        keys.append(f"{angle}_deg")
    if name == "ski" and isinstance(section, Mapping):  # construction keys present in the file
        keys.extend(k for k in _flat_keys(section) if k.split(".")[0] not in _SKI_OWN_KEYS)
        if isinstance(section.get("preset"), str):  # a preset may be changed key by key
            expanded = _preset_construction(section["preset"]) or {}
            keys.extend(k for k in _flat_keys(expanded) if k not in ("name", "provenance"))
    return sorted(set(keys), key=keys.index)


def _flat_keys(d: Mapping, prefix: str = "") -> list[str]:
    """Dotted leaf keys of a nested dict; a list of tables gives ``key`` and ``key[i].sub``."""
    out = []
    for k, v in d.items():
        if isinstance(v, Mapping):
            out.extend(_flat_keys(v, f"{prefix}{k}."))
        else:
            out.append(f"{prefix}{k}")
            if isinstance(v, list):
                for i, item in enumerate(v):
                    if isinstance(item, Mapping):
                        out.extend(_flat_keys(item, f"{prefix}{k}[{i}]."))
    return out


_INDEXED = re.compile(r"^(?P<key>[^\[\]]+)\[(?P<index>\d+)\]$")


def valid_keys(cfg: Mapping | None = None) -> list[str]:
    """Every dotted key that may be set on ``cfg`` (all registered sections' keys).

    Parameters
    ----------
    cfg : dict, optional
        A config; for a construction-form ski its own keys are listed too.

    Returns
    -------
    list of str
        Dotted keys such as ``"load.Fz"``, ``"snow.k"``, ``"ski.table.EI"``.
    """
    _import_section_modules()
    cfg = cfg or {}
    out = []
    for name in SECTIONS:
        out.extend(f"{name}.{k}" for k in _section_keys(name, cfg.get(name)))
    return out


def _set_dotted(cfg: dict, key: str, value) -> None:
    _import_section_modules()  # sections registered elsewhere must be known before the check
    parts = key.split(".")
    if len(parts) < 2 or not all(parts):
        raise ConfigError(key, value, "expected a dotted key such as load.Fz; valid keys: "
                          + ", ".join(valid_keys(cfg)))
    section = parts[0]
    if section not in SECTIONS:
        raise ConfigError(key, value, "unknown section [" + section + "]; valid keys: "
                          + ", ".join(valid_keys(cfg)))
    rel = ".".join(parts[1:])
    if section == "ski":
        _switch_ski_form(cfg, parts[1])
    construction_ski = section == "ski" and parts[1] not in _SKI_OWN_KEYS and not (
        isinstance(cfg.get("ski"), Mapping)
        and ("preset" in cfg["ski"] or "table" in cfg["ski"]))
    if not construction_ski:
        allowed = _section_keys(section, cfg.get(section))
        if rel not in allowed and not any(k.startswith(rel + ".") for k in allowed):
            raise ConfigError(key, value, "unknown key; valid keys: "
                              + ", ".join(f"{section}.{k}" for k in allowed))
    node = cfg.setdefault(section, {})
    for part in parts[1:-1]:
        indexed = _INDEXED.match(part)
        if indexed:  # "layers[3]": an existing table of a list of tables
            items = node.get(indexed["key"])
            index = int(indexed["index"])
            if not isinstance(items, list) or index >= len(items) or not isinstance(
                    items[index], dict):
                raise ConfigError(key, value, f"{section}.{part} does not exist; valid keys: "
                                  + ", ".join(valid_keys(cfg)))
            node = items[index]
            continue
        nxt = node.get(part)
        if not isinstance(nxt, dict):
            nxt = {}
            node[part] = nxt
        node = nxt
    leaf = parts[-1]
    node[leaf] = value
    # an override of one of a group of exclusive keys drops the others (and their _deg aliases)
    if len(parts) == 2:
        stem = leaf[:-4] if leaf.endswith("_deg") else leaf
        for group in SECTIONS[section].model.exclusive_groups:
            if stem in group:
                for other in group:
                    if other != stem:
                        node.pop(other, None)
                        node.pop(f"{other}_deg", None)
                if leaf != stem:
                    node.pop(stem, None)
                else:
                    node.pop(f"{stem}_deg", None)


def _switch_ski_form(cfg: dict, head: str) -> None:
    """The three forms of [ski] exclude each other: an override of ``ski.preset`` replaces a
    table or construction, one of ``ski.table.*`` replaces a preset or construction, and a
    construction key on a preset ski first expands the preset into its construction (so
    ``--set ski.planform.waist_width="70 mm"`` makes a variant of the preset)."""
    ski = cfg.get("ski")
    if not isinstance(ski, dict) or head in ("name", "stiffness_scale", "EI_scale", "GJ_scale"):
        return
    construction = [k for k in ski if k not in _SKI_OWN_KEYS]
    if head in ("preset", "table"):  # a new form: the old one and its name go
        if not ((head == "preset" and "preset" in ski) or (head == "table" and "table" in ski)):
            ski.pop("name", None)
        ski.pop("table" if head == "preset" else "preset", None)
        for k in construction:
            del ski[k]
    elif "preset" in ski:
        expanded = _preset_construction(ski["preset"])
        if expanded is None:
            return
        preset = ski.pop("preset")
        expanded.setdefault("provenance", "")
        expanded["provenance"] = (f"preset {preset} changed by overrides; "
                                  + str(expanded["provenance"]))
        if "name" not in ski:
            ski["name"] = f"{preset}-modified"
        ski.update({k: v for k, v in expanded.items() if k != "name"})


def _preset_construction(name: str) -> dict | None:
    """The construction dict of a packaged ski preset (None if unknown or unavailable)."""
    try:
        from skisim.data import SKI_PRESETS, ski_preset_dict
    except ImportError:
        return None
    if name not in SKI_PRESETS:
        return None
    return copy.deepcopy(ski_preset_dict(name))


def _check_preset(preset: str, registry: str) -> None:
    """Raise FieldProblem("preset", ...) unless ``preset`` is in ``skisim.data.<registry>``."""
    from skisim import data

    names = getattr(data, registry)
    if preset not in names:
        raise FieldProblem("preset", preset, "unknown preset; valid: " + ", ".join(names))


def _problem_from_validation(section: str, exc: ValidationError, model) -> ConfigError:
    err = exc.errors()[0]
    loc = [str(p) for p in err.get("loc", ()) if not isinstance(p, int)]
    ctx = err.get("ctx") or {}
    original = ctx.get("error")
    if isinstance(original, FieldProblem):
        field = ".".join([section, *loc, original.field]) if original.field else section
        return ConfigError(field, original.value, original.reason)
    if isinstance(original, SpecError):
        return ConfigError(original.field, original.value, original.reason)
    field = ".".join([section, *loc])
    kind = err.get("type", "")
    value = err.get("input")
    if kind == "extra_forbidden":
        sub = model
        for part in loc[:-1]:
            sub = _section_model(sub.model_fields[part].annotation) or sub
        keys = [f"{section}.{'.'.join(loc[:-1]) + '.' if loc[:-1] else ''}{k}" for k in sub.keys()]
        return ConfigError(field, value, "unknown key; valid keys: " + ", ".join(keys))
    if kind == "missing":
        return ConfigError(field, None, "is required")
    reason = err.get("msg", "is invalid")
    for prefix in ("Value error, ", "Assertion failed, "):
        if reason.startswith(prefix):
            reason = reason[len(prefix):]
    if isinstance(original, Exception) and not isinstance(original, FieldProblem):
        reason = str(original)
    return ConfigError(field, value, reason)


def _validate_section(name: str, raw) -> dict:
    spec = SECTIONS[name]
    if not isinstance(raw, Mapping):
        raise ConfigError(name, raw, f"must be a table ([{name}])")
    try:
        model = spec.model.model_validate(dict(raw))
    except ValidationError as exc:
        raise _problem_from_validation(name, exc, spec.model) from None
    except FieldProblem as exc:  # raised outside pydantic's wrapping (e.g. in resolve)
        raise ConfigError(f"{name}.{exc.field}", exc.value, exc.reason) from None
    try:
        return model.resolve() if hasattr(model, "resolve") else model.resolved()
    except FieldProblem as exc:
        raise ConfigError(f"{name}.{exc.field}", exc.value, exc.reason) from None


def _resolve(raw: dict, command: str | None) -> dict:
    _import_section_modules()
    out: dict[str, Any] = {}
    for key in raw:
        if key in META_KEYS:
            if not isinstance(raw[key], str):
                raise ConfigError(key, raw[key], "must be a string")
            out[key] = raw[key]
        elif key not in SECTIONS:
            raise ConfigError(key, raw[key], "unknown section; valid sections: "
                              + ", ".join([*SECTIONS, *META_KEYS]))
    for name, spec in SECTIONS.items():
        if name in raw:
            out[name] = _validate_section(name, raw[name])
        elif spec.fill_default and (spec.commands is None or command in spec.commands):
            out[name] = _validate_section(name, {})
    return out


def load_config(source, overrides=(), *, command: str | None = None) -> dict:
    """Read, override, validate and resolve a config.

    Parameters
    ----------
    source : str, os.PathLike or dict
        Path of a TOML file, or an already parsed (or resolved) config dict (not modified).
    overrides : iterable of str, or dict
        ``--set`` strings ``"dotted.key=value"`` or a ``{dotted.key: value}`` dict, applied
        before validation.
    command : str, optional
        The command the config is for ("pressure", "turn"): its sections' defaults are filled.

    Returns
    -------
    dict
        The resolved config: plain JSON-serialisable values in SI units (radians for angles),
        presets by name, defaults filled.

    Raises
    ------
    ConfigError
        Naming the dotted field, the value and the reason.
    """
    raw = _read_source(source)
    for key, value in _as_override_dict(overrides).items():
        _set_dotted(raw, key, value)
    return _resolve(raw, command)


def apply_overrides(cfg: Mapping, overrides, *, command: str | None = None) -> dict:
    """Set dotted keys on a config and return it resolved again (``cfg`` is not modified).

    Parameters
    ----------
    cfg : dict
        A config (raw or resolved).
    overrides : dict or iterable of str
        ``{dotted.key: value}`` (values may be unit strings) or ``--set`` strings.

    Returns
    -------
    dict
        The resolved config.

    Raises
    ------
    ConfigError
        For an unknown key (listing the valid ones) or an invalid value.
    """
    return load_config(cfg, overrides, command=command)
