"""Robustness: the paper's walk (0.265 m / 1.1 s) on flat ground with imperfect sensors and a
wrong mass model: white sensor noise, each IMU bias alone and both (and calibrated standing at
the start, docs/controller.md 2.0), F/T sample dropouts
(RunSettings.sensor_model, seeded), plant masses scaled against the FMU's nominal model
(mass_scale) and a payload on the chest that the FMU does not know of, against the nominal
run."""
from __future__ import annotations

import math

from pybullet_host.plant_model import Payload
from pybullet_host.sensors import SensorModel

from . import outdoor as od
from .report import Context, Section, md_table
from .campaign import Job

STEPS = 10
QUICK_STEPS = 4
SEED = 0
PAYLOAD_LINK, PAYLOAD_KG = "CHEST_Y_LINK", 5.0
CALIBRATED = {"enable.imu_calibration": True}
# (key, label, RunSettings options)
CASES = [
    ("nominal", "nominal", {}),
    ("noise", "sensor noise: encoders 1e-4 rad, gyro 0.005 rad/s, acc 0.05 m/s^2, "
              "F/T 1 N / 1 N m (1 sigma)",
     {"sensor_model": SensorModel(noise={"q": 1e-4, "gyro": 0.005, "acc": 0.05, "ft": 1.0},
                                  seed=SEED)}),
    ("acc_bias", "accelerometer bias 0.1 m/s^2 on each axis",
     {"sensor_model": SensorModel(bias={"acc": 0.1}, seed=SEED)}),
    ("gyro_bias", "gyro bias 0.005 rad/s on each axis",
     {"sensor_model": SensorModel(bias={"gyro": 0.005}, seed=SEED)}),
    ("imu_bias", "both IMU biases: gyro 0.005 rad/s, acc 0.1 m/s^2 on each axis",
     {"sensor_model": SensorModel(bias={"gyro": 0.005, "acc": 0.1}, seed=SEED)}),
    # The same biases with the standing calibration of docs/controller.md 2.0 (off by default)
    ("acc_bias_calibrated", "accelerometer bias 0.1 m/s^2 on each axis, calibrated standing "
                            "at the start (enable.imu_calibration)",
     {"sensor_model": SensorModel(bias={"acc": 0.1}, seed=SEED), "fmu_parameters": CALIBRATED}),
    ("imu_bias_calibrated", "both IMU biases, calibrated standing at the start",
     {"sensor_model": SensorModel(bias={"gyro": 0.005, "acc": 0.1}, seed=SEED),
      "fmu_parameters": CALIBRATED}),
    ("ft_dropout", "F/T dropout: 20 % of the samples lost (last value held)",
     {"sensor_model": SensorModel(dropout={"ft": 0.2}, seed=SEED)}),
    ("mass_light", "plant mass -10 % (FMU keeps the nominal mass)", {"mass_scale": 0.9}),
    ("mass_heavy", "plant mass +10 %", {"mass_scale": 1.1}),
    ("payload_chest", f"{PAYLOAD_KG:g} kg on the chest ({PAYLOAD_LINK}, at its centre of mass; "
                      "the FMU keeps the model file's mass)",
     {"payloads": (Payload(PAYLOAD_LINK, PAYLOAD_KG),)}),
]
QUICK_CASES = ("nominal", "noise", "mass_heavy")


