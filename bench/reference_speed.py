"""Group 4a: the NumPy reference controller (tests/reference/controller.py) per tick, on the
same recorded inputs as the FMU, and how far its command is from the FMU's."""
from __future__ import annotations

import time

import numpy as np

from .stats import describe


def run(rec, ticks: int = 300, warmup: int = 20) -> dict:
    from tests.reference.controller import ReferenceController

    ctrl = ReferenceController(rec.parameters)
    n = min(ticks + warmup, len(rec.real_in) - 1)
    warmup = min(warmup, n // 4)   # a short recording (an early fall) keeps most ticks
    names_r, names_b = rec.real_inputs, rec.boolean_inputs
    rows = [dict(zip(names_r, map(float, rec.real_in[k])))
            | {nb: bool(v) for nb, v in zip(names_b, rec.bool_in[k])} for k in range(n + 1)]
    cmd_names = [c for c in rec.real_outputs if c.startswith("cmd.q.")]
    cmd_idx = [rec.real_outputs.index(c) for c in cmd_names]
    perf = time.perf_counter_ns
    dts = np.empty(n + 1)
    max_diff = 0.0
    for k in range(n + 1):
        a = perf()
        out = ctrl.tick(rows[k])
        ctrl.end_step()
        dts[k] = perf() - a
        cmd = np.array([out[c] for c in cmd_names])
        max_diff = max(max_diff, float(np.max(np.abs(cmd - rec.out_real[k, cmd_idx]))))
    used = dts[1 + warmup:]
    return {"ticks_timed": int(used.size), "warmup": warmup, "rows": [1 + warmup, n],
            "tick_us": describe(used, scale=1e-3),
            "max_abs_diff_cmd_q_vs_fmu": max_diff}
