"""The FMU compiled from its own sources/ by fmpy (CMake) behaves like the shipped binary."""
import os
import shutil
import sys
import zipfile
from pathlib import Path

from fmpy.build import build_platform_binary

from fmu_harness import Fmu, initialize, run, standing_inputs


def test_binary_rebuilt_from_sources_gives_the_same_outputs(fmu_file, fmu, tmp_path,
                                                           model_description, monkeypatch):
    # fmpy runs `cmake` from PATH; fmpy depends on the PyPI cmake, installed next to this
    # Python, so a machine without a system cmake runs this test too.
    monkeypatch.setenv("PATH", str(Path(sys.executable).parent) + os.pathsep + os.environ["PATH"])
    assert shutil.which("cmake"), "cmake (a dependency of fmpy) is not installed in the venv"
    unzipdir = tmp_path / "source_fmu"
    with zipfile.ZipFile(fmu_file) as zf:
        zf.extractall(unzipdir)
    shutil.rmtree(unzipdir / "binaries")
    (tmp_path / "cmake").mkdir()
    build_platform_binary(unzipdir, build_dir=tmp_path / "cmake")
    rebuilt = Fmu(unzipdir, model_description)
    assert rebuilt.library_path.is_file()
    assert rebuilt.library_path != fmu.library_path

    outputs = []
    for which, name in ((fmu, "shipped"), (rebuilt, "rebuilt")):
        inst = which.instance(name)
        try:
            initialize(inst, standing_inputs(fmu.joints))
            first = inst.outputs()
            steps, _ = run(inst, which, 60, inputs=lambda k: standing_inputs(fmu.joints, k, 3.0))
            outputs.append([first] + steps)
        finally:
            inst.free()
    assert outputs[0] == outputs[1]
