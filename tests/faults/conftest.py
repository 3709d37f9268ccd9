"""Fixtures of the fault suite: ``cli`` runs skisim.cli.main in-process (tests/cli's fixture);
``clean_study`` is the example statics study run once, the reference of the fault tests."""

import pytest
from cli.conftest import cli  # noqa: F401  (re-exported fixture)

from skisim.cli import main


@pytest.fixture(scope="session")
def clean_study(tmp_path_factory):
    from faults.faulthelpers import SMALL_STUDY

    out = tmp_path_factory.mktemp("clean") / "study"
    assert main(["study", str(SMALL_STUDY), "--out", str(out), "--workers", "0",
                 "--no-progress"]) == 0
    return out
