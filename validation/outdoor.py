"""Outdoor walk (paper V-C, Figs. 17-18): the flat-ground outdoor pattern (0.2 m / 1.2 s) on
terrain the controller knows nothing of, stabilizer on and off, each terrain class measured over
several start positions (the terrain begins at a different gait phase) and reported as a success
fraction with its Wilson interval, never from one run: neighbouring settings flip outcomes.

Classes: 3 degree up- and down-slopes after flat ground, the 6 degree goal (on only), a 2 degree
sideways slope, an unexpected 1 cm board under the right foot's path, pavements of tilted tiles
(3 degree maximum inclination, 3 and 6 mm height amplitude). Plus the Fig. 18 runs (traces,
first start position of the 3 degree up-slope and of the 6 mm pavement, on and off).

Also the helpers the sections ablation and push_recovery share with it: the outdoor pattern's
settings, the terrains, the text of bisection results.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from pybullet_host.master import RunSettings, completed, make_pattern
from pybullet_host.terrain import Board, Slope, Tiles

from .campaign import Bisection, Job
from .report import Context, Section, md_table
from .statistics import proportion

# --- the terrains of the outdoor experiments --------------------------------------------------

STEPS = 10                 # steps of every outdoor walk (full mode)
QUICK_STEPS = 4
SLOPE_DEG = 3.0            # the paper's slope
SLOPE_START = 1.0          # m: flat ground up to here (4 footsteps), then the terrain
QUICK_SLOPE_START = 0.2
# Start positions: the terrain begins OFFSET_STEP further on for each; five of them span 0.16 m
# of the 0.2 m stride, so the swing foot first meets the terrain at five gait phases.
OFFSETS = 5
OFFSET_STEP = 0.04
# Pavement of tilted tiles (the paper's "maximum inclination 3 degrees"); the seed is the start
# position's index, so each start position also meets a different pavement.
TILE_SIZE = 0.25
TILE_INCLINATION_DEG = 3.0
PAVEMENT_SEED = 0
PAVEMENT_AMP = 0.006       # m: height amplitude (+-) of the tiles
BOARD = dict(thickness=0.01, size=(0.3, 0.2), y=-0.09)   # under the right foot's path


def slope(deg: float, start: float | None, direction: float = 0.0) -> Slope | None:
    if deg == 0.0:
        return None                      # flat ground: one run shared by every search
    return Slope(angle=math.radians(deg), direction=direction, start=start)


def pavement(amp: float, seed: int = PAVEMENT_SEED, start: float = SLOPE_START,
             inclination_deg: float = TILE_INCLINATION_DEG) -> Tiles | None:
    if amp == 0.0 and inclination_deg == 0.0:
        return None
    return Tiles(amplitude=amp, max_inclination=math.radians(inclination_deg), tile=TILE_SIZE,
                 seed=seed, start=start)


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


@dataclass(frozen=True)
class TerrainClass:
    name: str
    label: str
    terrain: Callable[[int], object]     # start-position index -> terrain
    with_off: bool = True
    goal: str = ""


def terrain_classes(start: float = SLOPE_START) -> list[TerrainClass]:
    d = OFFSET_STEP
    side = [math.radians(a) for a in (-10, -5, 0, 5, 10)]
    return [
        TerrainClass("up3", f"{SLOPE_DEG:g} deg up-slope from x = {start:g} m + offset",
                     lambda k: slope(SLOPE_DEG, start + d * k), goal="walks (Fig. 18)"),
        TerrainClass("down3", f"{SLOPE_DEG:g} deg down-slope from x = {start:g} m + offset",
                     lambda k: slope(-SLOPE_DEG, start + d * k), goal="walks"),
        TerrainClass("up6", f"6 deg up-slope from x = {start:g} m + offset",
                     lambda k: slope(6.0, start + d * k), with_off=False, goal="goal: walks"),
        TerrainClass("down6", f"6 deg down-slope from x = {start:g} m + offset",
                     lambda k: slope(-6.0, start + d * k), with_off=False, goal="goal: walks"),
        TerrainClass("side2", "2 deg sideways slope (rising to the left, direction 90 deg "
                              "+ -10/-5/0/5/10 deg)",
                     lambda k: slope(2.0, None, math.pi / 2 + side[k % len(side)]),
                     goal="walks"),
        TerrainClass("board1", "1 cm board, 0.3 x 0.2 m, under the right foot's path at "
                               f"x = {start - 0.1:g} m + offset",
                     lambda k: Board(thickness=BOARD["thickness"], size=BOARD["size"],
                                     center=(start - 0.1 + d * k, BOARD["y"])), goal="walks"),
        TerrainClass("tiles3", f"tiles of {TILE_SIZE:g} m, +-3 mm, max {TILE_INCLINATION_DEG:g}"
                               f" deg, from x = {start:g} m (seed = start index)",
                     lambda k: pavement(0.003, seed=k, start=start + d * k), goal="walks"),
        TerrainClass("tiles6", f"tiles of {TILE_SIZE:g} m, +-6 mm, max {TILE_INCLINATION_DEG:g}"
                               f" deg, from x = {start:g} m (seed = start index)",
                     lambda k: pavement(PAVEMENT_AMP, seed=k, start=start + d * k),
                     goal="walks (Figs. 1, 17)"),
    ]


# --- results ----------------------------------------------------------------------------------


# A run that did not fall but left its CoM more than this from the pattern's (either axis, at
# any time) did not walk the pattern: it stood or slid in place while the pattern went on.
# Measured: the rigid plant with the landing window stands, 9 cm walked of the outdoor
# pattern's 1.8 m, its CoM 1.7 m behind, and the stabilizer off on the side slope likewise
# (3 cm); every run that walked stayed within 0.1 m, the 60-step walk's drift included. The
# bound is the longest step any section walks.
MAX_COM_ERROR_M = 0.3


def followed_pattern(summary: dict) -> bool:
    """The CoM stayed within MAX_COM_ERROR_M of the pattern's (true without ground truth)."""
    e = summary.get("max_com_error_mm")
    return not e or all(v <= 1000.0 * MAX_COM_ERROR_M for v in e.values())


