"""The two physics engines side by side: the core sections of the report (step response and
T_p, the paper walk, the turn, the outdoor terrain fractions, the push bisections) run on the
PyBullet plant and on the MuJoCo plant, both built from the same model file and plant
description, and one table puts their figures next to each other with the difference and
whether it exceeds what the figure's own resolution allows.

PyBullet is the reference (the plant of every other section); a section this invocation already
ran on it is reused, not run again. Each engine's figures come from that engine's run of the
section itself (its metrics), so this table and the section agree by construction.

When is a difference a disagreement? Each kind of figure says it by its own resolution, not by
a tolerance picked for the occasion:
- counts (steps walked of one deterministic run): any difference;
- success fractions over the start positions (the same terrains on both engines, so the runs
  are paired): any discordant start, with the exact McNemar p-value of the discordant pairs
  (`statistics.paired`) to say how much five starts can tell;
- bisection results (push impulses): a difference larger than the bisection's resolution (each
  result is only known to within it);
- the identified ZMP delay T_p: a difference larger than the 5 ms control period (the delay is
  not resolved below one period: step_response.py);
- tracking errors and the fit residual (RMS of one run): a ratio outside [0.8, 1.25] and a
  difference above a floor (2 mm, a tenth of the paper walk's 20 mm ZMP goal; 5 points of the
  residual's percentage, a quarter of its 20 % criterion), reporting thresholds stated rather
  than derived: one run has no spread.

Why they disagree is what the standing probe measures: each plant stands 1 s at the pattern's
initial posture under the position hold, and its ground truth gives what the two engines model
differently (the sole pad's sink, the number of loaded contact points, the bush's static
deflection, the servo's static error, the load and the ZMP). The engines' contact, friction and
solver models are described in mujoco_host/contact.py and pybullet_host/contact.py."""
from __future__ import annotations

import importlib
import math
from dataclasses import dataclass

import numpy as np

from .report import Context, Section, md_table
from .statistics import paired

REFERENCE = "pybullet"
OTHER = "mujoco"
ENGINES = (REFERENCE, OTHER)
CORE = ("step_response", "walk", "turn", "outdoor", "push_recovery")
QUICK_CORE = ("walk",)        # make test: the quick walk on both engines
RATIO_BAND = (0.8, 1.25)      # the reporting thresholds of single-run RMS figures (docstring)
RMS_FLOOR_MM = 2.0
RESIDUAL_FLOOR_PERCENT = 5.0
CONTROL_PERIOD = 0.005        # s, the resolution of an identified T_p
PROBE_SETTLE = 1.0            # s of standing before the probe reads the plant


@dataclass
class Figure:
    """One comparable figure of a section on one engine.

    kind: "count" (value an int), "fraction" (value a list of per-start successes), "impulse"
    (value N s or None, resolution N s), "delay" (value s), "rms" (value mm or %, resolution
    the floor below which a difference is not reported as one)."""
    section: str
    quantity: str
    kind: str
    value: object
    resolution: float = 0.0


def _rms_xy(section, name, d, unit="mm"):
    return [Figure(section, f"{name}, {a} ({unit})", "rms", float(d[a]), RMS_FLOOR_MM)
            for a in ("x", "y") if a in d]


def figures_of(name: str, metrics: dict) -> list[Figure]:
    """The comparable figures of section `name` from its metrics."""
    out = []
    if name == "step_response":
        for axis in ("x", "y"):
            m = metrics.get(axis)
            if not m:
                continue
            out.append(Figure(name, f"step response {axis}: identified T_p", "delay",
                              float(m["T_p_s"]), CONTROL_PERIOD))
            out.append(Figure(name, f"step response {axis}: fit residual / response RMS, CoM "
                                    f"(%)", "rms",
                              100.0 * m["rms_com_mm"] / m["response_rms_com_mm"],
                              RESIDUAL_FLOOR_PERCENT))
    elif name in ("walk", "turn"):
        label = "paper walk" if name == "walk" else "turn 90 deg"
        for arm in ("on", "off"):
            s = metrics[f"stabilizer_{arm}"]
            out.append(Figure(name, f"{label}, stabilizer {arm}: steps walked of "
                                    f"{s['steps_planned']}", "count", int(s["steps_completed"])))
        frame = metrics.get("ground_frame_on")
        tag, d = ("ground frame", frame) if frame else ("world", metrics["stabilizer_on"])
        out += _rms_xy(name, f"{label}, ZMP RMS {tag}", d["rms_zmp_error_mm"])
        out += _rms_xy(name, f"{label}, CoM RMS {tag}", d["rms_com_error_mm"])
    elif name == "outdoor":
        for cls, m in metrics["classes"].items():
            for arm in ("on", "off"):
                if arm in m:
                    walked = [not f for f in m[arm]["fell"]]
                    out.append(Figure(name, f"outdoor {cls}, stabilizer {arm}: starts walked",
                                      "fraction", walked))
    elif name == "push_recovery":
        for key, o in metrics["bisections"].items():
            res = o.get("resolution", 0.0)
            out.append(Figure(name, f"largest push, {key.removeprefix('push_')} (N s)",
                              "impulse", o["result"], res))
    return out


