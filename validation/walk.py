"""Walking on flat ground (paper V-A, Figs. 12-13): the paper's pattern, 0.265 m steps every
1.1 s, with the LIPM tracking controller of eq. 26 at its default poles (-13, -3, -omega_c)
and the whole stabilizer on; the same pattern with the stabilizer off for comparison.

Tracking errors: the master's summary (the simulator's CoM and ZMP, ground truth, against the
pattern's, RMS and maximum per axis in the world frame, over the whole run before a fall), and
the same against the FMU's own measurement in the ground frame of the support, which excludes the
drift of the whole robot on the floor (heading, slip) that no part of the stabilizer corrects.
"""
from __future__ import annotations

import math

import numpy as np

from pybullet_host.master import RunSettings, landing_times, make_pattern
from pybullet_host.trace import read_trace
from robot_model import load_model

from .campaign import Job
from .report import Section, md_table

STEPS_FULL = 20
STEPS_QUICK = 4
# The FMU defaults of the tracking controller (modelDescription/variables.csv): the poles of
# eq. 27 are lipm.pole1 = -13, lipm.pole2 = -3 and, with lipm.pole3_is_minus_omega = true,
# -omega_c = -sqrt(g / z_c). The section sets them explicitly so that the run documents them.
TRACKING = {"lipm.mode": 0, "lipm.pole1": -13.0, "lipm.pole2": -3.0,
            "lipm.pole3_is_minus_omega": True}


def sole_bounds_mm() -> dict:
    """Bounds of the tracking errors from the sole (as tests/integration/test_closed_loop.py):
    a realized ZMP whose RMS distance from the pattern's reaches the half-length (x) or the
    half-width (y) of the sole polygon would, on average, sit on the sole's edges; the CoM must
    track to half of the lateral margin."""
    sole = load_model().sole
    half_length = (sole.x_max - sole.x_min) / 2
    half_width = (sole.y_outer + sole.y_inner) / 2
    return {"zmp_x": 1000 * half_length, "zmp_y": 1000 * half_width,
            "com_x": 1000 * half_width / 2, "com_y": 1000 * half_width / 2}


def walk_settings(steps: int, stabilizer: bool) -> RunSettings:
    return RunSettings(scenario="walk", steps=steps, stabilizer=stabilizer,
                       fmu_parameters=dict(TRACKING) if stabilizer else {}, progress=False)


def mean_speed(trace: dict, pattern, first: int = 2, last_from_end: int = 2) -> float:
    """Mean CoM speed (m/s) of the realized walk between the landings of step `first` and of
    step n - `last_from_end` ("in the middle of this walking pattern", V-A)."""
    lands = landing_times(pattern)
    if len(lands) < first + last_from_end + 2:
        return math.nan
    t0, t1 = lands[first], lands[len(lands) - 1 - last_from_end]
    t = trace["time"]
    if t[-1] < t1:
        return math.nan
    i0, i1 = int(np.searchsorted(t, t0)), int(np.searchsorted(t, t1))
    dx = np.hypot(trace["truth.com.x"][i1] - trace["truth.com.x"][i0],
                  trace["truth.com.y"][i1] - trace["truth.com.y"][i0])
    return float(dx / (t[i1] - t[i0]))


def pattern_speed(pattern, first: int = 2, last_from_end: int = 2) -> float:
    lands = landing_times(pattern)
    if len(lands) < first + last_from_end + 2:
        return math.nan
    k0 = int(round(lands[first] / pattern.dt))
    k1 = int(round(lands[len(lands) - 1 - last_from_end] / pattern.dt))
    return float(np.hypot(*(pattern.com[k1, :2] - pattern.com[k0, :2])) / ((k1 - k0) * pattern.dt))


LANDING_WINDOW = 0.1   # s after a landing


def ground_frame_errors(trace: dict, pattern) -> dict:
    """Tracking errors (mm) of the FMU's own CoM and ZMP measurement (est.com, est.zmp: the
    CoM and ZMP measured relative to the support soles, in the ground frame of Fig. 8, carried
    into the world through the pattern's ground frame) against the pattern's: the error the
    controller regulates, free of the drift of the whole robot on the floor (heading, slip),
    which the world-frame errors of the ground truth include. RMS and max per axis."""
    t = trace["time"]
    k = np.clip(np.rint(t / pattern.dt).astype(int), 0, len(pattern.time) - 1)
    out = {}
    for key, ref in (("com", pattern.com[k, :2]), ("zmp", pattern.zmp[k])):
        e = 1000.0 * (np.stack([trace[f"est.{key}.x"], trace[f"est.{key}.y"]], 1) - ref)
        e = e[np.all(np.isfinite(e), axis=1)]
        out[f"rms_{key}_error_mm"] = {a: float(np.sqrt(np.mean(e[:, i] ** 2)))
                                      for i, a in enumerate("xy")}
        out[f"max_{key}_error_mm"] = {a: float(np.max(np.abs(e[:, i])))
                                      for i, a in enumerate("xy")}
    return out


