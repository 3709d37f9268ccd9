"""Fixtures of the CLI tests: run ``skisim.cli.main`` in-process, write small TOML configs."""

import pytest
from cli.clihelpers import to_toml

from skisim.cli import main


@pytest.fixture
def write_config(tmp_path):
    def write(cfg: dict, name: str = "case.toml") -> str:
        path = tmp_path / name
        path.write_text(to_toml(cfg))
        return str(path)

    return write


@pytest.fixture
def cli(capsys):
    """Run the CLI in-process: returns (exit status, stdout, stderr)."""

    def run(*argv):
        status = main([str(a) for a in argv])
        out, err = capsys.readouterr()
        return status, out, err

    return run
