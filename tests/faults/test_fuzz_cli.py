"""Fuzz of the CLI entry point, in-process: generated ``--set`` strings, TOML bytes and config
dicts through ``skisim pressure`` (solved for real when valid) and ``skisim turn`` (the config
path only: a valid config stops where the simulation would start). Every input ends in exit 0,
exit 2 with one ``error: <field> = <value>: <reason>`` line, or exit 1 with one
``error: SolverError: ...`` line; never a traceback.

Examples per test (``MAX_EXAMPLES``): 600 generated inputs in all.
"""

import contextlib
import io
import math
import re

import hypothesis.strategies as st
import pytest
from cli.clihelpers import to_toml
from faults.faulthelpers import EXAMPLES, SEED000
from hypothesis import HealthCheck, given, settings

from skisim import api
from skisim.cli import main

SLEDGE = EXAMPLES / "seed001_sledge.toml"
MAX_EXAMPLES = {"set": 220, "toml_bytes": 120, "dicts": 140, "turn": 120}

FIELD_ERROR = re.compile(r"^error: [^\s=][^=]* = .*: .+$")
SOLVER_ERROR = re.compile(r"^error: (SolverError|DivergenceError): .+$")

KEYS = ["load.Fz", "load.My", "load.Mx", "load.edge_angle", "load.edge_angle_deg",
        "load.plate_length", "load.binding_xi", "snow.k", "snow.preset", "snow.hardness",
        "snow.shear_strength", "ski.preset", "ski.stiffness_scale", "title"]
TURN_KEYS = ["scenario.edge_angle", "scenario.v0", "scenario.start_angle", "scenario.duration",
             "scenario.model", "scenario.stiffness_scale", "sledge.mass", "sledge.drag_area",
             "slope.inclination", "snow.mu0", "snow.mu1", "snow.hardness", "ski.preset"]
UNITS = ["", "N", "kN", "m", "mm", "deg", "rad", "kg", "N m", "N/m^3", "N/mm^3", "MPa", "kPa",
         "s", "m/s", "%", "kN/", "/", "xyz", "deg deg", "1/s", "e3"]

numbers = st.one_of(st.integers(-10**6, 10**12), st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from([0, -0.0, 1e-300, 1e300, 58, 2000, 1e8]))
unit_strings = st.builds(lambda n, u: f"{n} {u}".strip(), numbers, st.sampled_from(UNITS))
words = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=12)
python_values = st.recursive(
    st.one_of(numbers, unit_strings, st.booleans(), words),
    lambda inner: st.lists(inner, max_size=3), max_leaves=5)


def toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    if isinstance(value, float) and math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return "[" + ", ".join(toml_value(v) for v in value) + "]"


value_texts = st.one_of(python_values.map(toml_value), words,
                        st.sampled_from(["", "[", "{", "{a = 1}", '"', "2 kN", "nan", "=1"]))
set_strings = st.one_of(
    st.builds(lambda k, v: f"{k}={v}", st.sampled_from(KEYS) | words, value_texts),
    words)


def run_cli(argv):
    """(status, stdout, stderr) of skisim.cli.main(argv); a traceback fails the test."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main([str(a) for a in argv])
    return status, out.getvalue(), err.getvalue()


def check(argv, status, err):
    assert "Traceback" not in err, (argv, err)
    lines = err.strip().splitlines()
    if status == 0:
        return
    assert len(lines) == 1, (argv, status, err)
    if status == 2:
        assert FIELD_ERROR.match(lines[0]), (argv, lines[0])
    else:
        assert status == 1 and SOLVER_ERROR.match(lines[0]), (argv, status, lines[0])


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


def fuzz(name):
    """The settings of fuzz test ``name``: its number of examples, reproducible, no deadline."""
    return settings(max_examples=MAX_EXAMPLES[name], deadline=None, database=None,
                    derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                                           HealthCheck.function_scoped_fixture,
                                           HealthCheck.data_too_large])


@fuzz("set")
@given(st.lists(set_strings, min_size=1, max_size=3))
def test_fuzz_set_strings_on_pressure(overrides):
    argv = ["pressure", SEED000, "--json", *[f"--set={o}" for o in overrides]]
    status, _, err = run_cli(argv)
    check(argv, status, err)


@fuzz("toml_bytes")
@given(st.one_of(
    st.binary(max_size=120),
    st.lists(st.one_of(
        st.builds(lambda k, v: f"{k} = {v}", st.sampled_from(["Fz", "k", "preset", "My", "x"])
                  | words, value_texts),
        st.sampled_from(["[load]", "[snow]", "[ski]", "[ski.table]", "[[load]]", "[", "]"])),
        max_size=8).map(lambda lines: "\n".join(lines).encode("utf-8"))))
def test_fuzz_toml_bytes_as_config(workdir, data):
    path = workdir / "fuzz.toml"
    path.write_bytes(data)
    argv = ["pressure", path, "--json"]
    status, _, err = run_cli(argv)
    check([*argv, data], status, err)


SECTIONS = {"ski": ["preset", "stiffness_scale", "length"],
            "snow": ["preset", "k", "hardness"],
            "load": ["Fz", "My", "Mx", "edge_angle", "plate_length", "binding_xi"],
            "solver": ["tolerance"], "extra": ["key"]}
BASE = {"ski": {"preset": "xt165"}, "snow": {"preset": "hard"},
        "load": {"Fz": "2 kN", "My": "20 N m", "edge_angle": "58 deg"}}


def _mutated(changes):
    cfg = {section: dict(values) for section, values in BASE.items()}
    for (section, key), value in changes:
        if value is None:
            cfg.get(section, {}).pop(key, None)
        else:
            cfg.setdefault(section, {})[key] = value
    return cfg


config_dicts = st.lists(st.tuples(
    st.sampled_from([(s, k) for s, keys in SECTIONS.items() for k in keys]),
    st.none() | python_values), max_size=4).map(_mutated)


@fuzz("dicts")
@given(config_dicts)
def test_fuzz_config_dicts_as_toml(workdir, cfg):
    path = workdir / "dict.toml"
    path.write_text(to_toml_any(cfg), encoding="utf-8")
    argv = ["pressure", path, "--json"]
    status, _, err = run_cli(argv)
    check([*argv, cfg], status, err)


def to_toml_any(cfg):
    """TOML text of a config dict whose values may be nested lists (clihelpers.to_toml)."""
    flat = {s: {k: (toml_value(v), v) for k, v in table.items()} for s, table in cfg.items()}
    try:
        return to_toml(cfg)
    except TypeError:
        return "".join(f"[{s}]\n" + "".join(f"{k} = {text}\n" for k, (text, _) in table.items())
                       for s, table in flat.items())


class ReachedSimulation(Exception):
    pass


@fuzz("turn")
@given(st.lists(st.one_of(
    st.builds(lambda k, v: f"{k}={v}", st.sampled_from(TURN_KEYS), value_texts), set_strings),
    min_size=1, max_size=3))
def test_fuzz_set_strings_on_turn_config(overrides):
    argv = ["turn", SLEDGE, *[f"--set={o}" for o in overrides]]

    def stop(*args, **kwargs):
        raise ReachedSimulation

    original = api.COMMANDS["turn"]
    api.COMMANDS["turn"] = stop
    try:
        status, _, err = run_cli(argv)
    except ReachedSimulation:
        return  # a valid config: the simulation itself is not fuzzed (seconds per input)
    finally:
        api.COMMANDS["turn"] = original
    check(argv, status, err)