def drift(trace: dict, pattern) -> dict:
    """How far the robot drifted from the pattern on the floor by the end of the run: pelvis
    yaw (deg, truth against the pattern's) and the soles' midpoint (mm, truth against the
    pattern's soles)."""
    k = min(int(round(trace["time"][-1] / pattern.dt)), len(pattern.time) - 1)
    mid = 0.5 * np.array([trace["truth.sole.R.x"][-1] + trace["truth.sole.L.x"][-1],
                          trace["truth.sole.R.y"][-1] + trace["truth.sole.L.y"][-1]])
    mid_ref = 0.5 * (pattern.soles[k, 0, :2] + pattern.soles[k, 1, :2])
    yaw = math.remainder(trace["truth.body.yaw"][-1] - pattern.base[k, 5], 2 * math.pi)
    return {"yaw_deg": math.degrees(yaw), "soles_x_mm": 1000 * float(mid[0] - mid_ref[0]),
            "soles_y_mm": 1000 * float(mid[1] - mid_ref[1])}


def landing_zmp_error(trace: dict, pattern) -> tuple[float, float]:
    """RMS (mm) of the lateral ZMP error within LANDING_WINDOW after each planned landing, and
    elsewhere (the start of double support is where the impact happens). The ZMP is the FMU's
    measurement in the ground frame of the support (est.zmp, as ground_frame_errors), so the
    robot's drift on the floor does not mask the landings."""
    t = trace["time"]
    k = np.clip(np.rint(t / pattern.dt).astype(int), 0, len(pattern.time) - 1)
    e = 1000.0 * (trace["est.zmp.y"] - pattern.zmp[k, 1])
    near = np.zeros_like(t, bool)
    for tl in landing_times(pattern):
        near |= (t >= tl) & (t < tl + LANDING_WINDOW)
    ok = np.isfinite(e)

    def rms(m):
        return float(np.sqrt(np.mean(e[m & ok] ** 2))) if np.any(m & ok) else math.nan
    return rms(near), rms(~near)


def _summary_row(label, s):
    return [label, f"{s['steps_completed']} / {s['steps_planned']}",
            "no" if not s["fell"] else f"yes, t = {s['fall_time']:.2f} s",
            s["rms_zmp_error_mm"]["x"], s["rms_zmp_error_mm"]["y"],
            s["max_zmp_error_mm"]["x"], s["max_zmp_error_mm"]["y"],
            s["rms_com_error_mm"]["x"], s["rms_com_error_mm"]["y"],
            s["max_com_error_mm"]["x"], s["max_com_error_mm"]["y"]]


def summary_metrics(s):
    """The run summary's figures a report keeps (no per-phase timings)."""
    keys = ("steps_planned", "steps_completed", "fell", "fall_time", "fall_reason", "sim_time",
            "wall_time", "distance_walked", "rms_zmp_error_mm", "max_zmp_error_mm",
            "rms_com_error_mm", "max_com_error_mm")
    return {k: s[k] for k in keys if k in s}


