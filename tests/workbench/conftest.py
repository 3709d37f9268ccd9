"""Fixtures of the workbench tests: the in-process CLI runner and the TOML writer of tests/cli."""

from cli.conftest import cli, write_config  # noqa: F401
