"""Fixtures of the plant tests."""
import pytest

from pybullet_host.plant import Plant


@pytest.fixture
def plant():
    pl = Plant()
    yield pl
    pl.close()