def walked_all(summary: dict) -> bool:
    return completed(summary) and followed_pattern(summary)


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
            "command_failed": commands.get(fail_above) if fail_above is not None else None,
            # several starts per value: how many survived of how many, and each start's steps
            "fractions": [{"value": v, "survived": sum(e for e, _ in each), "starts": len(each),
                           "steps_walked": [x["steps_completed"] for _, x in each]}
                          for v, each in sorted(b.fractions.items())] if b.starts > 1 else []}


def fmt_result(o: dict, unit: str, scale: float = 1.0, digits: int = 1) -> str:
    if o["result"] is None:
        return "none (fails at the lower end)"
    v = f"{o['result'] * scale:.{digits}f} {unit}"
    return (f">= {v} (range end)" if o["reached_hi"] else v)


def trials_text(o: dict, scale: float = 1.0, fmt: str = "g") -> str:
    """Trials as value + (survived) or value x(steps walked, fall time) (failed); with several
    starts per value, value +/x k/n (the starts that walked)."""
    if o.get("fractions"):
        walked = {v for v, s in o["trials"] if s}
        return "; ".join(f"{format(f['value'] * scale, fmt)}{'+' if f['value'] in walked else 'x'}"
                         f" {f['survived']}/{f['starts']}" for f in o["fractions"])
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


def _walked_text(summaries: list) -> str:
    """Steps walked per start position: 10 = all, 6x = fell after 6, 10s = stood (did not fall,
    but its CoM was left behind the pattern's: `followed_pattern`)."""
    def mark(s):
        if not completed(s):
            return "x"
        return "" if followed_pattern(s) else "s"
    return " ".join(f"{s['steps_completed']}{mark(s)}" for s in summaries)


# --- the section ---------------------------------------------------------------------------------

