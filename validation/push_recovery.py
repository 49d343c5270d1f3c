"""Push recovery: the largest impulse (0.1 s pushes at the pelvis) the robot survives standing
in double support (forward, backward, sideways) and walking (sideways, outward of the support
foot at five phases of a single support), by bisection, with the stabilizer on and off, against
the capture-point bound m * omega * d.

The bound: a LIPM of mass m and natural frequency omega = sqrt(g / z_c) starting at rest with
its CoM ground projection a distance d inside the support polygon edge, given the velocity
v = J / m by an impulse J, keeps its capture point x + v / omega inside the polygon (can be
stopped with the ZMP inside it, without stepping) iff J <= m omega d. The robot cannot step
(its pattern is fixed), so m omega d is what any ankle/ZMP strategy can reach; angular momentum
(hip/chest strategy) and the push acting at the pelvis instead of the CoM shift it somewhat.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.spatial import ConvexHull

from pybullet_host.disturbances import GaitPush, Push
from pybullet_host.master import RunSettings, make_pattern
from robot_model import load_model

from . import outdoor as od
from .campaign import Bisection, Job
from .report import Context, Section, md_table

GRAVITY = 9.81
DURATION = 0.1            # s, every push
STAND_PUSH_T = 1.0        # s after the start of the stand scenario (it stands 5 s)
WALK_STEPS = 3            # outdoor pattern; the push in the 2nd single support (the R foot)
WALK_PUSH_STEP = 2
# Walking, each impulse is tried at five phases of that single support (its start, as a share
# of the single support) and counts as survived when four of them walk: the outcome depends on
# where in the step the push comes. The bound is taken at the middle (0.5).
WALK_PHASES = (0.3, 0.4, 0.5, 0.6, 0.7)
WALK_NEEDED = 4
QUICK_WALK_PHASES = (0.5,)
# Standing pushes: key -> (label, azimuth deg). All four: the stance is symmetric but the
# robot's mass distribution and the terrain's contact need not be.
DIRECTIONS = {"forward": ("forward", 0.0), "backward": ("backward", 180.0),
              "left": ("sideways (left)", 90.0), "right": ("sideways (right)", -90.0)}
# Ranges as multiples of the bound: [0, HI_FACTOR * bound] in 2**LEVELS intervals.
HI_FACTOR = 1.35
LEVELS = 4                # 16 intervals: about 1 N s standing forward, 0.9 N s walking
QUICK_LEVELS = 1


def sole_corners(fs, sole):
    ys = (-sole.y_inner, sole.y_outer) if fs.side == "L" else (-sole.y_outer, sole.y_inner)
    c = np.array([[sole.x_min, ys[0]], [sole.x_max, ys[0]], [sole.x_max, ys[1]],
                  [sole.x_min, ys[1]]])
    cs, sn = math.cos(fs.yaw), math.sin(fs.yaw)
    return c @ np.array([[cs, sn], [-sn, cs]]) + np.array([fs.x, fs.y])


def edge_distance(points: np.ndarray, c: np.ndarray, u: np.ndarray) -> float:
    """Distance from c along the unit vector u to the boundary of the convex hull of points."""
    hull = ConvexHull(points)
    best = math.inf
    for a0, a1, b in hull.equations:          # a . x + b <= 0 inside
        au = a0 * u[0] + a1 * u[1]
        if au > 1e-12:
            best = min(best, -(a0 * c[0] + a1 * c[1] + b) / au)
    return best


def pushes_of(impulse: float, az_deg: float, start: float) -> list:
    """One horizontal push of `impulse` N s over DURATION at the pelvis (none for 0)."""
    if impulse <= 0:
        return []
    a = math.radians(az_deg)
    return [Push(force=impulse / DURATION, direction=(math.cos(a), math.sin(a), 0.0),
                 start=start, duration=DURATION)]


def stand_settings(on: bool, impulse: float, az_deg: float) -> RunSettings:
    return RunSettings(scenario="stand", stabilizer=on,
                       pushes=pushes_of(impulse, az_deg, STAND_PUSH_T), progress=False)


def walk_push_time(pattern):
    """The middle of the second single support (the right foot supports) and its support."""
    ss = [ph for ph in pattern.plan.phases if ph.kind == "SS"]
    ph = ss[1]
    t = 0.5 * (ph.k_start + ph.k_end) * pattern.dt
    support = [i for i, k in enumerate(ph.stance) if k >= 0][0]
    return t, ph.stance[support], ("R", "L")[support]


def walk_settings(on: bool, impulse: float, phase: float, az_deg: float, **kw) -> RunSettings:
    """The walking push of `impulse` N s at `phase` of the second single support (none for 0);
    kw: other RunSettings (the plant sensitivity's plant profile and bush)."""
    a = math.radians(az_deg)
    pushes = [] if impulse <= 0 else [
        GaitPush(force=impulse / DURATION, direction=(math.cos(a), math.sin(a), 0.0),
                 step=WALK_PUSH_STEP, phase=phase, duration=DURATION)]
    return od.walk_settings(on, None, WALK_STEPS, pushes=pushes, **kw)


def run(ctx: Context) -> Section:
    quick = ctx.quick
    levels = QUICK_LEVELS if quick else LEVELS
    model = load_model()
    m, sole = model.mass, model.sole

    # Standing: the stand pattern's CoM and both soles.
    stand_p = make_pattern(RunSettings(scenario="stand"))
    k = int(round(STAND_PUSH_T / stand_p.dt))
    c_stand = stand_p.com[k, :2]
    omega = math.sqrt(GRAVITY / stand_p.z_c)
    poly_stand = np.vstack([sole_corners(f, sole) for f in stand_p.footsteps[:2]])
    # Walking: the right sole alone, the push outward (to the right).
    walk_p = make_pattern(od.walk_settings(True, None, WALK_STEPS))
    t_push, fs_idx, side = walk_push_time(walk_p)
    kw = int(round(t_push / walk_p.dt))
    c_walk = walk_p.com[kw, :2]
    az_walk = -90.0 if side == "R" else 90.0
    poly_walk = sole_corners(walk_p.footsteps[fs_idx], sole)

    phases = QUICK_WALK_PHASES if quick else WALK_PHASES
    cases = []   # (key, label, az, d, make(on, J, start index))
    for key, (label, az) in DIRECTIONS.items():
        u = np.array([math.cos(math.radians(az)), math.sin(math.radians(az))])
        d = edge_distance(poly_stand, c_stand, u)
        cases.append((f"stand_{key}", f"standing, {label}", az, d,
                      lambda on, J, k, az=az: stand_settings(on, J, az)))
    u = np.array([0.0, -1.0 if side == "R" else 1.0])
    d_walk = edge_distance(poly_walk, c_walk, u)
    cases.append(("walk_side", f"walking, sideways ({'right' if side == 'R' else 'left'}, "
                               f"outward of the {side} support foot, at "
                               f"{', '.join(f'{p:g}' for p in phases)} of its single support, "
                               f"the middle at t = {t_push:.2f} s)",
                  az_walk, d_walk, lambda on, J, k: walk_settings(on, J, phases[k], az_walk)))
    if quick:
        cases = [c for c in cases if c[0] in ("stand_forward", "walk_side")]

    searches, bounds = [], {}
    for key, label, az, d, make in cases:
        bound = m * omega * d
        bounds[key] = (d, bound)
        hi = math.ceil(HI_FACTOR * bound)
        res = hi / 2 ** levels
        walking = key.startswith("walk")
        starts = len(phases) if walking else 1
        for on in (True, False):
            survives = od.walked_all if walking else (lambda s: not s["fell"])
            searches.append(Bisection(f"push_{key}_{'on' if on else 'off'}",
                                      lambda J, k=0, make=make, on=on: Job("", make(on, J, k)),
                                      0.0, float(hi), res, survives=survives, starts=starts,
                                      needed=min(WALK_NEEDED, starts) if walking else None))
    ctx.campaign.bisect(searches, "push bisections")
    found = {b.name: dict(od.bisection_outcome(b, b.commands), resolution=b.resolution)
             for b in searches}
    res_of = {b.name: b.resolution for b in searches}

    rows, metrics, main, cmd_lines = [], {"bisections": found, "bound": {}}, [], []
    for key, label, az, d, _ in cases:
        bound = bounds[key][1]
        on, off = found[f"push_{key}_on"], found[f"push_{key}_off"]
        r = res_of[f"push_{key}_on"]
        rows.append([label, f"{d * 1000:.0f}", f"{bound:.1f}", od.fmt_result(on, "N s"),
                     od.fmt_result(off, "N s"),
                     f"{on['result'] / bound:.2f}" if on["result"] is not None else "n/a",
                     f"{r:.2f}",
                     od.trials_text(on, 1.0, ".3g"), od.trials_text(off, 1.0, ".3g")])
        metrics["bound"][key] = {"d_m": d, "bound_Ns": bound, "azimuth_deg": az}
        short = label if key.startswith("stand") else "walking, sideways in single support"
        main.append((f"largest push impulse, {short} (on / off)",
                     f"{od.fmt_result(on, 'N s')} / {od.fmt_result(off, 'N s')}",
                     f"bound m omega d = {bound:.1f} N s"))
        for tag, o in (("on", on), ("off", off)):
            name = f"push_{key}_{tag}"
            if o["command_failed"]:
                cmd_lines.append(f"- `{name}` first failure at {o['failed_at']:.3g} N s: "
                                 f"`{o['command_failed']}`")
            if o["command_survived"]:
                cmd_lines.append(f"- `{name}` survived {o['result']:.3g} N s: "
                                 f"`{o['command_survived']}`")

    findings = []
    for key, label, az, d, _ in cases:
        bound = bounds[key][1]
        on, off = found[f"push_{key}_on"]["result"], found[f"push_{key}_off"]["result"]
        if on is None or off is None:
            failing = " and ".join(t for t, v in (("on", on), ("off", off)) if v is None)
            findings.append(f"- {label}: the unpushed run already fails with the stabilizer "
                            f"{failing}" + ("" if on is None else
                                            f"; on survives {on:.3g} N s = {on / bound:.0%} "
                                            "of the bound") + ".")
            continue
        ratio = on / bound
        gain = ("more than" if on > off else "the same as" if on == off else "less than")
        findings.append(f"- {label}: on {on:.3g} N s = {ratio:.0%} of the bound "
                        f"{bound:.1f} N s; off {off:.3g} N s ({gain} off).")
    below = [key for key, *_ in cases
             if found[f"push_{key}_on"]["result"] is not None
             and found[f"push_{key}_on"]["result"] < bounds[key][1]]
    if below:
        findings.append(
        f"- Why below the bound ({', '.join(below)}): the bound assumes the ZMP jumps to the polygon edge at the "
        "instant of the push; here the ZMP follows the modified reference p^{d*} with the "
        "delay T_p of eq. 22 through the foot damping control, and p^{d*} reacts to the "
        "estimated CoM velocity (filtered 40 ms). Walking, the bound counts a recovery over "
        "the current support foot, while the fixed pattern lands the other foot and shifts "
        "the weight onto it on schedule: the CoM, pushed outward of the support foot, must "
        "then travel further to the new support, and the robot falls in the following steps, "
        "not over the pushed foot.")
    above = [key for key, *_ in cases
             if found[f"push_{key}_on"]["result"] is not None
             and found[f"push_{key}_on"]["result"] >= bounds[key][1]]
    if above:
        findings.append(f"- At or above the bound ({', '.join(above)}): the bound treats the "
                        "push as an instantaneous impulse on a lossless point-mass LIPM. The "
                        "robot is a rigid body with rotational inertia about its CoM, which "
                        "raises the impulse it can take before its CoM passes over the sole "
                        "edge, and the rubber soles and the servos' compliance dissipate part of "
                        "the energy during the 0.1 s push and the tipping that follows.")
    weaker = [key for key, *_ in cases if key.startswith("stand")
              and found[f"push_{key}_on"]["result"] is not None
              and found[f"push_{key}_off"]["result"] is not None
              and found[f"push_{key}_on"]["result"] < found[f"push_{key}_off"]["result"]]
    same = [key for key, *_ in cases
            if found[f"push_{key}_on"]["result"] is not None
            and found[f"push_{key}_on"]["result"] == found[f"push_{key}_off"]["result"]]
    if same:
        findings.append(f"- The stabilizer does not raise the impulse survived ({', '.join(same)}: "
                        "on = off at this resolution). Standing, the position-servoed robot "
                        "(off) already holds its soles flat as long as the ZMP stays inside, "
                        "and the largest push is then set by the CoM passing over the sole "
                        "edge, which no ankle torque can prevent; the LIPM tracking of eq. 26 "
                        "moves the ZMP reference, but its ZMP is already at the edge.")
    if weaker:
        findings.append(f"- Standing, the stabilizer on survives less than off "
                        f"({', '.join(weaker)}): the foot torque damping of eq. 14-17 yields "
                        "the feet to the measured torque (a compliant ankle), and the force "
                        "difference control of eq. 18-21 lowers the loaded leg, so the body "
                        "tilts further before the controller pushes back than the stiff "
                        "position-held robot does.")

    md = f"""
Pushes of {DURATION:g} s at the pelvis origin (link BODY), horizontal. Standing: scenario
`stand` (5 s in double support), the push at t = {STAND_PUSH_T:g} s; survives = no fall.
Walking: the outdoor pattern with {WALK_STEPS} steps on flat ground, the push in the second
single support (the {side} foot supporting), outward, starting at
{", ".join(f"{p:g}" for p in phases)} of that single support (the middle at t = {t_push:.2f} s);
survives = no fall and all steps completed, from at least {min(WALK_NEEDED, len(phases))} of
these {len(phases)} phases. Bisection over [0, {HI_FACTOR:g} x bound] in {2 ** levels}
intervals; trials listed as impulse + survived / x failed, with the steps walked and the fall
time standing (the zero-impulse run is shared by the standing directions), with the phases
that walked (k/n) walking.

The bound m omega d: m = {m:.2f} kg (`load_model().mass`), omega = sqrt(g / z_c) =
{omega:.3f} 1/s with z_c = {stand_p.z_c:g} m (the pattern's CoM height, `lipm.z_c`), d = the
distance from the pattern's CoM ground projection at the push to the support polygon edge in
the push direction. The support polygon: the convex hull of the sole rectangles of
`robot_model` (x from {sole.x_min:g} to {sole.x_max:g} m about the sole origin, {sole.y_inner:g} m
inward and {sole.y_outer:g} m outward), the soles {model.hip_distance:g} m apart (the hip
distance): both soles standing, the {side} sole alone walking. CoM at the push: standing
({c_stand[0]:.3f}, {c_stand[1]:.3f}) m; walking ({c_walk[0]:.3f}, {c_walk[1]:.3f}) m, the
{side} sole centred at y = {walk_p.footsteps[fs_idx].y:g} m.

{md_table(["push", "d [mm]", "bound m omega d [N s]", "largest survived, on", "off",
           "on / bound", "resolution [N s]", "trials on", "trials off"], rows)}

Decisive trials (the first failure above the result, and the result):

""" + "\n".join(cmd_lines) + """

**Findings.**

""" + "\n".join(findings) + "\n"
    return Section(title="Push recovery against the capture-point bound", markdown=md,
                   metrics=metrics, main_table=main)
