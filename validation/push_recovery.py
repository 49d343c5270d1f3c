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

Where the robot standing survives more with the stabilizer off than on, the section tries "on"
with a stiffer ankle (`stiff_ankle_runs`) at off's result and just above it, to measure why.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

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
# Standing, where "off" survives more than "on": "on" again at off's result and at off's first
# failure with the damping gain of eq. 14 of the push's axis (pitch forward and backward, roll
# sideways) times this, an ankle that yields five times slower: whether the yielding ankle is
# what "off" has over "on", and whether a stiffer one gets past "off".
STIFF_ANKLE_FACTOR = 5.0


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


def horizontal(az_deg: float) -> tuple:
    """The unit vector of azimuth `az_deg` (0 forward, 90 left) in the ground plane."""
    a = math.radians(az_deg)
    return (math.cos(a), math.sin(a), 0.0)


def pushes_of(impulse: float, az_deg: float, start: float) -> list:
    """One horizontal push of `impulse` N s over DURATION at the pelvis (none for 0)."""
    if impulse <= 0:
        return []
    return [Push(force=impulse / DURATION, direction=horizontal(az_deg), start=start,
                 duration=DURATION)]


def stand_settings(on: bool, impulse: float, az_deg: float,
                   fmu_parameters: dict | None = None) -> RunSettings:
    return RunSettings(scenario="stand", stabilizer=on,
                       pushes=pushes_of(impulse, az_deg, STAND_PUSH_T),
                       fmu_parameters=dict(fmu_parameters or {}), progress=False)


def damping_gain_of(az_deg: float) -> str:
    """The foot damping gain (eq. 16-17) that a push of azimuth az_deg loads: pitch for a push
    closer to the x axis, roll for one closer to y."""
    a = math.radians(az_deg)
    return "D_pitch" if abs(math.cos(a)) >= abs(math.sin(a)) else "D_roll"


def stiff_ankle_runs(ctx: Context, weaker: list, found: dict, az_of: dict) -> dict:
    """For each standing direction where off survives more than on: on with the push axis's
    damping gain times STIFF_ANKLE_FACTOR, at off's result and at off's first failure above it.
    {key: {"parameter", "default", "value", "impulses", "runs": [{"impulse_Ns", "fell",
    "command"}]}}."""
    from .step_response import foot_damping_defaults
    if not weaker:
        return {}
    defaults = foot_damping_defaults(ctx.fmu_path)
    jobs, plan = [], {}
    for key in weaker:
        gain = damping_gain_of(az_of[key])
        value = STIFF_ANKLE_FACTOR * defaults[gain]
        off = found[f"push_{key}_off"]
        impulses = [v for v in (off["result"], off["failed_at"]) if v is not None]
        plan[key] = {"parameter": f"foot_damping.{gain}", "default": defaults[gain],
                     "value": value, "impulses": impulses}
        for J in impulses:
            jobs.append(Job(f"push_{key}_stiff_ankle_{J:g}",
                            stand_settings(True, J, az_of[key], {f"foot_damping.{gain}": value})))
    outs = ctx.campaign.run(jobs, "push, stiff ankle")
    for key, p in plan.items():
        p["runs"] = [{"impulse_Ns": J, "fell": bool(o.summary["fell"]), "command": o.command}
                     for J in p["impulses"] for o in [outs[f"push_{key}_stiff_ankle_{J:g}"]]]
    return plan


def walk_push_time(pattern):
    """The middle of the pushed single support (step WALK_PUSH_STEP, the right foot supports)
    and its support."""
    ss = [ph for ph in pattern.plan.phases if ph.kind == "SS"]
    ph = ss[WALK_PUSH_STEP - 1]
    t = 0.5 * (ph.k_start + ph.k_end) * pattern.dt
    support = [i for i, k in enumerate(ph.stance) if k >= 0][0]
    return t, ph.stance[support], ("R", "L")[support]


def walk_settings(on: bool, impulse: float, phase: float, az_deg: float, **kw) -> RunSettings:
    """The walking push of `impulse` N s at `phase` of single support WALK_PUSH_STEP (none for 0);
    kw: other RunSettings (the plant sensitivity's plant profile and bush)."""
    pushes = [] if impulse <= 0 else [
        GaitPush(force=impulse / DURATION, direction=horizontal(az_deg), step=WALK_PUSH_STEP,
                 phase=phase, duration=DURATION)]
    return od.walk_settings(on, None, WALK_STEPS, pushes=pushes, **kw)


@dataclass(frozen=True)
class WalkingPush:
    """The walking push's geometry: the pattern, the middle of the pushed single support (its
    time, the support's footstep index and side), the CoM ground projection there, the push's
    azimuth (outward of the support foot), the distance d to that sole's edge, and the bound."""
    pattern: object
    t_push: float
    footstep: int
    side: str
    com: np.ndarray
    azimuth_deg: float
    d: float
    bound: float