def run(ctx: Context) -> Section:
    from pybullet_host.trace import read_trace

    from .figures import fig18_outdoor

    quick = ctx.quick
    steps = QUICK_STEPS if quick else STEPS
    start = QUICK_SLOPE_START if quick else SLOPE_START
    offsets = 1 if quick else OFFSETS
    out_dir = ctx.subdir("outdoor")
    classes = terrain_classes(start)
    if quick:
        classes = [c for c in classes if c.name == "up3"]

    # Fig. 18 runs keep their traces: start index 0 of the up-slope and the 6 mm pavement.
    fig_runs = {("up3", 0): "slope", ("tiles6", 0): "pavement"}
    jobs, index = [], {}
    for c in classes:
        for on in ((True, False) if c.with_off else (True,)):
            for k in range(offsets):
                name = f"outdoor_{c.name}_{k}_{'on' if on else 'off'}"
                keep = (c.name, k) in fig_runs
                jobs.append(Job(name, walk_settings(on, c.terrain(k), steps), keep))
                index[(c.name, on, k)] = name
    outs = ctx.campaign.run(jobs, "outdoor terrain classes")

    rows, main, metrics, traces = [], [], {"classes": {}}, {}
    for c in classes:
        m = {"label": c.label, "runs": {}}
        cells = {}
        for on in ((True, False) if c.with_off else (True,)):
            tag = "on" if on else "off"
            summaries = [outs[index[(c.name, on, k)]].summary for k in range(offsets)]
            frac = proportion(walked_all(s) for s in summaries)
            zmp = [rms(s, "rms_zmp_error_mm") for s in summaries if walked_all(s)]
            zmp_y = [rms(s, "rms_zmp_error_mm", "y") for s in summaries if walked_all(s)]
            cells[tag] = frac
            m[tag] = {"walked": frac.k, "trials": frac.n, "wilson": [frac.lo, frac.hi],
                      "steps_walked": [s["steps_completed"] for s in summaries],
                      "fell": [bool(s["fell"]) for s in summaries],
                      "rms_zmp_mm_walked": {"x": zmp, "y": zmp_y}}
            for k in range(offsets):
                o = outs[index[(c.name, on, k)]]
                m["runs"][o.name] = {"command": o.command, "walked": walked_all(o.summary)}
            rows.append([c.label, tag, frac.text(), _walked_text(summaries),
                         f"{np.median(zmp):.0f} / {np.median(zmp_y):.0f}" if zmp else "-"])
            if (c.name, 0) in fig_runs and outs[index[(c.name, on, 0)]].trace_path:
                o = outs[index[(c.name, on, 0)]]
                traces[(fig_runs[(c.name, 0)], on)] = (
                    read_trace(o.trace_path), make_pattern(walk_settings(on, c.terrain(0), steps)))
        metrics["classes"][c.name] = m
        off = cells.get("off")
        main.append((f"{c.label}: {steps} steps walked, {offsets} start positions (on / off)",
                     cells["on"].text() + (f" / {off.text()}" if off else " / (not run)"),
                     c.goal))
    figs = []
    if traces:
        figs.append(fig18_outdoor(traces, out_dir / "fig18_outdoor.png", slope_start=start,
                                  slope_deg=SLOPE_DEG))

    commands = []
    for c in classes:
        for on in ((True, False) if c.with_off else (True,)):
            o = outs[index[(c.name, on, 0)]]
            commands.append(f"- {c.name}, {'on' if on else 'off'}, start 0: `{o.command}`")
    md = f"""
The outdoor pattern of the paper (scenario `outdoor`: {steps} steps of 0.2 m at 1.2 s, 20 %
double support), generated for flat ground, walked on terrain the controller knows nothing of,
stabilizer on (all blocks) and off (cmd = ref). Each terrain class is walked from {offsets}
start positions: the terrain begins {OFFSET_STEP * 100:g} cm further on for each (the side slope
turns by 5 degrees instead; each pavement also has its own seed), so the swing foot first meets
it at a different gait phase. A run succeeds when it walks all {steps} steps without a fall
(pelvis below 0.45 m above the ground under it, tilted more than 0.6 rad, or any link but the
soles touching the ground) and its CoM never more than {MAX_COM_ERROR_M:g} m from the pattern's
(a robot standing in place while the pattern walks on has not walked it). Success as k/n with
its 95 % Wilson interval; "steps walked" lists each start position (x: fell; s: stood, its CoM
left behind); ZMP RMS (ground truth against the pattern, x / y, mm) is the
median over the runs that walked.

{md_table(["terrain", "stabilizer", "walked", "steps walked per start", "ZMP RMS x / y [mm]"],
          rows)}

Commands of the first start position of each (the others differ in the terrain's start or
seed):

""" + "\n".join(commands) + """
"""
    return Section(title="Outdoor walk: slopes, boards and pavement (V-C, Figs. 17-18)",
                   markdown=md, metrics=metrics, figures=figs, main_table=main)
