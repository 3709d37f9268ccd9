"""The input/output boundary: configs and results.

- :mod:`skisim.io.config` - TOML configs -> validated, resolved dicts in SI units
  (``load_config``, ``apply_overrides``, ``valid_keys``, ``register_section``);
- :mod:`skisim.io.units` - unit strings ("2 kN", "58 deg", "0.01 N/mm^3") -> SI floats;
- :mod:`skisim.io.results` - NetCDF and JSON writers with NetCDF-safe attrs.

Only this package (and the CLI above it) imports pydantic.
"""
