"""Outdoor walk (paper V-C, Figs. 17-18): the flat-ground outdoor pattern (0.2 m / 1.2 s) on a
3 degree up-slope and on uneven pavement, the robot knowing nothing of the ground, stabilizer on
and off; then the steepest slope (up and down) and the largest pavement amplitude walked for
10 steps, on and off, by bisection.

Also the helpers the sections ablation and push_recovery share with it: the outdoor pattern's
settings, the terrains, and the text of bisection results (the runs and the bisections
themselves are Campaign.run and Campaign.bisect, which run identical settings once per
`make validate`).
"""
from __future__ import annotations

import math

import numpy as np

from pybullet_host.master import RunSettings, make_pattern
from pybullet_host.terrain import Pavement, Slope

from .campaign import Bisection, Job
from .report import Context, Section, md_table

# --- the terrains of the outdoor experiments --------------------------------------------------

STEPS = 10                 # steps of every outdoor walk (full mode)
QUICK_STEPS = 4
SLOPE_DEG = 3.0            # the paper's slope
SLOPE_START = 0.6          # m: flat ground up to here (3 footsteps), then the slope
QUICK_SLOPE_START = 0.2
# Pavement: smooth bumps of wavelength 0.5 m. Seed 20 puts the two starting feet on
# near-level ground (0.5 degree under the soles at 6 mm): the robot is set down by an operator
# and its estimator starts from a level stance; the test is the walk, not the set-down.
PAVEMENT_WAVELENGTH = 0.5
PAVEMENT_SEED = 20
PAVEMENT_AMP = 0.006       # m: peak height; about 3 degrees of largest inclination on the path
# Bisections (full mode): range and resolution.
SLOPE_RANGE = (0.0, 4.0, 0.5)          # deg
PAVEMENT_RANGE = (0.0, 0.002, 0.00025)   # m


def slope(deg: float, start: float) -> Slope | None:
    if deg == 0.0:
        return None                      # flat ground: one run shared by every search
    return Slope(angle=math.radians(deg), direction=0.0, start=start)


def pavement(amp: float) -> Pavement | None:
    if amp == 0.0:
        return None
    return Pavement(amplitude=amp, wavelength=PAVEMENT_WAVELENGTH, seed=PAVEMENT_SEED)


def walk_settings(on: bool = True, terrain=None, steps: int = STEPS, scenario="outdoor",
                  **kw) -> RunSettings:
    """The outdoor pattern; fall detection at the master's defaults so the printed command
    repeats the run exactly."""
    return RunSettings(scenario=scenario, steps=steps, stabilizer=on, terrain=terrain,
                       progress=False, **kw)