def run(ctx: Context) -> Section:
    quick = ctx.quick
    steps = QUICK_STEPS if quick else STEPS
    cases = [c for c in CASES if not quick or c[0] in QUICK_CASES]
    jobs = [Job(f"robustness_{key}", od.walk_settings(True, None, steps, scenario="walk",
                                                      **options))
            for key, _, options in cases]
    outs = ctx.campaign.run(jobs, "robustness")
    nominal = outs["robustness_nominal"].summary
    rows, metrics, cmds = [], {}, []
    for (key, label, _), job in zip(cases, jobs):
        o = outs[job.name]
        s = o.summary
        z, c = s.get("rms_zmp_error_mm") or {}, s.get("rms_com_error_mm") or {}
        zn = nominal.get("rms_zmp_error_mm") or {}
        rows.append([label, f"{s['steps_completed']}/{s['steps_planned']}", od.fell_text(s),
                     z.get("x", math.nan), z.get("y", math.nan), c.get("x", math.nan),
                     c.get("y", math.nan),
                     (z.get("x", math.nan) - zn.get("x", math.nan)) if key != "nominal" else 0.0])
        metrics[key] = {"steps_completed": s["steps_completed"],
                        "steps_planned": s["steps_planned"], "fell": s["fell"],
                        "fall_time": s["fall_time"], "rms_zmp_error_mm": z,
                        "rms_com_error_mm": c, "max_com_error_mm": s.get("max_com_error_mm"),
                        "command": o.command}
        cmds.append(f"- {key}: `{o.command}`")
    walked = [k for k in metrics if od.walked_all({**metrics[k], "steps_planned": steps})]
    failed = [k for k in metrics if k not in walked]
    findings = []
    if failed:
        for k in failed:
            v = metrics[k]
            findings.append(f"- {k}: {v['steps_completed']} of {steps} steps"
                            + (f", falls at {v['fall_time']:.2f} s" if v["fell"] else "") + ".")
    if {"acc_bias", "imu_bias"} & set(failed):
        findings.append("- Accelerometer bias: the pelvis attitude estimate (Kalman filter of "
                        "the gyro and the accelerometer, II-C) is offset by about acc bias / g "
                        "= 0.01 rad, which the filter cannot observe; the chest posture control "
                        "and the ground frame of the CoM and ZMP act on that estimate. "
                        "`enable.imu_calibration` measures it while standing (docs/controller.md "
                        "2.0).")
    if {"gyro_bias", "imu_bias"} & set(failed):
        findings.append("- Gyro bias: the Kalman filter estimates it from the accelerometer "
                        "(docs/controller.md 2.1) with its time constant; until then the "
                        "attitude estimate drifts by bias x time.")
    if walked:
        findings.append(f"- Walk all {steps} steps: {', '.join(walked)}.")
    for k in walked:
        if k == "nominal":
            continue
        v, n = metrics[k], metrics["nominal"]
        dz = v["rms_zmp_error_mm"].get("x", math.nan) - n["rms_zmp_error_mm"].get("x", math.nan)
        dc = v["rms_com_error_mm"].get("y", math.nan) - n["rms_com_error_mm"].get("y", math.nan)
        findings.append(f"- {k}: ZMP RMS x {dz:+.1f} mm, CoM RMS y {dc:+.1f} mm against the "
                        f"nominal run.")
    for raw, cal in (("acc_bias", "acc_bias_calibrated"), ("imu_bias", "imu_bias_calibrated")):
        if raw in metrics and cal in metrics:
            a, b = metrics[raw], metrics[cal]
            findings.append(
                f"- {cal}: the standing calibration (docs/controller.md 2.0) against {raw}: ZMP "
                f"RMS x / y {_xy(a, 'rms_zmp_error_mm')} -> {_xy(b, 'rms_zmp_error_mm')} mm, "
                f"CoM RMS x / y {_xy(a, 'rms_com_error_mm')} -> {_xy(b, 'rms_com_error_mm')} mm.")
    main = [(f"robustness, walk {steps} steps: steps walked ("
             + " / ".join(k for k, *_ in cases) + ")",
             " / ".join(str(metrics[k]["steps_completed"]) for k, *_ in cases),
             "nominal walks")]
    md = f"""
The paper's walk (scenario `walk`: {steps} steps of 0.265 m at 1.1 s) on flat ground,
stabilizer on, with one imperfection at a time. Sensor noise, bias and dropout by
`SensorModel` (seed {SEED}: the same noise sequence in every run); mass error by scaling every
link's mass and inertia of the plant, and a payload fixed to the chest, while the FMU keeps the
model file's figures. RMS errors:
ground truth against the pattern, up to the fall; the last column is the ZMP RMS x against the
nominal row.

{md_table(["condition", "steps", "fell", "ZMP RMS x [mm]", "ZMP RMS y [mm]", "CoM RMS x [mm]",
           "CoM RMS y [mm]", "ZMP RMS x vs nominal [mm]"], rows)}

Commands:

""" + "\n".join(cmds) + """

**Findings.**

""" + "\n".join(findings) + "\n"
    return Section(title="Robustness: sensor imperfections, mass error and payload", markdown=md,
                   metrics=metrics, main_table=main)


def _xy(m: dict, key: str) -> str:
    v = m.get(key) or {}
    return f"{v.get('x', math.nan):.1f} / {v.get('y', math.nan):.1f}"
