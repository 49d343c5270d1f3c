"""The packed FMU as a tool sees it: fmpy validate and info, the archive, the exported symbols,
the model description's promises."""
import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy.util import fmu_info

FMPY = [sys.executable, "-m", "fmpy.cli"]
ROOT = Path(__file__).resolve().parents[2]

FMI2_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger
fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus
""".split()


def test_fmpy_validate_reports_no_problem(fmu_file):
    result = subprocess.run(FMPY + ["validate", str(fmu_file)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "No problems found." in result.stdout


def test_fmpy_info_lists_every_input_and_output_with_unit_and_description(fmu_file,
                                                                           model_description):
    result = subprocess.run(FMPY + ["info", str(fmu_file)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert any("Co-Simulation" in line for line in lines)
    for v in model_description.modelVariables:
        if v.causality not in ("input", "output"):
            continue
        shown = v.name if len(v.name) <= 18 else "..." + v.name[-15:]
        matching = [line for line in lines
                    if line.strip().startswith(shown + " ") and v.description in line]
        assert matching, f"{v.name} is not listed with its description"
        if v.type == "Real":
            assert any(f" {v.unit} " in line for line in matching), f"{v.name}: no unit {v.unit}"


def test_every_variable_has_a_description_and_reals_have_defined_units(fmu_file,
                                                                       model_description):
    text = fmu_info(str(fmu_file), causalities=["parameter", "calculatedParameter", "input",
                                                "output"])
    defined = {u.name for u in model_description.unitDefinitions}
    for v in model_description.modelVariables:
        assert v.description, v.name
        if v.type == "Real":
            assert v.unit in defined, v.name
        assert v.description in text, v.name
    for unit in model_description.unitDefinitions:
        assert unit.baseUnit is not None, unit.name


def test_capabilities_and_structure(model_description):
    md = model_description
    cs = md.coSimulation
    assert md.fmiVersion == "2.0"
    assert cs.modelIdentifier == "HRP4CStabilizer"
    assert md.variableNamingConvention == "structured"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    assert not cs.providesDirectionalDerivative
    assert md.modelExchange is None
    assert float(md.defaultExperiment.startTime) == 0.0
    assert float(md.defaultExperiment.stepSize) == 0.005
    assert re.fullmatch(r"\{[0-9a-f]{8}(-[0-9a-f]{4}){3}-[0-9a-f]{12}\}", md.guid)
    categories = {c.name for c in md.logCategories}
    assert {"logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal",
            "logCalls", "logController"} <= categories
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert {u.variable.name for u in md.outputs} == {v.name for v in outputs}
    assert all(u.dependencies == [] for u in md.outputs)  # no direct feedthrough


def test_archive_is_complete_and_deterministic(fmu_file, model_description):
    with zipfile.ZipFile(fmu_file) as zf:
        names = zf.namelist()
        infos = zf.infolist()
        assert names[0] == "modelDescription.xml"
        assert "binaries/linux64/HRP4CStabilizer.so" in names
        assert "documentation/index.html" in names
        assert all(i.date_time == (1980, 1, 1, 0, 0, 0) for i in infos)
        sources = [n[len("sources/"):] for n in names if n.startswith("sources/")]
        assert not any(n.endswith(".py") for n in sources)
        assert all(n.endswith((".c", ".h")) for n in sources)
        assert "fmi2Functions.c" in sources and "fmu_variables.h" in sources
        listed = model_description.buildConfigurations[0].sourceFileSets[0].sourceFiles
        assert sorted(listed) == sorted(n for n in sources if n.endswith(".c"))
        doc = zf.read("documentation/index.html").decode()
    for v in model_description.modelVariables:
        assert f"<code>{v.name}</code>" in doc


@pytest.mark.skipif(bool(os.environ.get("HRP4C_FMU")), reason="packs build/fmu")
def test_packaging_twice_gives_the_same_bytes(tmp_path, fmu_file):
    import shutil
    fmu_dir = tmp_path / "fmu"          # a copy: the test leaves build/ alone
    shutil.copytree(ROOT / "build" / "fmu", fmu_dir, ignore=shutil.ignore_patterns("sources"))
    cmd = [sys.executable, str(ROOT / "fmu_src" / "package_fmu.py"), "--fmu-dir", str(fmu_dir),
           "--sources", str(ROOT / "fmu_src"), str(ROOT / "build" / "generated")]
    for name in ("a.fmu", "b.fmu"):
        subprocess.run(cmd + ["--out", str(tmp_path / name)], check=True, capture_output=True)
    assert (tmp_path / "a.fmu").read_bytes() == (tmp_path / "b.fmu").read_bytes()
    assert (tmp_path / "a.fmu").read_bytes() == Path(fmu_file).read_bytes()


def test_packaging_fails_clearly_when_the_binary_is_missing(tmp_path):
    fmu_dir = tmp_path / "fmu"
    (fmu_dir / "documentation").mkdir(parents=True)
    (fmu_dir / "documentation" / "index.html").write_text("doc")
    (fmu_dir / "modelDescription.xml").write_text(
        '<fmiModelDescription fmiVersion="2.0" guid="{x}" modelName="m">'
        '<CoSimulation modelIdentifier="HRP4CStabilizer"><SourceFiles/></CoSimulation>'
        '</fmiModelDescription>')
    src = tmp_path / "src"
    src.mkdir()
    (src / "a.c").write_text("int a;\n")
    result = subprocess.run([sys.executable, str(ROOT / "fmu_src" / "package_fmu.py"),
                             "--fmu-dir", str(fmu_dir), "--sources", str(src),
                             "--out", str(tmp_path / "x.fmu")], capture_output=True, text=True)
    assert result.returncode != 0
    assert "HRP4CStabilizer.so" in result.stderr and "make fmu" in result.stderr
    assert not (tmp_path / "x.fmu").exists()


def test_the_library_exports_exactly_the_fmi2_functions(fmu):
    result = subprocess.run(["nm", "-D", "--defined-only", str(fmu.library_path)],
                            capture_output=True, text=True, check=True)
    symbols = {line.split()[-1] for line in result.stdout.splitlines() if line.strip()}
    foreign = {s for s in symbols if not s.startswith("fmi2")}
    assert not foreign, f"non-FMI symbols exported: {sorted(foreign)}"
    assert set(FMI2_FUNCTIONS) <= symbols, sorted(set(FMI2_FUNCTIONS) - symbols)


def test_version_and_types_platform(fmu):
    assert fmu.library.f["fmi2GetVersion"]() == b"2.0"
    assert fmu.library.f["fmi2GetTypesPlatform"]() == b"default"


def test_the_documentation_loop_runs(fmu_file):
    """The low-level FMU2Slave sketch of documentation/index.html, run as written."""
    import html
    with zipfile.ZipFile(fmu_file) as zf:
        doc = zf.read("documentation/index.html").decode()
    sketches = [html.unescape(c) for c in re.findall(r"<pre>(from fmpy.*?)</pre>", doc, re.S)]
    assert len(sketches) == 1
    code = sketches[0].replace('"HRP4CStabilizer.fmu"', repr(str(fmu_file)))
    namespace = {}
    exec(compile(code, "index.html", "exec"), namespace)
    assert len(namespace["q_ref"]) == 3
