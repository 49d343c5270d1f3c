"""Paths of the build products the tests use (built by `make test` before pytest runs)."""
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build"


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def fmu_path():
    path = BUILD / "HRP4CStabilizer.fmu"
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: run `make fmu` (make test builds it)")
    return path


@pytest.fixture(scope="session")
def controller_lib_path():
    path = BUILD / "libhrp4c_controller.so"
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: run `make controller-lib` (make test builds it)")
    return path