def _fmt(f: Figure | None) -> str:
    if f is None:
        return "n/a"
    v = f.value
    if f.kind == "fraction":
        return f"{sum(v)}/{len(v)}"
    if f.kind == "impulse":
        return "none" if v is None else f"{v:.3g}"
    if f.kind == "delay":
        return f"{1000 * v:.1f} ms"
    if f.kind == "count":
        return str(v)
    return f"{v:.3g}"


def compare(a: Figure | None, b: Figure | None) -> tuple[str, bool]:
    """(the difference b - a in words, whether it is a disagreement by the figure's kind)."""
    if a is None or b is None:
        return "not on both engines", False
    if a.kind == "count":
        return (f"{b.value - a.value:+d}", b.value != a.value)
    if a.kind == "fraction":
        if len(a.value) != len(b.value):
            raise ValueError(f"{a.quantity}: {len(a.value)} against {len(b.value)} starts")
        c = paired(b.value, a.value)
        if not (c.a_only or c.b_only):
            return "same starts", False
        return (f"{c.a_only} start(s) walk on {OTHER} only, {c.b_only} on {REFERENCE} only "
                f"(McNemar p = {c.mcnemar_p:.2f})", True)
    if a.kind == "impulse":
        if a.value is None or b.value is None:
            same = a.value is None and b.value is None
            return ("both fail at the lower end" if same else "one fails at the lower end",
                    not same)
        res = max(a.resolution, b.resolution)
        d = b.value - a.value
        return (f"{d:+.3g} N s (resolution {res:.3g})", abs(d) > res + 1e-9)
    if a.kind == "delay":
        d = b.value - a.value
        return (f"{1000 * d:+.1f} ms", abs(d) > a.resolution + 1e-12)
    if not (math.isfinite(a.value) and math.isfinite(b.value)) or a.value <= 0:
        return "n/a", False
    r = b.value / a.value
    big = abs(b.value - a.value) > max(a.resolution, b.resolution)
    return (f"x {r:.2f}", big and not RATIO_BAND[0] <= r <= RATIO_BAND[1])


def comparison_rows(by_engine: dict[str, list[Figure]]):
    """Table rows (section, quantity, reference, other, difference, disagrees) in the
    reference's order, then figures only the other engine has."""
    ref = {f.quantity: f for f in by_engine[REFERENCE]}
    oth = {f.quantity: f for f in by_engine[OTHER]}
    names = list(ref) + [q for q in oth if q not in ref]
    rows = []
    for q in names:
        a, b = ref.get(q), oth.get(q)
        diff, disagree = compare(a, b)
        rows.append(((a or b).section, q, _fmt(a), _fmt(b), diff, disagree))
    return rows


def standing_probe(settings, engine: str, settle: float = PROBE_SETTLE) -> dict:
    """What the two engines model differently, measured standing: the plant of `settings`
    on `engine` stands `settle` s at the pattern's first posture under the position hold
    (runs on a campaign worker)."""
    from pybullet_host.master import make_pattern
    from pybullet_host.plant_interface import plant_class
    from pybullet_host.plant_description import plant_description
    pattern = make_pattern(settings)
    Plant = plant_class(engine)
    with Plant(description=plant_description(settings.plant, settings.bush_scale)) as plant:
        plant.stand(pattern.q[0], settle=settle)
        t = plant.ground_truth()
        q_err = np.abs(t.q - plant.q_ref)
        soles = np.array([t.sole_pos[s] for s in "RL"])
        bush = np.array([t.bush[s] for s in "RL"])
        sink = [plant.terrain.height(*t.sole_pos[s][:2]) - t.sole_pos[s][2] for s in "RL"]
        return {"load_over_weight": float(sum(t.foot_load.values()) / (plant.mass * 9.81)),
                "points": [int(t.foot_points[s]) for s in "RL"],
                "sole_sink_um": [1e6 * float(x) for x in sink],
                "bush_z_mm": [1e3 * float(x) for x in bush[:, 0]],
                "bush_pitch_mrad": [1e3 * float(x) for x in bush[:, 2]],
                "servo_error_max_mrad": 1e3 * float(q_err.max()),
                "zmp_minus_soles_mm": [1e3 * float(x) for x in
                                       (t.zmp[:2] - soles[:, :2].mean(axis=0))],
                "com_height_m": float(t.com[2])}


