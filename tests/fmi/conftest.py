"""Fixtures of the FMI conformance tests: the packed FMU extracted once per session.

HRP4C_FMU=/path/to/other.fmu runs these tests against another build of the FMU (e.g. one
compiled on another machine from the FMU's sources/)."""
import os
import sys
from pathlib import Path

import pytest
from fmpy import extract, read_model_description

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fmu_harness import Fmu  # noqa: E402


@pytest.fixture(scope="session")
def fmu_file(request):
    override = os.environ.get("HRP4C_FMU")
    if override:
        return Path(override)
    return request.getfixturevalue("fmu_path")


@pytest.fixture(scope="session")
def fmu_dir(fmu_file, tmp_path_factory):
    return Path(extract(str(fmu_file), unzipdir=str(tmp_path_factory.mktemp("fmu"))))


@pytest.fixture(scope="session")
def model_description(fmu_file):
    return read_model_description(str(fmu_file), validate=False)


@pytest.fixture(scope="session")
def fmu(fmu_dir, model_description):
    return Fmu(fmu_dir, model_description)


@pytest.fixture
def instances(fmu):
    """A factory of instances that are all freed at the end of the test."""
    created = []

    def make(name, **kw):
        inst = fmu.instance(name, **kw)
        created.append(inst)
        return inst

    yield make
    for inst in created:
        inst.free()
