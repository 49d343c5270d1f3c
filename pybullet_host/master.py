"""The co-simulation master: the plant (PyBullet, or MuJoCo with `engine="mujoco"`) and the
stabilizer FMU in one loop.

Every control period dt (5 ms) the master, which owns time,
  1. reads the plant's sensors at t_k (what a real HRP-4C gives: encoders, IMU, ankle F/T),
  2. sets the FMU inputs: those sensors and the pattern row of t_{k+1}, the time at which the
     command of this step is due (the servos reach it at the end of the period),
  3. calls doStep(t_k, dt): the FMU ticks once, at t_{k+1},
  4. reads cmd.q and hands it to the servos, which interpolate to it over [t_k, t_{k+1}]
     while the physics runs at 1 kHz,
  5. records every FMU input and output and the simulator's ground truth (never given to the
     FMU) in one trace row.
A fall (pelvis too low or tilted) ends the run cleanly; the fall time goes to the summary.

The loop works on buffers built once (issue 11, item 4: a master that keeps up with a fast
engine): the plant writes its sensors into one vector (`read_sensor_vector`) that goes into the
FMU's own ctypes input buffer in place, the FMI calls are the FMU's ctypes functions with
prebuilt value-reference and value arrays (`StabilizerFMU`), the outputs are read once per
tick, the plant writes its ground truth straight into the trace row (`ground_truth_row`, no
per-tick GroundTruth or dict) and the row's other blocks are single slice copies. The phases
are timed (TIMED) for the summary's "per 5 ms period" line and `make bench`.
"""
from __future__ import annotations

import functools
import math
import sys
import time as wallclock
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .disturbances import Disturbances, GaitPush, Push
from .plant_description import locked_joints_of, plant_description
from .plant_interface import SENSOR_SIZE, plant_class
from .sensors import SensorModel
from .stabilizer_fmu import StabilizerFMU
from .terrain import Flat, Terrain
from .trace import TraceRecorder

# The four control blocks of the paper and the landing height (docs/controller.md 2.9a); all off
# is the "stabilizer off" baseline (cmd = ref).
BLOCKS = ("lipm", "chest", "foot_damping", "force_diff", "landing")
SCENARIOS = {"walk": "paper_walk", "outdoor": "outdoor_walk", "turn90": "turn90",
             "stand": "stand", "step_in_place": "step_in_place"}
# The pattern generator's own names are accepted too (`python -m walking_pattern --scenario`).
SCENARIOS.update({name: name for name in list(SCENARIOS.values())})
# Phases of the loop, timed for the summary and `make bench`.
TIMED = ("sensors", "fmu_set", "fmu_step", "fmu_get", "physics", "truth", "record")
# The summary's keys that are wall-clock measurements: the rest of a summary is deterministic.
TIMING_KEYS = ("wall_time", "real_time_factor", "time_per_period_us", "engine_seconds")


@dataclass
class RunSettings:
    """Everything that defines one closed-loop run (SI units, rad)."""
    scenario: str = "walk"
    pattern_file: str | None = None     # a pattern trace file (walking_pattern) instead
    steps: int | None = None            # None: the scenario's default
    step_length: float | None = None
    period: float | None = None
    ds_ratio: float | None = None
    stand_start: float | None = None    # standing time before the first step
    stand_end: float | None = None
    z_c: float | None = None            # CoM height of the pattern (None: its default)
    turn_angle: float | None = None     # rad, turn of the turning scenario (+ counter-clockwise)
    stabilizer: bool = True
    disable: tuple = ()                 # blocks switched off with the stabilizer on (ablation)
    fmu_parameters: dict = field(default_factory=dict)
    # Timed changes of tunable parameters, ((t, {name: value}), ...): set just before the doStep
    # whose tick is at t, so the tick at t is the first to use them (e.g. the p_aux step of IV-B).
    parameter_schedule: tuple = ()
    plant: str = "compliant"            # plant profile (plant_description.PROFILES)
    engine: str = "pybullet"            # physics engine of the plant (plant_interface.ENGINES)
    bush_scale: float = 1.0             # foot bush stiffness x this (plant sensitivity)
    payloads: tuple = ()                # plant_model.Payload: loads the FMU is not told of
    terrain: Terrain | None = None
    pushes: list = field(default_factory=list)   # Push (plant time) or GaitPush (gait phase)
    sensor_model: SensorModel | None = None
    mass_scale: float = 1.0             # plant masses x this; the FMU keeps the nominal mass
    solver_iterations: int | None = None
    physics_dt: float = 1e-3
    # PyBullet: the lockable joints the pattern holds still simulated as fixed joints
    # (plant_description.Physics.lockable_joints); False: a motor on every joint.
    lock_still_joints: bool = True
    fall_height: float = 0.45           # pelvis height above the ground below which it fell
    fall_tilt: float = 0.6              # rad of pelvis tilt beyond which it fell
    stop_on_fall: bool = True
    gui: bool = False
    progress: bool | None = None        # None: a bar on runs longer than 5 s, in a terminal
    snapshot_times: tuple = ()          # s, PNGs of the robot at these times
    record_truth: bool = True

    def describe(self) -> dict:
        d = asdict(self)
        d["terrain"] = (self.terrain or Flat()).describe()
        d["pushes"] = [dict(asdict(p), kind=type(p).__name__) for p in self.pushes]
        d["payloads"] = [asdict(p) for p in self.payloads]
        d["sensor_model"] = None if self.sensor_model is None else {
            k: getattr(self.sensor_model, k) for k in ("noise", "bias", "delay", "dropout", "seed")}
        return d


