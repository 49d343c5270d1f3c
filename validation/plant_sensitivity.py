"""Plant sensitivity: how much the outdoor and push results depend on the plant model. The foot
bush stiffness (roll, pitch and vertical together) scaled by 0.5, 1, 2 and 5, and the rigid
profile (no bush: the plant of the first releases), each with the stabilizer on: flat ground
once, and three bisections, each value tried from five start positions and counted as walked
when at least four of them walk (outcomes flip between neighbouring settings, so a bracket
from one start would be a lucky or an unlucky run):

- the steepest up-slope, from x = 1 m + the outdoor section's start offsets;
- the largest height amplitude of the outdoor section's tile pavement (3 degrees maximum
  inclination, seed = start index);
- the largest sideways push in single support, the push section's walking push (outward of
  the right support foot, 0.1 s at the pelvis) at five phases of that single support.

A result that holds for one plant setting only is shown here with its sensitivity
(pybullet_host/plant_description.py gives the figures and their sources; none is tuned to the
controller)."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Callable

from pybullet_host.foot_compliance import stable_physics_dt
from pybullet_host.plant_description import plant_description

from . import outdoor as od
from . import push_recovery as pr
from .campaign import Bisection, Job
from .report import Context, Section, md_table

# (key, label, profile, bush scale)
PLANTS = [
    ("bush_x0.5", "compliant, bush x 0.5", "compliant", 0.5),
    ("bush_x1", "compliant (default)", "compliant", 1.0),
    ("bush_x2", "compliant, bush x 2", "compliant", 2.0),
    ("bush_x5", "compliant, bush x 5", "compliant", 5.0),
    ("rigid", "rigid (no bush)", "rigid", 1.0),
]
QUICK_PLANTS = ("bush_x1", "rigid")
NEEDED = 4                      # of od.OFFSETS = 5 starts
PUSH_AZIMUTH = -90.0            # the push section's walking push: outward of the R support foot


@dataclass(frozen=True)
class Search:
    """One bisection of the table: name, column label, unit, the value's scale for printing,
    the range and resolution, and the run of (plant settings, value, start index)."""
    name: str
    label: str
    unit: str
    scale: float
    hi: float
    resolution: float
    settings: Callable


def _up_slope(kw, deg, k, start, steps):
    return od.walk_settings(True, od.slope(deg, start + od.OFFSET_STEP * k), steps, **kw)


def _tiles(kw, amp, k, start, steps):
    return od.walk_settings(True, od.pavement(amp, seed=k, start=start + od.OFFSET_STEP * k),
                            steps, **kw)


def _walk_push(kw, impulse, k, start, steps):
    return pr.walk_settings(True, impulse, pr.WALK_PHASES[k], PUSH_AZIMUTH, **kw)


# Ranges: the default plant walks 6 deg and +-6 mm tiles (outdoor section); each range runs
# well past that, in 8 intervals. The push's is the push section's (HI_FACTOR x the walking
# push's capture-point bound) in 8 of its 16 intervals, so that the default plant's trials are
# the push section's own.
PUSH_LEVELS = 3


@lru_cache(maxsize=1)
def search_table() -> tuple:
    """The section's three searches (the push range needs the walking pattern: built once)."""
    push_hi, push_res = pr.bisection_range(pr.walking_push().bound, PUSH_LEVELS)
    return (
        Search("slope", "steepest up-slope [deg]", "deg", 1.0, 12.0, 1.5, _up_slope),
        Search("tiles", f"largest tile amplitude, max {od.TILE_INCLINATION_DEG:g} deg [mm]",
               "mm", 1000.0, 0.016, 0.002, _tiles),
        Search("push", "largest walking side push [N s]", "N s", 1.0, push_hi, push_res,
               _walk_push),
    )


QUICK_SEARCHES = ("slope",)


