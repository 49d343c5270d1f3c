"""Group 3: co-simulation throughput, and where the time of a 5 ms period goes.

- the closed-loop walk of pybullet_host.master (the recording run of bench/record.py): its
  summary's real_time_factor and time_per_period_us per loop phase;
- the physics alone: Plant.step with a held command (the standing pose), and Bullet's
  stepSimulation alone inside it, so that the physics and the host's overhead separate (what
  bounds the real-time factor even with a free host and FMU).
"""
from __future__ import annotations

import time

import numpy as np

from .stats import describe

PHASES = ("sensors", "fmu_set", "fmu_step", "fmu_get", "physics", "truth", "record")


def loop_breakdown(summary: dict, dt: float) -> dict:
    """Shares of the timed loop phases of one closed-loop run (master.summarize's figures)."""
    tp = summary["time_per_period_us"]
    loop_us = sum(tp[k] for k in PHASES)
    host_fmu_us = loop_us - tp["physics"]
    ticks = round(summary["sim_time"] / dt)
    wall = summary["wall_time"]
    outside_s = wall - ticks * loop_us * 1e-6
    out = {
        "per_period_us": {k: tp[k] for k in PHASES},
        "loop_us_per_period": loop_us,
        "ticks": ticks,
        "sim_time_s": summary["sim_time"],
        "wall_time_s": wall,
        "real_time_factor": summary["real_time_factor"],
        "real_time_factor_loop": (dt * 1e6) / loop_us if loop_us > 0 else float("nan"),
        "physics_share_of_loop": tp["physics"] / loop_us,
        "host_fmu_us_per_period": host_fmu_us,
        "host_fmu_share_of_loop": host_fmu_us / loop_us,
        "host_fmu_share_of_wall": ticks * host_fmu_us * 1e-6 / wall if wall > 0 else float("nan"),
        "fmu_calls_share_of_loop": (tp["fmu_set"] + tp["fmu_step"] + tp["fmu_get"]) / loop_us,
        "outside_timed_phases_s": outside_s,
    }
    eng = tp.get("physics_engine")       # the engine's own step, inside the physics phase
    if eng:
        # The physics phase split: the engine's own step, and the plant's Python around it
        # (servos, bush, pushes, torque-limit repeats), which is host work a faster host
        # removes; the physics-bound limit is the real-time factor of a loop doing nothing else.
        out.update({
            "engine_us_per_period": eng,
            "plant_overhead_us_per_period": tp["physics"] - eng,
            "not_engine_share_of_loop": (loop_us - eng) / loop_us,
            "physics_bound_real_time_factor": (dt * 1e6) / eng,
        })
    return out


def _plant(pattern, **kw):
    """The PyBullet plant as master.run builds it for `pattern` (its held joints locked)."""
    import math
    from pybullet_host.plant import Plant
    from pybullet_host.plant_description import locked_joints_of, plant_description
    kw.setdefault("locked_joints", locked_joints_of(plant_description(), pattern.joint_names,
                                                    pattern.q))
    plant = Plant(control_dt=pattern.dt, **kw)
    soles0 = pattern.soles[0]
    xy = 0.5 * (soles0[0, :2] + soles0[1, :2])
    yaw = soles0[0, 3] + 0.5 * math.remainder(soles0[1, 3] - soles0[0, 3], 2 * math.pi)
    return plant, (tuple(xy), float(yaw))


def physics_alone(pattern, periods: int = 400, settle: float = 1.0, **plant_kw) -> dict:
    """Plant.step(q_hold) per 5 ms period, standing on the pattern's first pose; Bullet's
    stepSimulation alone per physics step; plant setup (load + settle); the fall check."""
    import pybullet as p
    perf = time.perf_counter_ns
    t0 = perf()
    plant, (xy, yaw) = _plant(pattern, **plant_kw)
    t1 = perf()
    try:
        q = plant.stand(pattern.q[0], xy=xy, yaw=yaw, settle=settle)
        t2 = perf()
        # Plant.step and Bullet's stepSimulation alone, interleaved period by period so their
        # difference (the plant's Python and servo-command work) is taken under the same noise.
        # The raw steps keep the held command: its target velocities are 0.
        n_sub = int(round(plant.control_dt / plant.physics_dt))
        step = np.empty(periods)
        sim = np.empty(periods * n_sub)
        cid = plant.cid
        for i in range(periods):
            a = perf()
            plant.step(q)
            step[i] = perf() - a
            for j in range(n_sub):
                a = perf()
                p.stepSimulation(physicsClientId=cid)
                sim[i * n_sub + j] = perf() - a
        fall = np.empty(200)
        for i in range(len(fall)):
            a = perf()
            plant.fallen()
            fall[i] = perf() - a
        step_us = describe(step, scale=1e-3)
        sim_us = describe(sim, scale=1e-3)
        return {
            "settings": {"physics_dt": plant.physics_dt, "solver_iterations": plant.solver_iterations,
                         "control_dt": plant.control_dt, "substeps_per_period": n_sub,
                         "joints": plant.n_joints},
            "periods": periods,
            "plant_step_us_per_period": step_us,
            "stepSimulation_us_per_physics_step": sim_us,
            "stepSimulation_us_per_period": sim_us["median"] * n_sub,
            "servo_commands_us_per_period": step_us["median"] - sim_us["median"] * n_sub,
            "fall_check_us": describe(fall, scale=1e-3)["median"],
            "physics_bound_real_time_factor": plant.control_dt * 1e6 / step_us["median"],
            "setup_s": {"load": (t1 - t0) * 1e-9, "stand_and_settle": (t2 - t1) * 1e-9,
                        "settle_sim_s": settle},
        }
    finally:
        plant.close()