def _probe_rows(probes: dict) -> list[list]:
    def cell(v):
        if isinstance(v, list):
            return " / ".join(f"{x:.3g}" for x in v)
        return f"{v:.4g}"
    labels = {"load_over_weight": "ground load / weight", "points": "loaded points R / L",
              "sole_sink_um": "sole plate origin below the surface R / L (um)",
              "bush_z_mm": "bush compression R / L (mm)",
              "bush_pitch_mrad": "bush pitch R / L (mrad)",
              "servo_error_max_mrad": "largest servo error (mrad)",
              "zmp_minus_soles_mm": "ZMP - soles' midpoint x / y (mm)",
              "com_height_m": "CoM height (m)"}
    return [[label, cell(probes[REFERENCE][k]), cell(probes[OTHER][k])]
            for k, label in labels.items()]


def _section_on(ctx: Context, name: str, engine: str) -> Section:
    default = ctx.campaign.engine or REFERENCE
    if engine == default and name in ctx.earlier:
        return ctx.earlier[name]
    module = importlib.import_module(f"validation.{name}")
    sub = Context(ctx.fmu_path, ctx.out_dir / "engines" / engine, ctx.campaign,
                  quick=ctx.quick)
    with ctx.campaign.on_engine(engine):
        return module.run(sub)


def run(ctx: Context) -> Section:
    from pybullet_host.master import RunSettings
    core = QUICK_CORE if ctx.quick else CORE
    by_engine = {e: [] for e in ENGINES}
    for name in core:
        for e in ENGINES:
            by_engine[e] += figures_of(name, _section_on(ctx, name, e).metrics)
    rows = comparison_rows(by_engine)
    stand = RunSettings(scenario="stand", progress=False)
    futures = {e: ctx.campaign.submit(standing_probe, stand, e) for e in ENGINES}
    probes = {e: f.result() for e, f in futures.items()}

    table = md_table(["section", "quantity", REFERENCE, OTHER, f"{OTHER} - {REFERENCE}",
                      "disagrees"],
                     [[s, q, a, b, d, "yes" if x else ""] for s, q, a, b, d, x in rows])
    n_dis = sum(r[5] for r in rows)
    dis = [f"- {q}: {a} on {REFERENCE}, {b} on {OTHER} ({d})"
           for _, q, a, b, d, x in rows if x]
    md = f"""The sections {", ".join(core)} on both engines ({"quick subset, " if ctx.quick
    else ""}`python -m validation --only {" ".join(core)} engines`; one engine alone:
`python -m validation --only {" ".join(core)} --engine {OTHER}`). PyBullet is the reference;
each section's own text (above for PyBullet) holds the runs' commands; the MuJoCo sections'
figures are in `engines/{OTHER}/`, their runs in `runs/{OTHER}/`. A difference counts as a disagreement by the figure's own resolution
(validation/engines.py): steps of one run differ at all, a start walks on one engine only, a
push result differs by more than its bisection's resolution, T_p by more than the 5 ms
control period, a single run's RMS by a ratio outside [{RATIO_BAND[0]}, {RATIO_BAND[1]}] and by
more than {RMS_FLOOR_MM:g} mm ({RESIDUAL_FLOOR_PERCENT:g} points for the fit residual), stated
reporting thresholds.

{table}

**{n_dis} of {len(rows)} figures disagree.**
{chr(10).join(dis) if dis else ""}

Why, measured: each plant standing {PROBE_SETTLE:g} s at the pattern's first posture under the
position hold (`standing_probe`), where the engines model the robot differently: the sole pad
(Bullet's per-point contact spring solved as ERP/CFM against MuJoCo's soft constraint with a
time constant of two steps), the contact points, the bush (the same spring and damper:
explicit torques on PyBullet's joints, joint stiffness and damping in MuJoCo), the servo
(PyBullet's velocity-level motor constraint, MuJoCo's velocity servo written in the plant:
mujoco_host/servos.py).

{md_table(["standing, settled", REFERENCE, OTHER], _probe_rows(probes))}

Outdoor fractions are compared start by start (each start meets the same terrain on both
engines). Five starts show whether the engines agree run by run, not a significant difference
of rates: the exact McNemar p cannot fall below 2 / 2^5 = 0.0625 with five pairs (all five
discordant, one way); a start that walks on one engine only names the run to look at, with
its command in the outdoor section.
"""
    metrics = {"figures": {e: [vars(f) for f in fs] for e, fs in by_engine.items()},
               "rows": [{"section": s, "quantity": q, REFERENCE: a, OTHER: b, "difference": d,
                         "disagrees": x} for s, q, a, b, d, x in rows],
               "disagreements": n_dis, "standing_probe": probes}
    main = [(f"engines side by side ({', '.join(core)})",
             f"{n_dis} of {len(rows)} figures disagree", "PyBullet is the reference")]
    return Section("The two engines side by side (PyBullet and MuJoCo)", md, metrics,
                   main_table=main)