def max_inclination_deg(terrain, steps: int, width: float = 0.14) -> float:
    """Largest surface inclination (deg) on the walking strip (x from -0.1 m to the last
    footstep + 0.2 m, |y| < width)."""
    if terrain is None:
        return 0.0
    x = np.linspace(-0.1, 0.2 * (steps - 1) + 0.2, 2 * 100 * steps // 10 + 101)
    y = np.linspace(-width, width, 29)
    X, Y = np.meshgrid(x, y)
    n = terrain.normal(X, Y)
    return float(np.degrees(np.arccos(np.clip(n[..., 2].min(), -1, 1))))


# --- results of bisections ----------------------------------------------------------------------

LAST_RESULTS: dict = {}      # (quick, search name) -> result, for the ablation's pavement


def walked_all(summary: dict) -> bool:
    return (not summary["fell"]) and summary["steps_completed"] == summary["steps_planned"]


def bisection_outcome(b: Bisection, commands: dict) -> dict:
    """Result, the first value that failed above it, and the decisive commands."""
    ok = sorted(v for v, s, _ in b.trials if s)
    bad = sorted(v for v, s, _ in b.trials if not s)
    res = ok[-1] if ok else None
    fail_above = min((v for v in bad if res is None or v > res), default=None)
    hit_hi = res is not None and abs(res - b.hi) < 1e-12
    return {"result": res, "failed_at": fail_above, "reached_hi": hit_hi,
            "trials": [(v, s) for v, s, _ in b.trials],
            "trial_details": [{"value": v, "survived": s, "steps_completed": x["steps_completed"],
                               "steps_planned": x["steps_planned"], "fell": x["fell"],
                               "fall_time": x["fall_time"]} for v, s, x in b.trials],
            "command_survived": commands.get(res) if res is not None else None,
            "command_failed": commands.get(fail_above) if fail_above is not None else None}


def fmt_result(o: dict, unit: str, scale: float = 1.0, digits: int = 1) -> str:
    if o["result"] is None:
        return "none (fails at the lower end)"
    v = f"{o['result'] * scale:.{digits}f} {unit}"
    return (f">= {v} (range end)" if o["reached_hi"] else v)


def trials_text(o: dict, scale: float = 1.0, fmt: str = "g") -> str:
    """Trials as value + (survived) or value x(steps walked, fall time) (failed)."""
    out = []
    for t in o["trial_details"]:
        v = format(t["value"] * scale, fmt)
        if t["survived"]:
            out.append(f"{v}+")
        else:
            out.append(f"{v}x ({t['steps_completed']} st"
                       + (f", fell {t['fall_time']:.1f} s)" if t["fell"] else ")"))
    return "; ".join(out)


def fell_text(s: dict) -> str:
    return f"yes, {s['fall_time']:.2f} s" if s["fell"] else "no"


def rms(s: dict, what: str, axis: str = "x") -> float:
    v = s.get(what)
    return float(v[axis]) if v else math.nan


# --- the section ---------------------------------------------------------------------------------

def standing_load_split(amplitudes=(0.0, 0.0001, 0.0005, PAVEMENT_AMP)) -> list:
    """Right / left vertical foot force (N, the ankle F/T sensors) right after the plant sets
    the robot down (Plant.stand, its default bent-knee pose) on the box floor and on the
    pavement of each amplitude: how much sub-millimetre unevenness unbalances the stiff sole
    contact before any control acts. A few seconds of physics, no FMU."""
    from pybullet_host.plant import Plant
    from pybullet_host.terrain import Flat
    rows = []
    for a in amplitudes:
        plant = Plant(terrain=pavement(a) or Flat())
        try:
            plant.stand()
            r = plant.read_sensors()
            rows.append((a, float(r.ft_R[2]), float(r.ft_L[2])))
        finally:
            plant.close()
    return rows


def _pitch_stats(trace: dict, pattern) -> dict:
    """Foot pitch control of eq. 17 (ctrl.foot.{R,L}.pitch): its largest magnitude and its mean
    over the samples where that foot is the only support (deg)."""
    t = trace["time"]
    k = np.clip(np.rint(t / pattern.dt).astype(int), 0, len(pattern.time) - 1)
    c = pattern.contact[k]
    out = {}
    for i, side in enumerate(("R", "L")):
        p = np.degrees(trace[f"ctrl.foot.{side}.pitch"])
        single = c[:, i] & ~c[:, 1 - i]
        out[side] = (float(np.max(np.abs(p))) if len(p) else math.nan,
                     float(np.mean(p[single])) if single.any() else math.nan)
    return out


def run(ctx: Context) -> Section:
    from pybullet_host.trace import read_trace

    from .figures import fig18_outdoor

    quick = ctx.quick
    steps = QUICK_STEPS if quick else STEPS
    start = QUICK_SLOPE_START if quick else SLOPE_START
    out_dir = ctx.subdir("outdoor")

    # 1. The Fig. 18 runs: 3 degree slope and the pavement, on and off, traces kept.
    cases = [("slope", f"{SLOPE_DEG:g} deg up-slope from x = {start:g} m", slope(SLOPE_DEG, start)),
             ("pavement", f"pavement, {PAVEMENT_AMP * 1000:g} mm bumps", pavement(PAVEMENT_AMP))]
    jobs = [Job(f"outdoor_{c}_{'on' if on else 'off'}", walk_settings(on, terr, steps), True)
            for c, _, terr in cases for on in (True, False)]
    outs = ctx.campaign.run(jobs, "outdoor walks")
    rows, metrics, traces = [], {"runs": {}}, {}
    for c, label, terr in cases:
        incl = max_inclination_deg(terr, steps)
        for on in (True, False):
            name = f"outdoor_{c}_{'on' if on else 'off'}"
            o = outs[name]
            s = o.summary
            tr = read_trace(o.trace_path)
            pattern = make_pattern(walk_settings(on, terr, steps))
            traces[(c, on)] = (tr, pattern)
            ps = _pitch_stats(tr, pattern)
            rows.append([label, "on" if on else "off", f"{s['steps_completed']}/{s['steps_planned']}",
                         fell_text(s), rms(s, "rms_zmp_error_mm"), rms(s, "rms_com_error_mm"),
                         rms(s, "rms_com_error_mm", "y"), f"{incl:.1f}",
                         f"{ps['R'][1]:+.2f} / {ps['L'][1]:+.2f}" if on else "0 (off)"])
            metrics["runs"][name] = {
                "steps_completed": s["steps_completed"], "steps_planned": s["steps_planned"],
                "fell": s["fell"], "fall_time": s["fall_time"],
                "rms_zmp_error_mm": s.get("rms_zmp_error_mm"),
                "rms_com_error_mm": s.get("rms_com_error_mm"),
                "max_inclination_deg": incl,
                "foot_pitch_ctrl_deg": {side: {"max_abs": v[0], "mean_single_support": v[1]}
                                        for side, v in ps.items()},
                "command": o.command}
    fig = fig18_outdoor(traces, out_dir / "fig18_outdoor.png", slope_start=start,
                        slope_deg=SLOPE_DEG)

    # 2. Bisections: steepest slope up / down, largest pavement amplitude, on and off.
    lo_s, hi_s, res_s = (0.0, 2.0, 1.0) if quick else SLOPE_RANGE
    lo_p, hi_p, res_p = (0.0, 0.001, 0.0005) if quick else PAVEMENT_RANGE
    searches = []
    kinds = [("up", 1.0), ("down", -1.0)] if not quick else [("up", 1.0)]
    for on in (True, False):
        tag = "on" if on else "off"
        for kind, sign in kinds:
            searches.append(Bisection(
                f"slope_{kind}_{tag}",
                lambda v, on=on, sign=sign: Job("", walk_settings(on, slope(sign * v, start), steps)),
                lo_s, hi_s, res_s, survives=walked_all))
        searches.append(Bisection(
            f"pavement_{tag}", lambda v, on=on: Job("", walk_settings(on, pavement(v), steps)),
            lo_p, hi_p, res_p, survives=walked_all))
    ctx.campaign.bisect(searches, "outdoor bisections")
    found = {b.name: bisection_outcome(b, b.commands) for b in searches}
    metrics["bisections"] = found
    LAST_RESULTS[(quick, "pavement_on")] = found["pavement_on"]["result"]

    brow = []
    for kind in [k for k, _ in kinds]:
        on, off = found[f"slope_{kind}_on"], found[f"slope_{kind}_off"]
        brow.append([f"steepest {kind}-slope walked ({steps} steps)", fmt_result(on, "deg"),
                     fmt_result(off, "deg"), f"{res_s:g} deg", trials_text(on),
                     trials_text(off)])
    on, off = found["pavement_on"], found["pavement_off"]
    brow.append([f"largest pavement amplitude walked ({steps} steps)", fmt_result(on, "mm", 1000, 2),
                 fmt_result(off, "mm", 1000, 2), f"{res_p * 1000:g} mm", trials_text(on, 1000),
                 trials_text(off, 1000)])

    def incl_of(o):
        return (max_inclination_deg(pavement(o["result"]), steps)
                if o["result"] not in (None, 0.0) else 0.0)
    metrics["pavement_max_inclination_deg"] = {"on": incl_of(on), "off": incl_of(off)}

    split = standing_load_split()
    metrics["standing_load_split_N"] = {f"{a * 1000:g} mm": {"R": r, "L": l}
                                        for a, r, l in split}
    split_rows = [["box floor (flat)" if a == 0 else f"pavement {a * 1000:g} mm",
                   f"{max_inclination_deg(pavement(a), steps):.2f}", r, l,
                   f"{100 * (r - l) / (r + l):+.0f} %"] for a, r, l in split]
    cmd_lines = []
    for name, o in found.items():
        if o["command_failed"]:
            cmd_lines.append(f"- `{name}` first failure at {o['failed_at']:g}: `{o['command_failed']}`")
        if o["command_survived"]:
            cmd_lines.append(f"- `{name}` survived at {o['result']:g}: `{o['command_survived']}`")

    s_on = outs["outdoor_slope_on"].summary
    s_off = outs["outdoor_slope_off"].summary
    p_on = outs["outdoor_pavement_on"].summary
    p_off = outs["outdoor_pavement_off"].summary
    main = [
        (f"outdoor walk, {SLOPE_DEG:g} deg up-slope, {steps} steps (on / off)",
         f"{s_on['steps_completed']} / {s_off['steps_completed']} steps"
         + "".join(f", {tag} fell at {x['fall_time']:.1f} s" for tag, x in
                   (("on", s_on), ("off", s_off)) if x["fell"]),
         "walked (Fig. 18)"),
        (f"outdoor walk, pavement {PAVEMENT_AMP * 1000:g} mm (~3 deg), {steps} steps (on / off)",
         f"{p_on['steps_completed']} / {p_off['steps_completed']} steps"
         + "".join(f", {tag} fell at {x['fall_time']:.1f} s" for tag, x in
                   (("on", p_on), ("off", p_off)) if x["fell"]), "walked (Figs. 1, 17)"),
        (f"steepest up-slope, {steps} steps (on / off)",
         f"{fmt_result(found['slope_up_on'], 'deg')} / {fmt_result(found['slope_up_off'], 'deg')}",
         ">= 3 deg"),
    ]
    if not quick:
        main.append((f"steepest down-slope, {steps} steps (on / off)",
                     f"{fmt_result(found['slope_down_on'], 'deg')} / "
                     f"{fmt_result(found['slope_down_off'], 'deg')}", "n/a"))
    main.append((f"largest pavement amplitude, {steps} steps (on / off)",
                 f"{fmt_result(on, 'mm', 1000, 2)} / {fmt_result(off, 'mm', 1000, 2)}",
                 "pavement of max 3 deg"))

    findings = _findings(outs, found, steps, start, kinds, res_s)
    from robot_model import load_model
    x_max = load_model().sole.x_max
    fsteps = make_pattern(walk_settings(True, None, steps)).footsteps
    first_on_slope = next((i for i, f in enumerate(fsteps) if f.x + x_max > start), None)
    md = f"""
The outdoor pattern of the paper (scenario `outdoor`: {steps} steps of 0.2 m at 1.2 s, 20 %
double support), generated for flat ground, walked by the PyBullet plant on ground the
controller knows nothing of: a {SLOPE_DEG:g} degree up-slope (`Slope`, flat ground up to
x = {start:g} m, so the first footsteps are on level ground and the slope begins under the
footstep {first_on_slope} (counting the two starting soles as 0 and 1), as the paper's robot met its slope after level
ground) and uneven pavement (`Pavement`, smooth random bumps of {PAVEMENT_WAVELENGTH:g} m
wavelength, seed {PAVEMENT_SEED}, peak height {PAVEMENT_AMP * 1000:g} mm, largest inclination on
the path {max_inclination_deg(pavement(PAVEMENT_AMP), steps):.1f} deg, close to the paper's
"maximum inclination 3 degrees"). Stabilizer on (all four blocks) and off (cmd = ref). Fall
detection at the master's defaults (pelvis below 0.45 m above the ground under it, tilted more
than 0.6 rad, or any link but the soles touching the ground).

Fig. 18(a) counterpart: the sagittal CoM and ZMP (simulator ground truth) against time; Fig.
18(b): the foot pitch control angle of eq. 17 (`ctrl.foot.R.pitch`, `ctrl.foot.L.pitch`). The
last column is the mean pitch control of each foot while it is the only support (deg).

{md_table(["terrain", "stabilizer", "steps", "fell", "ZMP RMS x [mm]", "CoM RMS x [mm]",
           "CoM RMS y [mm]", "max incl. [deg]", "foot pitch ctrl R / L in SS [deg]"], rows)}

Commands:

""" + "\n".join(f"- {r[0]}, {r[1]}: `{outs[j.name].command}`" for r, j in zip(rows, jobs)) + f"""

**Bisections** (survives = no fall and all {steps} steps completed; trials listed as value
and + survived / x failed, with the steps walked and the fall time; the lower end, flat ground, is one run shared by the searches of a
stabilizer setting). Slopes start at x = {start:g} m; the down-slope is the same slope falling
in the walking direction. Pavement: seed {PAVEMENT_SEED}, wavelength {PAVEMENT_WAVELENGTH:g} m;
its largest inclination on the path is {max_inclination_deg(pavement(0.001), steps):.2f} deg per mm
of amplitude.

{md_table(["quantity", "on", "off", "resolution", "trials on", "trials off"], brow)}

Why the pavement is so much harder than the slope in this plant: the soles are held by
position servos on a stiff contact, so a height difference of a fraction of a millimetre
between the soles already unbalances the vertical forces before any control acts. Vertical
force of each foot right after the plant sets the robot down (`Plant.stand`, no FMU):

{md_table(["ground", "max incl. [deg]", "right fz [N]", "left fz [N]", "(R - L) / (R + L)"],
          split_rows)}

Decisive trials (the first failure above the result, and the result itself):

""" + "\n".join(cmd_lines) + f"""

**Findings.**

{findings}
"""
    return Section(title="Outdoor walk: slope and pavement (V-C, Figs. 17-18)", markdown=md,
                   metrics=metrics, figures=[fig], main_table=main)


def _findings(outs, found, steps, start, kinds, res_s) -> str:
    out = []
    s_on, s_off = outs["outdoor_slope_on"].summary, outs["outdoor_slope_off"].summary
    p_on, p_off = outs["outdoor_pavement_on"].summary, outs["outdoor_pavement_off"].summary
    for label, on, off in (("the 3 degree slope", s_on, s_off), ("the pavement", p_on, p_off)):
        def desc(s):
            return (f"walks all {s['steps_planned']} steps" if walked_all(s) else
                    f"falls at t = {s['fall_time']:.2f} s after {s['steps_completed']} steps")
        out.append(f"- On {label} the stabilizer on {desc(on)}; off it {desc(off)}.")
    flat_off = found["slope_up_off"]["trial_details"][0]
    if not flat_off["survived"]:
        out.append(f"- With the stabilizer off the robot does not walk the {steps}-step outdoor "
                   f"pattern even on flat ground ({flat_off['steps_completed']} steps"
                   + (f", falls at {flat_off['fall_time']:.2f} s" if flat_off["fell"] else "")
                   + "): the off searches end at their lower end; the on/off comparison on "
                   "terrain is then in the Fig. 18 runs above (steps walked before the fall).")
    flat_on = found["slope_up_on"]["trial_details"][0]
    if not flat_on["survived"]:
        out.append(f"- With the stabilizer on the robot does not walk {steps} steps of the "
                   f"outdoor pattern on flat ground either ({flat_on['steps_completed']} steps).")
    up_on = found["slope_up_on"]["result"]
    if up_on is None or up_on < SLOPE_DEG:
        out.append(f"- Short of the paper: HRP-4C climbed a 3 degree slope with the flat-ground "
                   f"pattern; here the full stabilizer walks {steps} steps up at most "
                   f"{fmt_result(found['slope_up_on'], 'deg')}. The pattern plans every swing "
                   f"foot to land on z = 0: on an up-slope the foot meets the ground early, "
                   f"toe first, and the stabilizer has no landing or swing-height adaptation; "
                   f"only the foot torque damping (eq. 14-17) turns the sole onto the surface "
                   f"after contact, and the ZMP modification of eq. 26 must absorb the "
                   f"accumulated height error of the support (the CoM height relative to the "
                   f"support grows by tan(slope) x stride each step). The paper names the "
                   f"robot's mechanical compliance as a cause of its ZMP delay; this plant's "
                   f"position servos and sole contact are stiff (see the load split below).")
    else:
        out.append(f"- The full stabilizer climbs the paper's 3 degree slope (steepest "
                   f"{fmt_result(found['slope_up_on'], 'deg')}).")
    r_on, r_off = found["slope_up_on"]["result"], found["slope_up_off"]["result"]
    if r_on is not None and r_off is not None:
        cmp = ("steeper than" if r_on > r_off else "the same as" if r_on == r_off else
               "less steep than")
        out.append(f"- Up-slope: the stabilizer on walks a slope {cmp} off "
                   f"({r_on:g} vs {r_off:g} deg, resolution {res_s:g} deg).")
    pv_on, pv_off = found["pavement_on"]["result"], found["pavement_off"]["result"]
    if pv_on is not None and pv_on * 1000 < 1.0:
        out.append(f"- Far short of the paper on pavement: the full stabilizer walks {steps} "
                   f"steps on bumps of at most {pv_on * 1000:g} mm (the paper's pavement, "
                   f"about {PAVEMENT_AMP * 1000:g} mm here, fells it after "
                   f"{p_on['steps_completed']} steps). The load-split table shows why: the "
                   f"plant's position-held legs on a stiff sole contact turn "
                   f"sub-millimetre unevenness into a large force and torque error at every "
                   f"landing, which the foot force difference and foot torque damping "
                   f"controls do not absorb within the step. The height field's contact itself matters too: at 0.1 mm the feet are "
                   f"more unbalanced than at {PAVEMENT_AMP * 1000:g} mm, far more than the bumps' "
                   f"geometry explains (Bullet's height field is triangles; the box floor "
                   f"gives every sole its four corners).")
    if pv_on is not None and pv_off is not None:
        out.append(f"- Pavement: on {pv_on * 1000:g} mm vs off {pv_off * 1000:g} mm of peak "
                   f"height (paper: a pavement of at most 3 deg inclination, about "
                   f"{PAVEMENT_AMP * 1000:g} mm here).")
    dn = found.get("slope_down_on", {}).get("result")
    if dn is not None:
        out.append(f"- Down-slope: the full stabilizer walks {steps} steps down at most "
                   f"{dn:g} deg (the paper does not report a down-slope).")
    return "\n".join(out)
