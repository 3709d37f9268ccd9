"""Shared fixtures."""

import pytest
from skifactories import sidecut_ski


@pytest.fixture
def carving_ski():
    return sidecut_ski()