def walking_push() -> WalkingPush:
    """The walking push of this section, and its capture-point bound m omega d."""
    model = load_model()
    walk_p = make_pattern(od.walk_settings(True, None, WALK_STEPS))
    t_push, fs_idx, side = walk_push_time(walk_p)
    c_walk = walk_p.com[int(round(t_push / walk_p.dt)), :2]
    az = -90.0 if side == "R" else 90.0
    d = edge_distance(sole_corners(walk_p.footsteps[fs_idx], model.sole), c_walk,
                      np.array(horizontal(az)[:2]))
    omega = math.sqrt(GRAVITY / walk_p.z_c)
    return WalkingPush(walk_p, t_push, fs_idx, side, c_walk, az, d, model.mass * omega * d)


def bisection_range(bound: float, levels: int) -> tuple[float, float]:
    """[0, hi] and the resolution of a push bisection: hi = HI_FACTOR x bound rounded up to
    whole N s, in 2**levels intervals."""
    hi = float(math.ceil(HI_FACTOR * bound))
    return hi, hi / 2 ** levels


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
    wp = walking_push()
    walk_p, t_push, fs_idx, side, c_walk, az_walk = (wp.pattern, wp.t_push, wp.footstep,
                                                     wp.side, wp.com, wp.azimuth_deg)

    phases = QUICK_WALK_PHASES if quick else WALK_PHASES
    cases = []   # (key, label, az, d, make(on, J, start index))
    for key, (label, az) in DIRECTIONS.items():
        u = np.array(horizontal(az)[:2])
        d = edge_distance(poly_stand, c_stand, u)
        cases.append((f"stand_{key}", f"standing, {label}", az, d,
                      lambda on, J, k, az=az: stand_settings(on, J, az)))
    d_walk = wp.d
    cases.append(("walk_side", f"walking, sideways ({'right' if side == 'R' else 'left'}, "
                               f"outward of the {side} support foot, at "
                               f"{', '.join(f'{p:g}' for p in phases)} of its single support, "
                               f"the middle at t = {t_push:.2f} s)",
                  az_walk, d_walk, lambda on, J, k: walk_settings(on, J, phases[k], az_walk)))
    if quick:
        cases = [c for c in cases if c[0] in ("stand_forward", "walk_side")]

    searches, bounds = [], {}
    for key, label, az, d, make in cases:
        bound = wp.bound if key == "walk_side" else m * omega * d
        bounds[key] = (d, bound)
        hi, res = bisection_range(bound, levels)
        walking = key.startswith("walk")
        starts = len(phases) if walking else 1
        for on in (True, False):
            survives = od.walked_all if walking else (lambda s: not s["fell"])
            searches.append(Bisection(f"push_{key}_{'on' if on else 'off'}",
                                      lambda J, k=0, make=make, on=on: Job("", make(on, J, k)),
                                      0.0, hi, res, survives=survives, starts=starts,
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
    stiff = stiff_ankle_runs(ctx, weaker, found, {key: az for key, _, az, *_ in cases})
    metrics["stiff_ankle"] = stiff
    if weaker:
        findings.append(f"- Standing, the stabilizer on survives less than off "
                        f"({', '.join(weaker)}): off, the position-held robot tips onto its "
                        "sole edge as one rigid body and comes back; on, the foot torque "
                        "damping of eq. 14-17 yields the ankles to the measured torque, so the "
                        "feet stay flat and the body pivots at the ankles, its CoM passing the "
                        "edge.")
    for key, p in stiff.items():
        off = found[f"push_{key}_off"]
        survived = {r["impulse_Ns"]: not r["fell"] for r in p["runs"]}
        runs = "; ".join(f"{J:.3g} N s {'survives' if ok else 'falls'}"
                         for J, ok in survived.items())
        if survived.get(off["failed_at"]):
            why = ("a stiffer ankle gets past off: the default gain, chosen on the walking "
                   "terrain, gives this much standing push away")
        elif survived.get(off["result"]):
            why = ("the yielding ankle is what off has over on, and a stiffer ankle gets on "
                   "what off has, no more: the limit is the robot tipping over its sole edge")
        else:
            why = "a stiffer ankle does not get on what off has: the yield is not all of it"
        findings.append(f"- {key}, with `{p['parameter']}` x {STIFF_ANKLE_FACTOR:g} "
                        f"({p['value']:g} instead of {p['default']:g} N m s/rad), on: {runs} "
                        f"(off survives {off['result']:.3g}): {why}.")
        for r in p["runs"]:
            cmd_lines.append(f"- `push_{key}_stiff_ankle` at {r['impulse_Ns']:.3g} N s "
                             f"({'fell' if r['fell'] else 'survived'}): `{r['command']}`")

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
that walked (k/n) walking. Where off survives more than on standing, on runs again at off's
result and at off's first failure with the foot damping gain of the push's axis (eq. 16-17:
`D_pitch` forward and backward, `D_roll` sideways) times {STIFF_ANKLE_FACTOR:g}: the "stiff
ankle" runs of the findings.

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

Decisive trials (the first failure above the result, and the result), and the stiff-ankle
runs:

""" + "\n".join(cmd_lines) + """

**Findings.**

""" + "\n".join(findings) + "\n"
    return Section(title="Push recovery against the capture-point bound", markdown=md,
                   metrics=metrics, main_table=main)
