"""Helpers for the CLI tests: paths, a minimal TOML writer, a small table-form ski config."""

import json
import math
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return "nan" if isinstance(value, float) and math.isnan(value) else repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(value)


def to_toml(cfg: dict, prefix: str = "") -> str:
    """A minimal TOML writer for test configs (tables of scalars and arrays)."""
    scalars = [f"{k} = {_toml_value(v)}" for k, v in cfg.items() if not isinstance(v, dict)]
    text = (f"[{prefix}]\n" if prefix and scalars else "") + "".join(s + "\n" for s in scalars)
    for key, value in cfg.items():
        if isinstance(value, dict):
            text += "\n" + to_toml(value, f"{prefix}.{key}" if prefix else key)
    return text


def table_ski_config(n: int = 13, **table_changes) -> dict:
    """A small table-form ski (parabolic sidecut, uniform stiffness) with seed 000's load."""
    xi = [1.6 * i / (n - 1) for i in range(n)]
    table = {
        "xi": xi,
        "width": [0.07 + 0.04 * ((x - 0.8) / 0.8) ** 2 for x in xi],
        "EI": [300.0] * n,
        "GJ": [200.0] * n,
        "mass_per_length": [1.2] * n,
    }
    table.update(table_changes)
    return {
        "ski": {"table": table},
        "snow": {"preset": "hard"},
        "load": {"Fz": "2 kN", "My": "20 N m", "edge_angle": "58 deg"},
    }
