"""Run the C programs of the benchmark and turn their raw samples into figures.

Group 1 (FMU compute cost) and group 2 (heap calls) come from fmu_replay (the FMU binary
through FMI, under the LD_PRELOAD counter) and block_timing (the tick's blocks)."""
from __future__ import annotations

import json
import os
import subprocess
import zipfile
from pathlib import Path

import numpy as np

from .stats import describe

CALLS = ("fmi2SetReal", "fmi2SetBoolean", "fmi2DoStep", "fmi2GetReal", "fmi2GetInteger",
         "fmi2GetBoolean")
# The groups of the requirement; block kinds come from bench/instrument_tick.py.
GROUP_TITLES = {"estimator": "estimator (2.1)", "fk_com": "FK/CoM, both postures (2.2)",
                "layers": "layers (2.2-2.11 without FK and IK)", "ik": "IK (2.11 whole_body_ik)",
                "other": "gains check + outputs (2.12)"}


def extract_binary(fmu_path: Path, out_dir: Path) -> Path:
    """binaries/linux64/<id>.so of the FMU archive, unpacked into out_dir."""
    with zipfile.ZipFile(fmu_path) as z:
        names = [n for n in z.namelist() if n.startswith("binaries/linux64/") and n.endswith(".so")]
        if not names:
            raise FileNotFoundError(f"{fmu_path} has no binaries/linux64/*.so")
        z.extract(names[0], out_dir)
    return Path(out_dir) / names[0]


def pick_cpu() -> int:
    """The last CPU this process may run on (the first one takes most interrupts)."""
    try:
        return max(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return -1


def _run_json(cmd, env=None, timeout=240) -> dict:
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, env=env,
                       timeout=timeout)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({r.returncode}):\n{r.stderr}")
    return json.loads(r.stdout.strip().splitlines()[-1])


def fmu_replay(programs, so_path: Path, inputs: Path, recording, ticks: int, warmup: int,
               out_dir: Path, cpu: int) -> dict:
    """Groups 1 and 2 from the FMU binary: ns per call, heap calls, replay fidelity."""
    timings_path = out_dir / "fmu_replay_timings.u32"
    outputs_path = out_dir / "fmu_replay_outputs.bin"
    env = dict(os.environ, LD_PRELOAD=str(programs.malloc_counter))
    total = ticks + warmup
    meta = _run_json([programs.fmu_replay, so_path, inputs, "--ticks", total, "--cpu", cpu,
                      "--timings", timings_path, "--outputs", outputs_path], env=env)
    raw = np.fromfile(timings_path, dtype=np.uint32).reshape(total, len(CALLS))
    timer = meta["timer"]["median_ns"]
    meas = raw[warmup:].astype(np.float64)
    per_call = {name: describe(meas[:, j], subtract=timer, chunks=10)
                for j, name in enumerate(CALLS)}
    period = meas.sum(axis=1) - len(CALLS) * timer
    # The data-dependent worst case: per recorded tick, the median over the passes (a
    # scheduling hiccup of the shared machine does not repeat in every pass; a costly tick does).
    step = meas[:, CALLS.index("fmi2DoStep")] - timer
    row_of = np.arange(warmup, total) % meta["ticks_per_pass"] + 1
    per_row = {int(r): float(np.median(step[row_of == r])) for r in np.unique(row_of)}
    worst = max(per_row, key=per_row.get)
    return {"meta": meta, "warmup": warmup, "measured_ticks": ticks, "timer_ns": timer,
            "per_call_ns": per_call, "period_ns": describe(period),
            "per_row_median_ns": describe(list(per_row.values())),
            "worst_row": {"row": worst, "median_over_passes_ns": per_row[worst]},
            "fidelity": replay_fidelity(outputs_path, recording, meta["first_pass_rows"]),
            "_per_row_ns": per_row}


def replay_fidelity(outputs_path: Path, rec, rows: int) -> dict:
    """Outputs of the replay's first pass against the outputs recorded in the closed loop."""
    n_r, n_i, n_b = len(rec.real_outputs), len(rec.integer_outputs), len(rec.boolean_outputs)
    buf = outputs_path.read_bytes()
    real = np.frombuffer(buf, np.float64, rows * n_r, 0).reshape(rows, n_r)
    off = rows * n_r * 8
    ints = np.frombuffer(buf, np.int32, rows * n_i, off).reshape(rows, n_i)
    off += rows * n_i * 4
    bools = np.frombuffer(buf, np.int32, rows * n_b, off).reshape(rows, n_b)
    ref = rec.out_real[:rows]
    cmd = [j for j, n in enumerate(rec.real_outputs) if n.startswith("cmd.q.")]
    diff = np.abs(real - ref)
    return {"rows_compared": rows,
            "bitwise_identical": bool(np.array_equal(real, ref)
                                      and np.array_equal(ints, rec.out_int[:rows])
                                      and np.array_equal(bools, rec.out_bool[:rows])),
            "max_abs_diff_cmd_q": float(diff[:, cmd].max()),
            "max_abs_diff_real_outputs": float(np.nanmax(diff))}


def block_timing(programs, inputs: Path, ticks: int, warmup: int, out_dir: Path,
                 cpu: int) -> dict:
    """Per-block ns of the tick (the generated timed copy of controller_tick) and the tick as
    a whole; the blocks summed by kind into the groups of GROUP_TITLES."""
    timings_path = out_dir / "block_timing_timings.u32"
    total = ticks + warmup
    meta = _run_json([programs.block_timing, inputs, "--ticks", total, "--cpu", cpu,
                      "--timings", timings_path])
    cols, kinds = meta["columns"], meta["kinds"]
    raw = np.fromfile(timings_path, dtype=np.uint32).reshape(total, len(cols))
    timer = meta["timer"]["median_ns"]
    net = raw[warmup:].astype(np.float64) - timer
    med_sum = float(np.median(net[:, 1:].sum(axis=1)))
    share = lambda x: float(np.median(x)) / med_sum if med_sum > 0 else float("nan")
    blocks = {name: dict(describe(net[:, j]), kind=kinds[j], share_of_median_sum=share(net[:, j]))
              for j, name in enumerate(cols) if j > 0}
    groups = {}
    for g in GROUP_TITLES:
        idx = [j for j in range(1, len(cols)) if kinds[j] == g]
        x = net[:, idx].sum(axis=1)
        groups[g] = dict(describe(x), share_of_median_sum=share(x))
    return {"meta": meta, "warmup": warmup, "measured_ticks": ticks, "timer_ns": timer,
            "controller_tick_ns": describe(net[:, 0]), "blocks_ns": blocks, "groups_ns": groups,
            "sum_of_blocks_ns": describe(net[:, 1:].sum(axis=1))}
