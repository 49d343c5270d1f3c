"""Smoke test of `make bench`'s C harnesses (bench/): they build with the FMU's flags; the
replay program, driving the FMU binary through dlopen/FMI, gets bit for bit the outputs fmpy
gets for the same inputs, makes no heap call in the doStep loop, and writes finite, positive
timings; the generated timed copy of the tick computes what controller_tick computes.
No timing is asserted: timings are figures, printed by `make bench`, never a test."""
import os
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench import cbuild, cprograms, instrument_tick, record  # noqa: E402

ROWS = 300      # the synthetic recording: tick 0 + 299 doSteps
TICKS = 400     # more than one pass: the reset and re-initialisation between passes run too
WARMUP = 50
PARAMS = {"enable.lipm": True}


def synthetic_inputs(fmu_path: Path, path: Path):
    """Standing on both feet from the FMU's start values, the sensors wobbling a little: every
    block of the tick runs (contact confirmed, ZMP measurable), no closed loop needed. Writes
    the inputs file; returns the names and the input arrays."""
    from fmpy import read_model_description
    md = read_model_description(str(fmu_path))
    var = md.modelVariables
    names = {c: [v.name for v in var if v.causality == c[0] and v.type == c[1]]
             for c in (("input", "Real"), ("input", "Boolean"), ("output", "Real"),
                       ("output", "Integer"), ("output", "Boolean"))}
    start = {v.name: float(v.start) for v in var if v.causality == "input" and v.type == "Real"}
    k = np.arange(ROWS)
    real = np.array([[start[n] for n in names["input", "Real"]]] * ROWS, dtype=float)
    for j, n in enumerate(names["input", "Real"]):
        if n in ("sensor.ft.R.fz", "sensor.ft.L.fz"):
            real[:, j] = 210.0 + 20.0 * np.sin(0.05 * k + (n[10] == "L"))
        elif n.startswith("sensor.q.") or n.startswith("sensor.imu.gyro."):
            real[:, j] += 0.01 * np.sin(0.07 * k + j)
        elif n in ("sensor.ft.R.my", "sensor.ft.L.my"):
            real[:, j] = 2.0 * np.sin(0.03 * k)
    booleans = np.ones((ROWS, len(names["input", "Boolean"])), dtype=np.int32)
    record.write_inputs(path, md, names, real, booleans, PARAMS, 0.005)
    return names, real, booleans


def fmpy_recording(fmu_path: Path, path: Path, names, real, booleans) -> record.Recording:
    """The same inputs through fmpy, as pybullet_host's master drives the FMU."""
    from pybullet_host.stabilizer_fmu import StabilizerFMU
    fmu = StabilizerFMU(fmu_path, instance_name="bench_smoke")
    try:
        assert fmu.real_inputs == names["input", "Real"]
        assert fmu.real_outputs == names["output", "Real"]
        fmu.instantiate(start_time=0.0, parameters=PARAMS)
        fmu.set_inputs(real[0], booleans[0])
        fmu.initialize()
        copy = lambda o: tuple(np.array(x, copy=True) for x in o)   # outputs() reuses its buffers
        outs = [copy(fmu.outputs())]
        for k in range(ROWS - 1):
            fmu.set_inputs(real[k + 1], booleans[k + 1])
            fmu.step(k * 0.005, 0.005)
            outs.append(copy(fmu.outputs()))
        fmu.terminate()
    finally:
        fmu.close()
    y = np.array([np.array(o[0], dtype=float) for o in outs])
    yi = np.array([np.array(o[1], dtype=np.int64) for o in outs])
    yb = np.array([np.array(o[2], dtype=np.int64) for o in outs])
    return record.Recording(path, ROWS, 0.005, names["input", "Real"], names["input", "Boolean"],
                            names["output", "Real"], names["output", "Integer"],
                            names["output", "Boolean"], real, booleans, y, yi, yb, PARAMS, {},
                            {}, 0.0)


@pytest.fixture(scope="module")
def harness(fmu_path, tmp_path_factory):
    if shutil.which(os.environ.get("CC") or "gcc") is None:
        pytest.skip("needs a C compiler")
    tmp = tmp_path_factory.mktemp("bench")
    programs = cbuild.build(tmp / "bin")
    inputs = tmp / "inputs.bin"
    names, real, booleans = synthetic_inputs(fmu_path, inputs)
    rec = fmpy_recording(fmu_path, inputs, names, real, booleans)
    so_path = cprograms.extract_binary(fmu_path, tmp / "fmu")
    return programs, inputs, so_path, rec, tmp


def test_fmu_replay_matches_fmpy_and_makes_no_heap_call(harness):
    programs, inputs, so_path, rec, tmp = harness
    r = cprograms.fmu_replay(programs, so_path, inputs, rec, TICKS - WARMUP, WARMUP, tmp, -1)
    m = r["meta"]
    assert m["ticks"] == TICKS and m["passes"] == 2
    assert m["status"]["failures"] == 0 and m["status"]["reinit_failures"] == 0
    assert r["fidelity"]["rows_compared"] == ROWS
    assert r["fidelity"]["bitwise_identical"], r["fidelity"]
    mc = m["malloc"]
    assert mc["counting"], "the LD_PRELOAD counter was not found by the harness"
    assert mc["calibration_instantiate"] > 0, "the counter does not see the FMU's allocations"
    assert mc["loop_total"] == 0, f"{mc['loop']} heap calls in the doStep loop"
    assert mc["reinit_total"] == 0, "heap calls in fmi2Reset / re-initialisation"
    for call in cprograms.CALLS:
        d = r["per_call_ns"][call]
        assert d["n"] == TICKS - WARMUP
        assert all(np.isfinite(d[k]) for k in ("median", "p99", "max", "mean"))
    assert r["per_call_ns"]["fmi2DoStep"]["median"] > 0


def test_the_fidelity_check_sees_a_difference(harness):
    """The replay check must be able to fail: one changed output is reported."""
    programs, inputs, so_path, rec, tmp = harness
    j = rec.real_outputs.index(next(n for n in rec.real_outputs if n.startswith("cmd.q.")))
    rec.out_real[5, j] += 1e-9
    try:
        fid = cprograms.replay_fidelity(tmp / "fmu_replay_outputs.bin", rec, ROWS)
    finally:
        rec.out_real[5, j] -= 1e-9
    assert not fid["bitwise_identical"] and fid["max_abs_diff_cmd_q"] > 0


def test_block_timing_copy_matches_the_controller(harness):
    programs, inputs, _, _, tmp = harness
    r = cprograms.block_timing(programs, inputs, TICKS - WARMUP, WARMUP, tmp, -1)
    m = r["meta"]
    assert m["ticks"] == TICKS
    assert m["copy_matches"], f"the timed copy differs from controller_tick from row {m['first_mismatch_row']}"
    assert m["marks_per_tick"] == len(m["columns"]), "a block boundary was not reached"
    for g, d in r["groups_ns"].items():
        assert np.isfinite(d["median"]) and d["max"] > 0, g
    assert r["controller_tick_ns"]["median"] > 0


def test_the_instrumented_tick_times_each_block_of_the_requirement():
    _, blocks = instrument_tick.instrument(instrument_tick.CONTROLLER_C.read_text())
    kinds = [k for _, k in blocks]
    assert kinds.count("fk_com") == 1          # pattern and measured robot, one call
    assert kinds.count("ik") == 1 and kinds.count("estimator") == 1
    assert kinds.count("layers") >= 5