@dataclass
class RunResult:
    trace: TraceRecorder
    summary: dict
    pattern: object
    trace_path: Path | None = None


def make_pattern(s: RunSettings):
    if s.pattern_file is not None:
        from walking_pattern.trace_file import read_trace
        return read_trace(s.pattern_file)
    if s.scenario not in SCENARIOS:
        raise ValueError(f"unknown scenario {s.scenario!r}; one of {sorted(SCENARIOS)}")
    kwargs = dict(n_steps=s.steps, step_length=s.step_length, period=s.period,
                  ds_ratio=s.ds_ratio, t_stand_start=s.stand_start, t_stand_end=s.stand_end,
                  turn_angle=s.turn_angle)
    if s.z_c is not None:
        kwargs["z_c"] = s.z_c
    return _generated(SCENARIOS[s.scenario], tuple(sorted(kwargs.items())))


@functools.lru_cache(maxsize=8)
def _generated(scenario: str, kwargs: tuple):
    """The generated pattern, kept for the next run of this process with the same gait (a
    campaign's runs share a few patterns; generating one with its multibody passes costs
    seconds). Its arrays are made read-only, so that no run can change the next one's."""
    from walking_pattern.generator import generate
    pattern = generate(scenario, **dict(kwargs))
    for value in vars(pattern).values():
        if isinstance(value, np.ndarray):
            value.setflags(write=False)
    return pattern


def fmu_parameters(s: RunSettings, pattern) -> dict:
    """The FMU parameters of a run: the pendulum height of the pattern (eq. 23 is written for
    the pattern's CoM height), the enables, then the user's overrides."""
    params = {"lipm.z_c": pattern.z_c}
    for block in BLOCKS:
        params[f"enable.{block}"] = bool(s.stabilizer and block not in s.disable)
    params.update(s.fmu_parameters)
    return params


def ground_region(pattern, margin: float = 1.5) -> tuple:
    """(x_min, x_max, y_min, y_max) m of the pattern's footprints, with `margin` around them:
    the ground the terrain must cover."""
    xy = pattern.soles[:, :, :2].reshape(-1, 2)
    lo, hi = xy.min(axis=0) - margin, xy.max(axis=0) + margin
    return (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]))


def landing_times(pattern) -> list[float]:
    """Time at which each planned step lands (the end of its single-support phase)."""
    out = []
    for ph in pattern.plan.phases:
        if ph.kind == "SS":
            out.append(ph.k_end * pattern.dt)
    return out


def run(settings: RunSettings, fmu_path: str | Path, out_dir: str | Path | None = None,
        name: str = "trace", pattern=None) -> RunResult:
    """One closed-loop run; writes `<out_dir>/<name>.csv` (+ .json) when out_dir is given."""
    s = settings
    wall0 = wallclock.perf_counter()
    pattern = pattern if pattern is not None else make_pattern(s)
    dt = pattern.dt
    n_ticks = len(pattern.time) - 1

    pushes = [p.resolve(pattern) if isinstance(p, GaitPush) else p for p in s.pushes]
    Plant = plant_class(s.engine)
    description = plant_description(s.plant, s.bush_scale)
    extra = {}
    if s.lock_still_joints and s.engine == "pybullet":
        extra["locked_joints"] = locked_joints_of(description, pattern.joint_names, pattern.q)
    plant = Plant(terrain=s.terrain or Flat(), description=description,
                  gui=s.gui, physics_dt=s.physics_dt, solver_iterations=s.solver_iterations,
                  sensor_model=s.sensor_model, disturbances=Disturbances(pushes),
                  payloads=s.payloads, ground_region=ground_region(pattern), control_dt=dt,
                  **extra)
    if s.mass_scale != 1.0:
        plant.scale_masses(s.mass_scale)
    fmu = StabilizerFMU(fmu_path)
    try:
        return _run(s, plant, fmu, pattern, dt, n_ticks, wall0, out_dir, name)
    finally:
        fmu.close()
        plant.close()


