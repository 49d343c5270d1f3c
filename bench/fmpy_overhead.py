"""Group 4b: what fmpy adds to each FMI call of the 5 ms loop, against the FMU's own compute.

One FMU instance replays the recorded walk; tick i drives its six calls (SetReal, SetBoolean,
DoStep, GetReal, GetInteger, GetBoolean) through one of four paths, interleaved (i mod 4) so
that the machine's noise falls on all paths alike:

  high_level   fmpy's FMU2Slave.setReal(vrs, values) & co: Python lists in and out, ctypes
               arrays built on every call
  prealloc     fmpy's FMU2Slave.fmi2SetReal(component, vrs, n, values) with preallocated ctypes
               buffers, as pybullet_host/stabilizer_fmu.py calls it (fmpy's _call wrapper and
               status check included)
  ctypes       the bare ctypes function of the shared library with the same buffers (the cost
               of a ctypes call alone)
  master       StabilizerFMU.set_inputs / step / outputs, the calls of the master's loop
               (fmu_set = NumPy copy + SetReal + SetBoolean, fmu_get = the three gets)

The C harness (fmu_replay) measured the calls themselves without any Python. Because it runs
at another moment of a noisy machine, the fixed cost of each path is also measured here, in the
same interleaved loop, on a call that does no work: fmi2GetBoolean with nvr = 0 (the FMU checks
its arguments and returns), once per tick through each of the three paths."""
from __future__ import annotations

import ctypes as C
import os
import time

import numpy as np

from .stats import describe

PATHS = ("high_level", "prealloc", "ctypes", "master")
CALLS = ("fmi2SetReal", "fmi2SetBoolean", "fmi2DoStep", "fmi2GetReal", "fmi2GetInteger",
         "fmi2GetBoolean")


def timer_cost_ns(n: int = 20000) -> float:
    perf = time.perf_counter_ns
    d = np.empty(n)
    for i in range(n):
        a = perf()
        d[i] = perf() - a
    return float(np.median(d))


def run(fmu_path, rec, ticks_per_path: int = 2000, cpu: int = -1) -> dict:
    from pybullet_host.stabilizer_fmu import StabilizerFMU, VariableGroup

    old_affinity = None
    if cpu >= 0 and hasattr(os, "sched_setaffinity"):
        old_affinity = os.sched_getaffinity(0)
        os.sched_setaffinity(0, {cpu})
    fmu = StabilizerFMU(fmu_path, instance_name="bench_fmpy")
    try:
        return _run(fmu, rec, ticks_per_path, VariableGroup)
    finally:
        fmu.terminate()
        fmu.close()
        if old_affinity is not None:
            os.sched_setaffinity(0, old_affinity)


