"""Fixtures of the pattern tests: the model and one generated pattern per scenario (session)."""
import pytest

from robot_model import load_model
from walking_pattern.footsteps import SCENARIOS
from walking_pattern.generator import generate


@pytest.fixture(scope="session")
def model():
    return load_model()


@pytest.fixture(scope="session")
def patterns(model):
    """Every scenario with its defaults (default z_c, lift, ZMP at the sole centre)."""
    return {name: generate(name, model=model) for name in SCENARIOS}


@pytest.fixture(params=SCENARIOS)
def scenario(request):
    return request.param