def _run(s, plant, fmu, pattern, dt, n_ticks, wall0, out_dir, name):
    if getattr(plant, "engine", "pybullet") == "mujoco":
        from mujoco_host.snapshot import snapshot
    else:
        from .snapshot import snapshot

    if tuple(plant.joint_names) != tuple(pattern.joint_names):
        raise ValueError("the plant's and the pattern's joint orders differ")
    # Stand the robot where the pattern starts: soles' midpoint and heading of sample 0.
    soles0 = pattern.soles[0]
    xy = 0.5 * (soles0[0, :2] + soles0[1, :2])
    yaw = soles0[0, 3] + 0.5 * math.remainder(soles0[1, 3] - soles0[0, 3], 2 * math.pi)
    plant.stand(pattern.q[0], xy=tuple(xy), yaw=float(yaw))

    params = fmu_parameters(s, pattern)
    fmu.instantiate(start_time=0.0, parameters=params)
    changes = sorted(((float(t), dict(p)) for t, p in s.parameter_schedule), key=lambda c: c[0])
    unknown = sorted({n for _, p in changes for n in p} - set(fmu.variables))
    if unknown:
        raise KeyError(f"parameter_schedule: the FMU has no variable {', '.join(unknown)}")

    joint_names = list(pattern.joint_names)
    sensor_idx = fmu.input_index([f"sensor.q.{j}" for j in joint_names]
                                 + [f"sensor.imu.gyro.{a}" for a in "xyz"]
                                 + [f"sensor.imu.acc.{a}" for a in "xyz"]
                                 + [f"sensor.ft.R.{c}" for c in ("fx", "fy", "fz", "mx", "my", "mz")]
                                 + [f"sensor.ft.L.{c}" for c in ("fx", "fy", "fz", "mx", "my", "mz")])
    ref_names = ([f"ref.q.{j}" for j in joint_names]
                 + [f"ref.base.{f}" for f in ("x", "y", "z", "roll", "pitch", "yaw")]
                 + ["ref.zmp.x", "ref.zmp.y"])
    ref_idx = fmu.input_index(ref_names)
    ref_table = np.hstack([pattern.q, pattern.base, pattern.zmp])
    contact_table = pattern.contact.astype(np.int32)
    if fmu.boolean_inputs != ["ref.contact.R", "ref.contact.L"]:
        raise ValueError(f"unexpected Boolean inputs {fmu.boolean_inputs}")
    cmd_idx = fmu.output_index([f"cmd.q.{j}" for j in joint_names])
    # The loop's buffers, built once: the FMU's own input buffer (written in place, sent by
    # set_inputs without a copy), the sensor vector (SENSOR_VECTOR order, as sensor_idx).
    u = fmu.real_input_buffer
    u[:] = 0.0
    sensors = np.empty(SENSOR_SIZE)

    truth_columns = list(plant.truth_columns) if s.record_truth else []
    groups = [["time"], fmu.real_inputs, fmu.boolean_inputs, fmu.real_outputs,
              fmu.integer_outputs, fmu.boolean_outputs, truth_columns]
    trace = TraceRecorder([c for g in groups for c in g], n_ticks + 1)
    # Each group is one block of columns of the row (a slice, no index arrays).
    _, c_in, c_bin, c_out, c_iout, c_bout, c_truth = trace.blocks([len(g) for g in groups])

    def record(row, t, booleans, y, yi, yb):
        row[0] = t
        row[c_in] = u
        row[c_bin] = booleans
        row[c_out] = y
        row[c_iout] = yi
        row[c_bout] = yb

    # Initialisation: tick 0 on the sensors and the pattern at t = 0.
    u[sensor_idx] = plant.read_sensor_vector(sensors)
    u[ref_idx] = ref_table[0]
    fmu.set_inputs(u, contact_table[0])
    fmu.initialize()
    row = trace.row()
    if s.record_truth:
        plant.ground_truth_row(row[c_truth])
    record(row, 0.0, contact_table[0], *fmu.outputs())

    timing = dict.fromkeys(TIMED, 0.0)
    snapshots, pending = [], sorted(s.snapshot_times)
    fell, fall_time, fall_reason = False, None, ""
    show_bar = s.progress if s.progress is not None else (n_ticks * dt > 5.0
                                                          and sys.stderr.isatty())
    bar = None
    if show_bar:
        from tqdm import tqdm
        bar = tqdm(total=round(n_ticks * dt, 3), unit="sim s", leave=False,
                   bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}]")
    clock = wallclock.perf_counter
    k_done = 0
    engine0 = plant.engine_seconds
    for k in range(n_ticks):
        t = k * dt
        t0 = clock()
        u[sensor_idx] = plant.read_sensor_vector(sensors)
        u[ref_idx] = ref_table[k + 1]
        t1 = clock()
        fmu.set_inputs(u, contact_table[k + 1])
        while changes and changes[0][0] <= t + dt + 1e-9:
            fmu.set_parameters(changes.pop(0)[1])
        t2 = clock()
        fmu.step(t, dt)
        t3 = clock()
        y, yi, yb = fmu.outputs()
        q_cmd = y[cmd_idx]
        t4 = clock()
        plant.step(q_cmd)
        t5 = clock()
        row = trace.row()
        if s.record_truth:
            plant.ground_truth_row(row[c_truth])
        t6 = clock()
        record(row, t + dt, contact_table[k + 1], y, yi, yb)
        t7 = clock()
        for name_, a, b in zip(TIMED, (t0, t1, t2, t3, t4, t5, t6), (t1, t2, t3, t4, t5, t6, t7)):
            timing[name_] += b - a
        k_done = k + 1
        while pending and pending[0] <= t + dt + 1e-9:
            if out_dir is not None:
                path = Path(out_dir) / f"{name}_t{pending[0]:.2f}.png"
                snapshot(plant, path)
                snapshots.append(str(path))
            pending.pop(0)
        if bar is not None and k % 20 == 19:
            bar.update(round(20 * dt, 3))
        if plant.fallen(min_height=s.fall_height, max_tilt=s.fall_tilt):
            if not fell:
                fell, fall_time = True, t + dt
                gt = plant.ground_truth()
                fall_reason = f"pelvis tilt {gt.pelvis_tilt:.2f} rad, height {gt.body_pos[2]:.2f} m"
            if s.stop_on_fall:
                break
    if bar is not None:
        bar.close()
    fmu.terminate()

    wall = wallclock.perf_counter() - wall0
    # The engine's own step, a part of the physics phase (plant_interface.engine_seconds).
    timing["physics_engine"] = plant.engine_seconds - engine0
    sim_time = k_done * dt
    summary = summarize(trace, pattern, s, fell, fall_time, fall_reason, sim_time, wall, timing,
                        k_done)
    summary["snapshots"] = snapshots
    # Which code stepped the plant: the MuJoCo plant's C parts or their Python twins
    # (mujoco_host/native.py); None for a plant that has no such choice.
    summary["plant_native"] = getattr(plant, "native", None)
    # PyBullet's locked joints (none elsewhere) and how far a command ever asked one to move.
    summary["locked_joints"] = sorted(getattr(plant, "locked_joints", {}))
    summary["locked_command_deviation_rad"] = getattr(plant, "locked_command_deviation", 0.0)
    # s in the engine's own step over the whole run (placement and settling included): what a
    # campaign of such runs costs whatever the host does (validation/campaign_cli.py).
    summary["engine_seconds"] = plant.engine_seconds
    result = RunResult(trace=trace, summary=summary, pattern=pattern)
    if out_dir is not None:
        metadata = {"settings": s.describe(), "fmu": str(fmu.path), "summary": summary,
                    "fmu_parameters": fmu_parameters(s, pattern), "pattern": pattern.metadata}
        result.trace_path = trace.write(Path(out_dir) / f"{name}.csv", metadata)
    return result


