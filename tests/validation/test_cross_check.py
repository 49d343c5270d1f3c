"""FMI Cross-Check artefacts of a short closed-loop walk, replayed without PyBullet.

One closed-loop run (2 steps of the paper's walk) is recorded; from its trace
validation/cross_check.py writes _in.csv, _ref.csv and _ref.opt in the cross-check layout.
The tests replay _in.csv through the `fmpy simulate` command line (a separate process that
imports no PyBullet) and check the result against _ref.csv with fmpy's validate_result and
bit for bit against the closed loop; and they run the independent NumPy reference controller
over the same recorded inputs."""
import csv

import numpy as np
import pytest

from pybullet_host.trace import read_trace
from validation import cross_check as xc
from validation.campaign import Job, command_line, stabilizer_settings
from pybullet_host.master import run


@pytest.fixture(scope="module")
def artefacts(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("cross_check")
    job = Job("walk2", stabilizer_settings(True, scenario="walk", steps=2), keep_trace=True)
    result = run(job.settings, fmu_path, out_dir=out / "runs", name=job.name)
    assert not result.summary["fell"], result.summary["fall_reason"]
    art = xc.write_artefacts(result.trace_path, fmu_path, out / "xc",
                             command=command_line(job.settings, job.name))
    return art, read_trace(art.trace)


def test_layout_is_the_cross_check_one(artefacts):
    art, _ = artefacts
    for f in (art.fmu, art.in_csv, art.ref_csv, art.ref_opt, art.readme):
        assert f.is_file(), f
        assert f.parent == art.model_dir
    rel = art.model_dir.relative_to(art.root).parts
    assert rel[:4] == ("fmus", "2.0", "cs", "linux64") and rel[-1] == xc.MODEL
    from fmpy.util import read_ref_opt_file
    opts = read_ref_opt_file(str(art.ref_opt))
    assert opts["StepSize"] == art.step_size == 0.005
    assert opts["StartTime"] == 0.0 and opts["StopTime"] == pytest.approx(art.n_steps * 0.005)
    n_fmus, _, problems = xc.layout_problems(art)
    assert n_fmus == 1
    # The one rule the artefacts break on purpose: a walk at 200 Hz with 42 encoders and both
    # F/T sensors does not fit the cross-check's 1 MB for _in.csv (it is reported, not hidden).
    assert all("larger than 1 MB" in p for p in problems), problems


def test_in_csv_holds_every_input(artefacts, fmu_path):
    art, _ = artefacts
    var = xc.Variables.of(fmu_path)
    with open(art.in_csv) as f:
        header = [c.strip('"') for c in next(csv.reader(f))]
    assert header[0] == "time"
    assert set(var.inputs) <= set(header[1:])


def test_fmpy_simulate_replay_matches_ref_csv(artefacts, fmu_path, tmp_path):
    """`fmpy simulate --input-file _in.csv`, no plant: fmpy's validate_result against _ref.csv
    finds no sample outside its band, and every output equals the closed loop's bit for bit
    (the same C on the same inputs in the same order)."""
    art, trace = artefacts
    result = xc.replay_cli(art, tmp_path / "out.csv")
    reference = xc.read_table(art.ref_csv)
    from fmpy.util import validate_result
    assert validate_result(result=_structured(result), reference=reference.copy()) == 0.0
    var = xc.Variables.of(fmu_path)
    exact = xc.compare_exact(result, trace, var.outputs, art.step_size)
    assert exact["time_exact"]
    assert exact["differing_samples"] == 0, exact["first_row"]


def test_replay_detects_a_changed_input(artefacts, fmu_path):
    """Control: the same replay with one encoder offset by 0.02 rad from mid-walk must differ
    from _ref.csv (else the checks above could not fail)."""
    art, trace = artefacts
    signals = xc.read_table(art.in_csv)
    k = len(signals) // 2
    signals["sensor.q.R_KNEE_P"][k:] += 0.02
    result = xc.replay(art, signals=signals)
    var = xc.Variables.of(fmu_path)
    exact = xc.compare_exact(result, trace, var.outputs, art.step_size)
    assert exact["differing_samples"] > 0
    assert exact["first_row"] >= k - 2


def test_numpy_reference_matches_the_fmu_over_the_recorded_inputs(artefacts, fmu_path):
    art, trace = artefacts
    var = xc.Variables.of(fmu_path)
    ref = xc.reference_check(trace, art.parameters, var, art.step_size)
    assert ref["ticks"] == len(trace["time"]) == art.n_steps + 1
    assert not ref["nonfinite"]
    assert ref["mismatches"] == 0
    assert ref["max"] <= xc.REFERENCE_TOL, (ref["worst"], ref["worst_tick"])


def _structured(result: dict):
    """fmpy's result layout (a structured array) from the columns of `fmpy simulate`'s file."""
    names = list(result)
    arr = np.zeros(len(result["time"]), dtype=[(n, np.float64) for n in names])
    for n in names:
        arr[n] = result[n]
    return arr