def _run(fmu, rec, ticks_per_path, VariableGroup):
    if fmu.real_inputs != rec.real_inputs or fmu.boolean_inputs != rec.boolean_inputs:
        raise ValueError("the FMU's inputs are not those of the recording")
    fmu.instantiate(start_time=0.0, parameters=rec.parameters)
    fmu.set_inputs(rec.real_in[0], rec.bool_in[0])
    fmu.initialize()
    slave = fmu.slave
    comp = slave.component
    vr_of = {n: v.valueReference for n, v in fmu.variables.items()}

    # high-level: plain Python lists, prepared before (the caller's own conversion not timed)
    vr_in = [vr_of[n] for n in rec.real_inputs]
    vr_bin = [vr_of[n] for n in rec.boolean_inputs]
    vr_out = [vr_of[n] for n in rec.real_outputs]
    vr_iout = [vr_of[n] for n in rec.integer_outputs]
    vr_bout = [vr_of[n] for n in rec.boolean_outputs]
    rows_list = rec.real_in.tolist()
    brows_list = [[bool(x) for x in r] for r in rec.bool_in]
    # preallocated buffers (as stabilizer_fmu.py)
    g_in = VariableGroup.of(rec.real_inputs, vr_of, C.c_double)
    g_bin = VariableGroup.of(rec.boolean_inputs, vr_of, C.c_int)
    g_out = VariableGroup.of(rec.real_outputs, vr_of, C.c_double)
    g_iout = VariableGroup.of(rec.integer_outputs, vr_of, C.c_int)
    g_bout = VariableGroup.of(rec.boolean_outputs, vr_of, C.c_int)
    n_in, n_bin, n_out, n_iout, n_bout = (len(g.names) for g in (g_in, g_bin, g_out, g_iout, g_bout))
    # bare ctypes prototypes of the same library functions
    vrp = C.POINTER(C.c_uint)
    proto_set_r = C.CFUNCTYPE(C.c_int, C.c_void_p, vrp, C.c_size_t, C.POINTER(C.c_double))
    proto_set_i = C.CFUNCTYPE(C.c_int, C.c_void_p, vrp, C.c_size_t, C.POINTER(C.c_int))
    proto_step = C.CFUNCTYPE(C.c_int, C.c_void_p, C.c_double, C.c_double, C.c_int)
    c_set_r = proto_set_r(("fmi2SetReal", slave.dll))
    c_set_b = proto_set_i(("fmi2SetBoolean", slave.dll))
    c_step = proto_step(("fmi2DoStep", slave.dll))
    c_get_r = proto_set_r(("fmi2GetReal", slave.dll))
    c_get_i = proto_set_i(("fmi2GetInteger", slave.dll))
    c_get_b = proto_set_i(("fmi2GetBoolean", slave.dll))
    raw = C.c_void_p(comp.value if hasattr(comp, "value") else comp)

    per_pass = len(rec.real_in) - 1
    dt = rec.dt
    perf = time.perf_counter_ns
    n_total = ticks_per_path * len(PATHS)
    samples = {p: np.zeros((ticks_per_path, len(CALLS))) for p in PATHS if p != "master"}
    null = np.zeros((n_total, 3))   # high_level, prealloc, ctypes: a call that does no work
    empty_vr = (C.c_uint * 1)()
    empty_val = (C.c_int * 1)()
    master = np.zeros((ticks_per_path, 3))   # fmu_set, fmu_step, fmu_get
    count = dict.fromkeys(PATHS, 0)
    k = 0
    resets = 0
    for i in range(n_total):
        if k == per_pass:   # end of the recording: reset and a new tick 0, untimed
            slave.reset()
            slave.setupExperiment(startTime=0.0)
            slave.enterInitializationMode()
            fmu.set_parameters(rec.parameters)
            fmu.set_inputs(rec.real_in[0], rec.bool_in[0])
            fmu.initialize()
            k = 0
            resets += 1
        row = k + 1
        t = k * dt
        path = PATHS[i % len(PATHS)]
        j = count[path]
        s = samples[path][j] if path != "master" else None
        if path == "high_level":
            r, b = rows_list[row], brows_list[row]
            t0 = perf(); slave.setReal(vr_in, r)
            t1 = perf(); slave.setBoolean(vr_bin, b)
            t2 = perf(); slave.doStep(t, dt)
            t3 = perf(); slave.getReal(vr_out)
            t4 = perf(); slave.getInteger(vr_iout)
            t5 = perf(); slave.getBoolean(vr_bout)
            t6 = perf()
        elif path == "prealloc":
            g_in.array[:] = rec.real_in[row]
            g_bin.array[:] = rec.bool_in[row]
            t0 = perf(); slave.fmi2SetReal(comp, g_in.vrs, n_in, g_in.values)
            t1 = perf(); slave.fmi2SetBoolean(comp, g_bin.vrs, n_bin, g_bin.values)
            t2 = perf(); slave.fmi2DoStep(comp, t, dt, 1)
            t3 = perf(); slave.fmi2GetReal(comp, g_out.vrs, n_out, g_out.values)
            t4 = perf(); slave.fmi2GetInteger(comp, g_iout.vrs, n_iout, g_iout.values)
            t5 = perf(); slave.fmi2GetBoolean(comp, g_bout.vrs, n_bout, g_bout.values)
            t6 = perf()
        elif path == "ctypes":
            g_in.array[:] = rec.real_in[row]
            g_bin.array[:] = rec.bool_in[row]
            t0 = perf(); st = c_set_r(raw, g_in.vrs, n_in, g_in.values)
            t1 = perf(); st |= c_set_b(raw, g_bin.vrs, n_bin, g_bin.values)
            t2 = perf(); st |= c_step(raw, t, dt, 1)
            t3 = perf(); st |= c_get_r(raw, g_out.vrs, n_out, g_out.values)
            t4 = perf(); st |= c_get_i(raw, g_iout.vrs, n_iout, g_iout.values)
            t5 = perf(); st |= c_get_b(raw, g_bout.vrs, n_bout, g_bout.values)
            t6 = perf()
            if st > 1:
                raise RuntimeError(f"an FMI call returned status {st}")
        else:
            u, bl = rec.real_in[row], rec.bool_in[row]
            t0 = perf(); fmu.set_inputs(u, bl)
            t1 = perf(); fmu.step(t, dt)
            t2 = perf(); fmu.outputs()
            t3 = perf()
            master[j] = (t1 - t0, t2 - t1, t3 - t2)
        if s is not None:
            s[:] = (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5)
        a = perf(); slave.getBoolean([])
        b = perf(); slave.fmi2GetBoolean(comp, empty_vr, 0, empty_val)
        c = perf(); c_get_b(raw, empty_vr, 0, empty_val)
        d = perf()
        null[i] = (b - a, c - b, d - c)
        count[path] = j + 1
        k += 1

    timer = timer_cost_ns()
    warm = min(100, ticks_per_path // 10)
    out = {"ticks_per_path": ticks_per_path, "warmup_per_path": warm, "timer_ns": timer,
           "resets": resets, "per_call_ns": {}}
    for p in ("high_level", "prealloc", "ctypes"):
        x = samples[p][warm:]
        out["per_call_ns"][p] = {c: describe(x[:, j], subtract=timer) for j, c in enumerate(CALLS)}
        out["per_call_ns"][p]["period"] = describe(x.sum(axis=1) - len(CALLS) * timer)
    nl = null[warm * len(PATHS):]
    out["null_call_ns"] = {p: describe(nl[:, j], subtract=timer)
                           for j, p in enumerate(("high_level", "prealloc", "ctypes"))}
    m = master[warm:]
    out["per_call_ns"]["master"] = {
        "fmu_set": describe(m[:, 0], subtract=timer), "fmu_step": describe(m[:, 1], subtract=timer),
        "fmu_get": describe(m[:, 2], subtract=timer),
        "period": describe(m.sum(axis=1) - 3 * timer)}
    return out