def run(ctx: Context) -> Section:
    quick = ctx.quick
    steps = od.QUICK_STEPS if quick else od.STEPS
    start = od.QUICK_SLOPE_START if quick else od.SLOPE_START
    starts = 1 if quick else od.OFFSETS
    needed = 1 if quick else NEEDED
    plants = [p for p in PLANTS if not quick or p[0] in QUICK_PLANTS]
    searches = [s for s in search_table() if not quick or s.name in QUICK_SEARCHES]
    flats, bisections, dts = [], {}, {}
    for key, _, profile, scale in plants:
        dts[key] = dt = stable_physics_dt(plant_description(profile, scale))
        kw = dict(plant=profile, bush_scale=scale, physics_dt=dt)
        flats.append(Job(f"sensitivity_{key}_flat", od.walk_settings(True, None, steps, **kw)))
        for s in searches:
            hi = s.resolution if quick else s.hi     # quick: the lower end and one value
            bisections[(key, s.name)] = Bisection(
                f"sensitivity_{key}_{s.name}",
                lambda v, k=0, s=s, kw=kw: Job("", s.settings(kw, v, k, start, steps)),
                0.0, hi, s.resolution, survives=od.walked_all, starts=starts, needed=needed)
    outs = ctx.campaign.run(flats, "plant sensitivity, flat")
    ctx.campaign.bisect(list(bisections.values()), "plant sensitivity bisections")
    found = {k: od.bisection_outcome(b, b.commands) for k, b in bisections.items()}

    rows, trial_rows, metrics, main = [], [], {}, []
    for (key, label, profile, scale), flat_job in zip(plants, flats):
        flat = outs[flat_job.name].summary
        walked = od.walked_all(flat)
        m = {"profile": profile, "bush_scale": scale, "physics_dt_s": dts[key],
             "flat": {"walked": walked, "steps": flat["steps_completed"],
                      "rms_zmp_error_mm": flat.get("rms_zmp_error_mm"),
                      "command": outs[flat_job.name].command}}
        cells = [label, f"{1000 * dts[key]:g}",
                 "yes" if walked else f"no ({flat['steps_completed']})",
                 f"{od.rms(flat, 'rms_zmp_error_mm'):.0f} / "
                 f"{od.rms(flat, 'rms_zmp_error_mm', 'y'):.0f}" if walked else "-"]
        for s in searches:
            o = found[(key, s.name)]
            m[s.name] = dict(o, resolution=bisections[(key, s.name)].resolution)
            cells.append(_value_text(o, s))
            trial_rows.append([label, s.name, od.trials_text(o, s.scale, ".3g")])
        rows.append(cells)
        metrics[key] = m
        main.append((f"plant sensitivity, {label}: "
                     + " / ".join(s.label.split(" [")[0] for s in searches),
                     " / ".join(_value_text(found[(key, s.name)], s) for s in searches),
                     "n/a (how much results depend on the plant)"))

    commands = []
    for key, *_ in plants:
        for s in searches:
            o = found[(key, s.name)]
            for what, cmd in (("first failure", o["command_failed"]),
                              ("largest walked", o["command_survived"])):
                if cmd:
                    commands.append(f"- {key}, {s.name}, {what} (start 0): `{cmd}`")
    ranges = "; ".join(f"{s.name} [0, {s.hi * s.scale:g}] {s.unit} in steps of "
                       f"{s.resolution * s.scale:g}" for s in searches)
    md = f"""
The stabilizer (defaults) with the plant's foot bush stiffness (`--bush-scale`: roll, pitch
and vertical stiffness together) scaled, and on the rigid profile (`--plant rigid`). Flat
ground once: the outdoor pattern ({steps} steps of 0.2 m / 1.2 s; ZMP RMS x / y, mm, ground
truth against the pattern). Then three bisections per plant, each value tried from {starts}
start positions and counted as walked when at least {needed} of them walk all steps: the
steepest up-slope (from x = {start:g} m + {od.OFFSET_STEP:g} m per start, as the outdoor
section), the largest height amplitude of its tile pavement (seed = start index), and the
largest sideways push in the second single support of a {pr.WALK_STEPS}-step walk (outward of
the R support foot, {pr.DURATION:g} s at the pelvis, starting at
{", ".join(f"{p:g}" for p in pr.WALK_PHASES[:starts])} of that single support, as the push
section). Ranges: {ranges}; a result is the largest value walked, to that resolution.
The physics step is 1 ms, or the shorter step a stiffer bush needs: PyBullet integrates the
bush's vertical spring explicitly on the 0.42 kg below it, which diverges at 1 ms beyond about
2.2 times the default stiffness (`Bush.explicit_decay`: the plant refuses such a step rather
than simulate a foot that flies apart when it lifts).

{md_table(["plant", "physics step [ms]", "flat walked", "flat ZMP RMS x / y [mm]"]
          + [s.label for s in searches], rows)}

Trials (value, + walked / x not, with the starts that walked). The lower end of the slope and
push searches is flat ground, that of the tile search tiles tilted up to
{od.TILE_INCLINATION_DEG:g} deg with no height amplitude:

{md_table(["plant", "search", "trials"], trial_rows)}

Commands (the first start of each decisive trial; the others differ in the terrain's start
and seed, or the push's phase):

""" + "\n".join(commands) + "\n"
    metrics["searches"] = {s.name: {"label": s.label, "unit": s.unit, "hi": s.hi * s.scale,
                                    "resolution": s.resolution * s.scale} for s in searches}
    metrics["starts"], metrics["needed"] = starts, needed
    return Section(title="Plant sensitivity (foot bush stiffness, rigid profile)", markdown=md,
                   metrics=metrics, main_table=main)


def _value_text(o: dict, s: Search) -> str:
    """The largest value walked ("none": the lower end fails; ">=": the range's end walks)."""
    if o["result"] is None:
        return "none"
    v = f"{o['result'] * s.scale:.{1 if s.scale == 1.0 else 0}f}"
    return f">= {v}" if o["reached_hi"] else v
