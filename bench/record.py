"""Record the FMU inputs of the paper's walk in the closed loop and write them for the C
programs (format: bench/bench_inputs.h).

One closed-loop run of pybullet_host.master (scenario "walk" of the paper's pattern, stabilizer
on, a few steps: the plant costs more than real time) gives both the realistic inputs and the
co-simulation throughput figures of group 3. The run records no ground truth: the FMU never
sees it, and the bench measures the co-simulation, not the simulator's diagnostics. If the
robot falls, the run stops there and the ticks up to the fall are used (the C programs cycle
them); the report says how many ticks were recorded and why it ended."""
from __future__ import annotations

import struct
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MAGIC = b"HRP4CIN1"


@dataclass
class Recording:
    path: Path
    rows: int                  # row 0: initialisation, rows 1..: one doStep each
    dt: float
    real_inputs: list[str]
    boolean_inputs: list[str]
    real_outputs: list[str]
    integer_outputs: list[str]
    boolean_outputs: list[str]
    real_in: np.ndarray        # (rows, n_real_in)
    bool_in: np.ndarray        # (rows, n_bool_in)
    out_real: np.ndarray       # recorded outputs of the run, (rows, n_out_real)
    out_int: np.ndarray
    out_bool: np.ndarray
    parameters: dict           # name -> value, as the run set them
    summary: dict              # the run's summary (pybullet_host.master.summarize)
    settings: dict
    wall_s: float
    pattern: object = None     # the walking pattern of the run


def _vr_types(model_description):
    return {v.name: (v.valueReference, v.type) for v in model_description.modelVariables}


def closed_loop_walk(fmu_path: Path, steps: int, record_truth: bool = False):
    """The paper's walk through pybullet_host.master.run; returns (settings, RunResult, wall)."""
    from pybullet_host.master import RunSettings, run
    settings = RunSettings(scenario="walk", steps=steps, stabilizer=True, progress=False,
                           record_truth=record_truth)
    t0 = time.perf_counter()
    result = run(settings, fmu_path)
    return settings, result, time.perf_counter() - t0


def record_walk(fmu_path: Path, out_path: Path, steps: int) -> Recording:
    from fmpy import read_model_description
    from pybullet_host.master import fmu_parameters

    settings, result, wall = closed_loop_walk(fmu_path, steps)
    md = read_model_description(str(fmu_path))
    variables = md.modelVariables
    names = {c: [v.name for v in variables if v.causality == c[0] and v.type == c[1]]
             for c in (("input", "Real"), ("input", "Boolean"), ("output", "Real"),
                       ("output", "Integer"), ("output", "Boolean"))}
    trace = result.trace
    cols = lambda ns: trace.column_index(ns)
    data = trace.data
    real_in = np.ascontiguousarray(data[:, cols(names["input", "Real"])], dtype=np.float64)
    bool_in = np.ascontiguousarray(data[:, cols(names["input", "Boolean"])]).astype(np.int32)
    out_real = data[:, cols(names["output", "Real"])]
    out_int = data[:, cols(names["output", "Integer"])].astype(np.int64)
    out_bool = data[:, cols(names["output", "Boolean"])].astype(np.int64)
    params = fmu_parameters(settings, result.pattern)
    write_inputs(out_path, md, names, real_in, bool_in, params, float(result.pattern.dt))
    return Recording(out_path, len(data), float(result.pattern.dt), names["input", "Real"],
                     names["input", "Boolean"], names["output", "Real"],
                     names["output", "Integer"], names["output", "Boolean"], real_in, bool_in,
                     out_real, out_int, out_bool, params, result.summary,
                     {"scenario": settings.scenario, "steps": steps,
                      "stabilizer": settings.stabilizer}, wall, result.pattern)


def write_inputs(path: Path, md, names, real_in, bool_in, params, dt, start_time=0.0) -> None:
    vt = _vr_types(md)
    par = {"Real": [], "Integer": [], "Boolean": []}
    for name, value in params.items():
        vr, typ = vt[name]
        par[typ].append((vr, value))
    vr = lambda ns: np.array([vt[n][0] for n in ns], dtype=np.uint32)
    guid = md.guid.encode()
    if len(guid) >= 64:
        raise ValueError("GUID longer than 63 bytes")
    rows = len(real_in)
    header = struct.pack("<8s10I2d64s", MAGIC, rows, real_in.shape[1], bool_in.shape[1],
                         len(par["Real"]), len(par["Integer"]), len(par["Boolean"]),
                         len(names["output", "Real"]), len(names["output", "Integer"]),
                         len(names["output", "Boolean"]), 0, dt, start_time, guid)
    parts = [header, vr(names["input", "Real"]).tobytes(), vr(names["input", "Boolean"]).tobytes(),
             np.array([v for v, _ in par["Real"]], np.uint32).tobytes(),
             np.array([x for _, x in par["Real"]], np.float64).tobytes(),
             np.array([v for v, _ in par["Integer"]], np.uint32).tobytes(),
             np.array([x for _, x in par["Integer"]], np.int32).tobytes(),
             np.array([v for v, _ in par["Boolean"]], np.uint32).tobytes(),
             np.array([int(bool(x)) for _, x in par["Boolean"]], np.int32).tobytes(),
             vr(names["output", "Real"]).tobytes(), vr(names["output", "Integer"]).tobytes(),
             vr(names["output", "Boolean"]).tobytes(),
             np.ascontiguousarray(real_in, np.float64).tobytes(),
             np.ascontiguousarray(bool_in, np.int32).tobytes()]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_bytes(b"".join(parts))