def completed(summary: dict) -> bool:
    """A run's summary says every planned step landed, without a fall."""
    return (not summary["fell"]) and summary["steps_completed"] == summary["steps_planned"]


def summarize(trace, pattern, s, fell, fall_time, fall_reason, sim_time, wall, timing, ticks):
    """Steps completed, fall, distance, tracking errors (ground truth vs pattern), speed."""
    d = trace.as_dict()
    t = d["time"]
    end = fall_time if fell else sim_time
    lands = landing_times(pattern)
    steps_done = sum(1 for tl in lands if tl <= end + 1e-9)
    # Tracking errors over the whole run (before the fall): the realized CoM and ZMP of the
    # simulator against the pattern's.
    k_ref = np.clip(np.rint(t / pattern.dt).astype(int), 0, len(pattern.time) - 1)
    summary = {"scenario": s.scenario, "stabilizer": s.stabilizer,
               "disabled_blocks": list(s.disable), "steps_planned": len(lands),
               "steps_completed": steps_done, "fell": fell, "fall_time": fall_time,
               "fall_reason": fall_reason, "sim_time": sim_time, "wall_time": wall,
               "real_time_factor": sim_time / wall if wall > 0 else math.nan}
    if "truth.com.x" in d:
        ok = t <= end
        com = np.stack([d["truth.com.x"], d["truth.com.y"]], axis=1)[ok]
        zmp = np.stack([d["truth.zmp.x"], d["truth.zmp.y"]], axis=1)[ok]
        com_ref = pattern.com[k_ref[ok], :2]
        zmp_ref = pattern.zmp[k_ref[ok]]
        valid = np.all(np.isfinite(zmp), axis=1)
        e_com = (com - com_ref) * 1000.0
        e_zmp = (zmp[valid] - zmp_ref[valid]) * 1000.0
        start = np.array([d["truth.com.x"][0], d["truth.com.y"][0]])
        last = com[-1] if len(com) else start
        summary.update({
            "distance_walked": float(np.hypot(*(last - start))),
            "rms_com_error_mm": {"x": _rms(e_com[:, 0]), "y": _rms(e_com[:, 1])},
            "max_com_error_mm": {"x": _maxabs(e_com[:, 0]), "y": _maxabs(e_com[:, 1])},
            "rms_zmp_error_mm": {"x": _rms(e_zmp[:, 0]), "y": _rms(e_zmp[:, 1])},
            "max_zmp_error_mm": {"x": _maxabs(e_zmp[:, 0]), "y": _maxabs(e_zmp[:, 1])},
        })
    per_tick = {k: 1e6 * v / max(ticks, 1) for k, v in timing.items()}
    summary["time_per_period_us"] = per_tick
    return summary


