"""Plant sensitivity: how much the outdoor results depend on the plant model. The foot bush
stiffness (roll, pitch and vertical together) scaled by 0.5, 1, 2 and 5, and the rigid profile
(no bush: the plant of the first releases), each walking the outdoor section's 3 degree
up-slope and +-3 mm tile pavement from its five start positions, stabilizer on; plus flat
ground. A result that holds for one plant setting only is shown here with its sensitivity
(pybullet_host/plant_description.py gives the figures and their sources; none is tuned to the
controller)."""
from __future__ import annotations

import numpy as np

from pybullet_host.foot_compliance import stable_physics_dt
from pybullet_host.plant_description import plant_description

from . import outdoor as od
from .campaign import Job
from .report import Context, Section, md_table
from .statistics import proportion

# (key, label, profile, bush scale)
PLANTS = [
    ("bush_x0.5", "compliant, bush x 0.5", "compliant", 0.5),
    ("bush_x1", "compliant (default)", "compliant", 1.0),
    ("bush_x2", "compliant, bush x 2", "compliant", 2.0),
    ("bush_x5", "compliant, bush x 5", "compliant", 5.0),
    ("rigid", "rigid (no bush)", "rigid", 1.0),
]
CLASSES = ("up3", "tiles3")
QUICK_PLANTS = ("bush_x1", "rigid")
QUICK_CLASSES = ("up3",)


def run(ctx: Context) -> Section:
    quick = ctx.quick
    steps = od.QUICK_STEPS if quick else od.STEPS
    start = od.QUICK_SLOPE_START if quick else od.SLOPE_START
    offsets = 1 if quick else od.OFFSETS
    plants = [p for p in PLANTS if not quick or p[0] in QUICK_PLANTS]
    classes = [c for c in od.terrain_classes(start)
               if c.name in (QUICK_CLASSES if quick else CLASSES)]
    jobs, index, dts = [], {}, {}
    for key, _, profile, scale in plants:
        dts[key] = dt = stable_physics_dt(plant_description(profile, scale))
        flat = Job(f"sensitivity_{key}_flat",
                   od.walk_settings(True, None, steps, plant=profile, bush_scale=scale,
                                    physics_dt=dt))
        jobs.append(flat)
        index[(key, "flat", 0)] = flat.name
        for c in classes:
            for k in range(offsets):
                name = f"sensitivity_{key}_{c.name}_{k}"
                jobs.append(Job(name, od.walk_settings(True, c.terrain(k), steps, plant=profile,
                                                       bush_scale=scale, physics_dt=dt)))
                index[(key, c.name, k)] = name
    outs = ctx.campaign.run(jobs, "plant sensitivity")

    rows, metrics, main = [], {}, []
    for key, label, profile, scale in plants:
        m = {"profile": profile, "bush_scale": scale, "physics_dt_s": dts[key]}
        flat = outs[index[(key, "flat", 0)]].summary
        cells = [label, f"{1000 * dts[key]:g}",
                 "yes" if od.walked_all(flat) else f"no ({flat['steps_completed']})",
                 f"{od.rms(flat, 'rms_zmp_error_mm'):.0f} / "
                 f"{od.rms(flat, 'rms_zmp_error_mm', 'y'):.0f}" if od.walked_all(flat) else "-"]
        m["flat"] = {"walked": od.walked_all(flat), "steps": flat["steps_completed"],
                     "rms_zmp_error_mm": flat.get("rms_zmp_error_mm"),
                     "command": outs[index[(key, "flat", 0)]].command}
        for c in classes:
            summaries = [outs[index[(key, c.name, k)]].summary for k in range(offsets)]
            frac = proportion(od.walked_all(s) for s in summaries)
            cells.append(frac.text())
            m[c.name] = {"walked": frac.k, "trials": frac.n, "wilson": [frac.lo, frac.hi],
                         "steps_walked": [s["steps_completed"] for s in summaries],
                         "command_start0": outs[index[(key, c.name, 0)]].command}
        rows.append(cells)
        metrics[key] = m
        main.append((f"plant sensitivity, {label}: walked up3 / tiles3 ({offsets} starts each)",
                     " / ".join(f"{m[c.name]['walked']}/{m[c.name]['trials']}" for c in classes),
                     "n/a (how much results depend on the plant)"))
    spread = {c.name: [metrics[k][c.name]["walked"] for k, *_ in plants] for c in classes}
    md = f"""
The stabilizer (defaults) on the outdoor pattern ({steps} steps of 0.2 m / 1.2 s), with the
plant's foot bush stiffness (`--bush-scale`: roll, pitch and vertical stiffness together)
scaled, and on the rigid profile (`--plant rigid`). Terrain classes of the outdoor section,
each over its {offsets} start positions (success k/n with the 95 % Wilson interval); flat ground
once (ZMP RMS x / y, mm, ground truth against the pattern). The physics step is 1 ms, or the
shorter step a stiffer bush needs: PyBullet integrates the bush's vertical spring explicitly on
the 0.42 kg below it, which diverges at 1 ms beyond about 2.2 times the default stiffness
(`Bush.explicit_decay`: the plant refuses such a step rather than simulate a foot that flies
apart when it lifts).

{md_table(["plant", "physics step [ms]", "flat walked", "flat ZMP RMS x / y [mm]"]
          + [f"{c.name}: {c.label}" for c in classes], rows)}

Walked per plant (same order as the table): """ + "; ".join(
        f"{name}: {v}" for name, v in spread.items()) + """.

Commands (start position 0; the others differ in the terrain's start or seed, as in the
outdoor section):

""" + "\n".join(f"- {key}, {c.name}: `{metrics[key][c.name]['command_start0']}`"
                for key, *_ in plants for c in classes) + "\n"
    metrics["spread"] = spread
    metrics["max_minus_min"] = {n: int(np.ptp(v)) for n, v in spread.items()}
    return Section(title="Plant sensitivity (foot bush stiffness, rigid profile)", markdown=md,
                   metrics=metrics, main_table=main)
