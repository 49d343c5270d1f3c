"""Group 6: the two physics engines side by side (issue 11).

- each engine's cost per 1 ms physics step on the standing robot, the engine's own step alone
  and the plant's (servos, bush, sensors included): `mujoco_host.step_cost.measure`;
- the paper's closed-loop walk on each engine (the PyBullet one is group 3's recording run),
  with its loop breakdown (`throughput.loop_breakdown`): the real-time factor of the whole run
  and of the loop phases, and how much of the loop the host and the FMU take once the
  physics is fast; on MuJoCo also with the plant's Python twins of its C step loop and truth
  row (mujoco_host/native.py), so the run shows what they gain.
"""
from __future__ import annotations

import os
from unittest import mock

from .throughput import loop_breakdown

ENGINES = ("pybullet", "mujoco")


def measure(fmu_path, steps: int, pybullet_summary: dict, dt: float,
            physics_steps: int = 1000) -> dict:
    from mujoco_host.step_cost import measure as step_cost
    from pybullet_host.master import RunSettings, completed, run
    out = {"physics": {e: step_cost(e, physics_steps) for e in ENGINES},
           "closed_loop": {"pybullet": loop_breakdown(pybullet_summary, dt)}}
    settings = RunSettings(scenario="walk", steps=steps, stabilizer=True, progress=False,
                           engine="mujoco")
    out["walked"] = {"pybullet": completed(pybullet_summary)}
    summary = run(settings, fmu_path).summary
    out["closed_loop"]["mujoco"] = loop_breakdown(summary, dt)
    out["walked"]["mujoco"] = completed(summary)
    out["mujoco_native"] = summary.get("plant_native")
    if summary.get("plant_native") == "c":
        # The same walk with the plant's Python twins of its C parts (mujoco_host/native.py),
        # in the same run: what the C step loop and truth row gain.
        with mock.patch.dict(os.environ, {"HRP4C_MUJOCO_NATIVE": "off"}):
            twin = run(settings, fmu_path).summary
        out["closed_loop"][PYTHON_TWIN] = loop_breakdown(twin, dt)
        out["walked"][PYTHON_TWIN] = completed(twin)
    out["physics_steps"] = physics_steps
    return out


PYTHON_TWIN = "mujoco, Python loop and truth"

