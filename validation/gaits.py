"""Gaits beyond the paper's: the stabilizer with the gains of one parameter set walking other
step periods and lengths than the paper's 0.265 m / 1.1 s on flat ground, and a long walk.

A grid of step periods (0.8 to 1.4 s) and lengths (0.1 to 0.3 m) of the paper's pattern
generator (scenario `walk`, `--period`, `--step-length`), 10 steps each, stabilizer on and
off; and 60 steps of the paper's gait, stabilizer on (a long walk shows what accumulates: the
attitude estimate's drift, the ground tilt estimate, the feet's slip). Flat ground is the same
everywhere, so one run per gait: the runs are deterministic, and the terrain sections measure
the spread over start positions.

Errors: the FMU's own CoM and ZMP measurement in the ground frame of the support against the
pattern (walk.ground_frame_errors: the error the stabilizer regulates; the world-frame errors
of a long walk grow with the robot's drift on the floor, which no part of the stabilizer, nor
the paper's, feeds back), and that drift at the end (walk.drift)."""
from __future__ import annotations

from pybullet_host.master import RunSettings, make_pattern
from pybullet_host.trace import read_trace

from . import walk as wk
from .outdoor import walked_all
from .campaign import Job
from .report import Context, Section, md_table

PERIODS = (0.8, 1.1, 1.4)          # s per step
LENGTHS = (0.1, 0.2, 0.3)          # m per step
STEPS = 10
LONG_STEPS = 60
QUICK_GAITS = ((0.8, 0.3),)        # make test: the fastest, longest gait of the grid
QUICK_STEPS = 4


def settings(period: float, length: float, steps: int, on: bool) -> RunSettings:
    return RunSettings(scenario="walk", steps=steps, period=period, step_length=length,
                       stabilizer=on, progress=False)


def _name(period, length, steps, on):
    return f"gait_T{period:g}_L{length:g}_n{steps}_{'on' if on else 'off'}"


def run(ctx: Context) -> Section:
    quick = ctx.quick
    steps = QUICK_STEPS if quick else STEPS
    grid = QUICK_GAITS if quick else [(T, L) for T in PERIODS for L in LENGTHS]
    jobs = []
    for T, L in grid:
        for on in (True, False):
            jobs.append(Job(_name(T, L, steps, on), settings(T, L, steps, on), keep_trace=on))
    long_walk = None
    if not quick:
        long_walk = Job(_name(1.1, 0.265, LONG_STEPS, True),
                        RunSettings(scenario="walk", steps=LONG_STEPS, progress=False),
                        keep_trace=True)
        jobs.append(long_walk)
    outs = ctx.campaign.run(jobs, "gaits")

    def measured(job):
        o = outs[job.name]
        s = o.summary
        pattern = make_pattern(job.settings)
        trace = read_trace(o.trace_path)
        return s, wk.ground_frame_errors(trace, pattern), wk.drift(trace, pattern)

    rows, metrics, walked = [], {"grid": {}, "steps": steps}, 0
    for T, L in grid:
        on = next(j for j in jobs if j.name == _name(T, L, steps, True))
        s_on, gf, dr = measured(on)
        s_off = outs[_name(T, L, steps, False)].summary
        walked += walked_all(s_on)
        z, c = gf["rms_zmp_error_mm"], gf["rms_com_error_mm"]
        rows.append([f"{T:g}", f"{L:g}", f"{3.6 * L / T:.2f}",
                     f"{s_on['steps_completed']}/{s_on['steps_planned']}",
                     f"{s_off['steps_completed']}/{s_off['steps_planned']}",
                     z["x"], z["y"], c["x"], c["y"], dr["yaw_deg"]])
        metrics["grid"][f"T{T:g}_L{L:g}"] = {
            "period_s": T, "step_length_m": L, "on": wk.summary_metrics(s_on),
            "off": wk.summary_metrics(s_off), "ground_frame_on": gf, "drift_on": dr}
    table = md_table(["period [s]", "step [m]", "speed [km/h]", "steps on", "steps off",
                      "ZMP RMS x", "ZMP RMS y", "CoM RMS x", "CoM RMS y", "yaw drift [deg]"],
                     rows)
    bounds = wk.sole_bounds_mm()
    long_text, main = "", [(f"gaits: periods {min(PERIODS):g}-{max(PERIODS):g} s x steps "
                            f"{min(LENGTHS):g}-{max(LENGTHS):g} m, {steps} steps, stabilizer on",
                            f"{walked} of {len(grid)} gaits walk", "walk (issue goal)")]
    if long_walk is not None:
        s, gf, dr = measured(long_walk)
        metrics["long_walk"] = {"summary": wk.summary_metrics(s), "ground_frame": gf, "drift": dr}
        z, c = gf["rms_zmp_error_mm"], gf["rms_com_error_mm"]
        long_text = (
            f"\n{LONG_STEPS} steps of the paper's gait (0.265 m / 1.1 s), stabilizer on: "
            f"{s['steps_completed']} of {s['steps_planned']} steps"
            + (f", **fell** at {s['fall_time']:.1f} s ({s['fall_reason']})" if s["fell"] else "")
            + f"; ground frame ZMP RMS x / y {z['x']:.1f} / {z['y']:.1f} mm, CoM "
              f"{c['x']:.1f} / {c['y']:.1f} mm; world frame (ground truth, with the drift) ZMP "
              f"{s['rms_zmp_error_mm']['x']:.1f} / {s['rms_zmp_error_mm']['y']:.1f} mm; drift at "
              f"the end: heading {dr['yaw_deg']:.1f} deg, soles x / y {dr['soles_x_mm']:.0f} / "
              f"{dr['soles_y_mm']:.0f} mm.\n")
        main.append((f"gaits: {LONG_STEPS}-step walk, stabilizer on",
                     f"{s['steps_completed']} of {s['steps_planned']} steps"
                     + (" (fell)" if s["fell"] else ""), "does not fall (issue goal)"))
    cmds = "\n".join(outs[j.name].command for j in jobs)
    md = f"""The paper's pattern generator at other step periods and lengths, {steps} steps each on flat
ground, stabilizer on and off (steps walked of planned); errors in mm, the FMU's measurement in
the ground frame of the support against the pattern (the sole bounds of the walk section: ZMP
RMS x < {bounds['zmp_x']:.0f}, y < {bounds['zmp_y']:.0f}; CoM < {bounds['com_x']:.0f}). Every
gait uses the same FMU parameters (the defaults): nothing is tuned per gait.

{table}
{long_text}
Commands:

```
{cmds}
```
"""
    return Section("Gaits: step periods, step lengths and a long walk", md, metrics,
                   main_table=main)