def run(ctx) -> Section:
    from .figures import pattern_figure, realized_figure

    steps = STEPS_QUICK if ctx.quick else STEPS_FULL
    on, off = walk_settings(steps, True), walk_settings(steps, False)
    jobs = [Job("walk_on", on, keep_trace=True), Job("walk_off", off, keep_trace=True)]
    out = ctx.campaign.run(jobs, desc="walk")
    s_on, s_off = out["walk_on"].summary, out["walk_off"].summary
    pattern = make_pattern(on)
    trace = read_trace(out["walk_on"].trace_path)

    d = ctx.subdir("walk")
    figs = [pattern_figure(pattern, d / "fig12_pattern.png",
                           title=f"Walking pattern, {steps} steps of 0.265 m / 1.1 s "
                                 f"(as the paper's Fig. 12)"),
            realized_figure(trace, pattern, d / "fig13_realized.png",
                            title="Realized walk, stabilizer on (as the paper's Fig. 13)")]
    trace_off = read_trace(out["walk_off"].trace_path)
    figs.append(realized_figure(trace_off, pattern, d / "realized_stabilizer_off.png",
                                title="Same pattern, stabilizer off (cmd = ref)"))

    gf_on, gf_off = ground_frame_errors(trace, pattern), ground_frame_errors(trace_off, pattern)
    dr_on, dr_off = drift(trace, pattern), drift(trace_off, pattern)
    bounds = sole_bounds_mm()
    v_real, v_pat = mean_speed(trace, pattern), pattern_speed(pattern)
    metrics = {"steps": steps, "stabilizer_on": summary_metrics(s_on),
               "stabilizer_off": summary_metrics(s_off),
               "bounds_mm": bounds, "mean_speed_kmh": 3.6 * v_real,
               "pattern_mean_speed_kmh": 3.6 * v_pat, "fmu_parameters": TRACKING,
               "ground_frame_on": gf_on, "ground_frame_off": gf_off,
               "drift_on": dr_on, "drift_off": dr_off}
    header = ["run", "steps completed", "fell", "ZMP RMS x", "ZMP RMS y", "ZMP max x",
              "ZMP max y", "CoM RMS x", "CoM RMS y", "CoM max x", "CoM max y"]
    table = md_table(header, [_summary_row("stabilizer on", s_on),
                              _summary_row("stabilizer off", s_off)])
    gf_rows = []
    for label, g, dr in (("stabilizer on", gf_on, dr_on), ("stabilizer off", gf_off, dr_off)):
        gf_rows.append([label] + [g[f"{m}_{key}_error_mm"][a] for key in ("zmp", "com")
                                  for m in ("rms", "max") for a in "xy"]
                       + [dr["yaw_deg"], dr["soles_x_mm"], dr["soles_y_mm"]])
    gf_table = md_table(["run", "ZMP RMS x", "ZMP RMS y", "ZMP max x", "ZMP max y",
                         "CoM RMS x", "CoM RMS y", "CoM max x", "CoM max y",
                         "yaw drift at the end [deg]", "soles drift x [mm]",
                         "soles drift y [mm]"], gf_rows)

    findings = []
    if s_on["fell"]:
        findings.append(f"- **The stabilized walk fell** at t = {s_on['fall_time']:.2f} s "
                        f"({s_on['fall_reason']}) after {s_on['steps_completed']} steps.")
    else:
        findings.append(f"- The stabilized walk completes all {s_on['steps_planned']} steps; "
                        f"the paper repeated its walk \"more than five times\" without giving "
                        f"tracking numbers, so the bounds below come from the sole.")
    for key, name in (("zmp", "ZMP"), ("com", "CoM")):
        for a in "xy":
            v, b = s_on[f"rms_{key}_error_mm"][a], bounds[f"{key}_{a}"]
            findings.append(f"- {name} RMS error {a}: {v:.1f} mm, "
                            f"{'within' if v < b else '**beyond**'} the bound {b:.0f} mm.")
    findings.append(
        f"- The robot drifts on the floor: by the end its pelvis heading is "
        f"{dr_on['yaw_deg']:.1f} deg off the pattern's and its soles {dr_on['soles_y_mm']:.0f} mm "
        f"sideways (x {dr_on['soles_x_mm']:.0f} mm). Neither the paper's stabilizer nor this one "
        f"feeds back the heading or the position on the floor (the pattern is followed in the "
        f"ground frame of the support soles), so the world-frame errors of the ground truth "
        f"above grow with the drift. In the ground frame (the FMU's measurement against the "
        f"pattern, second table) the errors are ZMP RMS x/y "
        f"{gf_on['rms_zmp_error_mm']['x']:.1f} / {gf_on['rms_zmp_error_mm']['y']:.1f} mm, CoM "
        f"{gf_on['rms_com_error_mm']['x']:.1f} / {gf_on['rms_com_error_mm']['y']:.1f} mm"
        + (" (within the sole bounds)." if all(
            gf_on[f"rms_{k}_error_mm"][a] < bounds[f"{k}_{a}"] for k in ("zmp", "com")
            for a in "xy") else " (**not all within the sole bounds**)."))
    if s_off["fell"]:
        findings.append(f"- Stabilizer off: falls at t = {s_off['fall_time']:.2f} s "
                        f"({s_off['fall_reason']}) after {s_off['steps_completed']} of "
                        f"{s_off['steps_planned']} steps.")
    else:
        findings.append(f"- Stabilizer off: the open-loop pattern also completes all "
                        f"{s_off['steps_planned']} steps on flat ground (ZMP RMS x/y "
                        f"{s_off['rms_zmp_error_mm']['x']:.1f} / "
                        f"{s_off['rms_zmp_error_mm']['y']:.1f} mm); the stabilizer's benefit "
                        f"shows in the tracking errors and in the disturbance sections.")
    if np.isfinite(v_real):
        findings.append(f"- Mean CoM speed in the middle of the walk: {3.6 * v_real:.3f} km/h "
                        f"(pattern {3.6 * v_pat:.3f} km/h; paper 0.867 km/h).")
    near, away = landing_zmp_error(trace, pattern)
    metrics["zmp_y_rms_mm_after_landing"], metrics["zmp_y_rms_mm_elsewhere"] = near, away
    findings.append(f"- Lateral ZMP error (ground frame) in the {1000 * LANDING_WINDOW:.0f} ms "
                    f"after each "
                    f"landing: RMS {near:.1f} mm, elsewhere {away:.1f} mm (the paper's Fig. 13 "
                    f"shows lateral ZMP fluctuation it attributes to the landing impact).")

    cmds = "\n".join(o.command for o in out.values())
    md = f"""The paper's walking pattern (scenario `walk`): {steps} steps of 0.265 m every 1.1 s on flat
ground, the LIPM tracking controller of eq. 26 with the poles (-13, -3, -omega_c) (`lipm.pole1`,
`lipm.pole2`, `lipm.pole3_is_minus_omega` = true: the FMU defaults, set explicitly), and all
control blocks on; then the same pattern with the stabilizer off (every enable false: cmd.q =
ref.q). Errors in mm, the simulator's CoM and ZMP against the pattern's, world frame, over the
whole run (before a fall).

World frame, the simulator's ground truth (the master's summary):

{table}

Ground frame of the support (the FMU's own measurement est.com / est.zmp against the pattern:
the error the stabilizer regulates, without the robot's drift on the floor), and the drift:

{gf_table}

Bounds (from the sole polygon, see `validation/walk.py`): ZMP RMS x < {bounds['zmp_x']:.0f} mm
(half the sole's length), y < {bounds['zmp_y']:.0f} mm (half its width); CoM RMS < {bounds['com_x']:.0f} mm.

Findings:

{chr(10).join(findings)}

Commands:

```
{cmds}
```
"""
    main_table = [
        ("walk: steps completed, stabilizer on / off",
         f"{s_on['steps_completed']} / {s_off['steps_completed']} of {s_on['steps_planned']}"
         + (f" (off falls at {s_off['fall_time']:.1f} s)" if s_off["fell"] else ""),
         "walks reliably (paper, Fig. 13)"),
        ("walk: ZMP tracking RMS x / y, world [mm]",
         f"{s_on['rms_zmp_error_mm']['x']:.1f} / {s_on['rms_zmp_error_mm']['y']:.1f}",
         f"< {bounds['zmp_x']:.0f} / {bounds['zmp_y']:.0f} (sole)"),
        ("walk: CoM tracking RMS x / y, world [mm]",
         f"{s_on['rms_com_error_mm']['x']:.1f} / {s_on['rms_com_error_mm']['y']:.1f}",
         f"< {bounds['com_x']:.0f} / {bounds['com_y']:.0f} (sole)"),
        ("walk: ground-frame ZMP / CoM tracking RMS x / y [mm]",
         f"{gf_on['rms_zmp_error_mm']['x']:.1f} / {gf_on['rms_zmp_error_mm']['y']:.1f}; "
         f"{gf_on['rms_com_error_mm']['x']:.1f} / {gf_on['rms_com_error_mm']['y']:.1f}",
         f"< {bounds['zmp_x']:.0f} / {bounds['zmp_y']:.0f}; {bounds['com_x']:.0f} (sole)"),
        ("walk: heading drift after the walk [deg]", f"{dr_on['yaw_deg']:.1f}",
         "no feedback on heading (paper neither)"),
    ]
    return Section("Walking (V-A, Figs. 12-13)", md, metrics, figs, main_table)