def _rms(x):
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else math.nan


def _maxabs(x):
    return float(np.max(np.abs(x))) if len(x) else math.nan


def format_summary(summary: dict) -> str:
    s = summary
    lines = [f"scenario {s['scenario']}, stabilizer {'on' if s['stabilizer'] else 'off'}"
             + (f" (off: {', '.join(s['disabled_blocks'])})" if s['disabled_blocks'] else ""),
             f"steps completed      {s['steps_completed']} of {s['steps_planned']}",
             f"fell                 " + (f"yes, at t = {s['fall_time']:.3f} s ({s['fall_reason']})"
                                         if s['fell'] else "no")]
    if "distance_walked" in s:
        lines += [f"distance walked      {s['distance_walked']:.3f} m (CoM)",
                  f"ZMP tracking error   RMS x {s['rms_zmp_error_mm']['x']:.1f} mm, "
                  f"y {s['rms_zmp_error_mm']['y']:.1f} mm (max {s['max_zmp_error_mm']['x']:.1f}, "
                  f"{s['max_zmp_error_mm']['y']:.1f})",
                  f"CoM tracking error   RMS x {s['rms_com_error_mm']['x']:.1f} mm, "
                  f"y {s['rms_com_error_mm']['y']:.1f} mm (max {s['max_com_error_mm']['x']:.1f}, "
                  f"{s['max_com_error_mm']['y']:.1f})"]
    lines += [f"simulated            {s['sim_time']:.2f} s in {s['wall_time']:.1f} s wall: "
              f"real-time factor {s['real_time_factor']:.2f}"]
    tp = s.get("time_per_period_us")
    if tp:
        eng = tp.get("physics_engine")
        lines.append("per 5 ms period (us) " + ", ".join(
            f"{k} {v:.0f}" + (f" (engine step {eng:.0f})" if k == "physics" and eng else "")
            for k, v in tp.items() if k != "physics_engine"))
    return "\n".join(lines)
