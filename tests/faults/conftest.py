"""Fixtures of the fault suite: ``cli`` runs skisim.cli.main in-process (tests/cli's fixture)."""

from cli.conftest import cli  # noqa: F401  (re-exported fixture)
