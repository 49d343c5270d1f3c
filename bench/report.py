"""The benchmark's report: readable tables on stdout, build/bench/bench.md, build/bench/bench.json.
Every figure comes from the results dict of this run (bench/__main__.py); the targets are the
issue's, printed next to the measured figure, never asserted."""
from __future__ import annotations

import json
import math
from pathlib import Path

from pybullet_host.trace import jsonable

from .cprograms import CALLS, GROUP_TITLES
from .engines import PYTHON_TWIN

TARGETS = {"doStep_median_ns": 3000.0, "doStep_p99_ns": 6000.0, "allocations": 0,
           "real_time_factor": 3.0, "host_fmu_share": 0.10}
# Issue 11 (the MuJoCo plant and leaner kinematics): its targets beside issue 10's above.
TARGETS_11 = {"doStep_median_ns": 2000.0, "reference_over_fmu": 1000.0,
              "mujoco_loop_real_time_factor": 8.0, "mujoco_not_engine_share": 0.25,
              "pybullet_loop_real_time_factor": 1.7}


def _f(x, fmt="{:,.0f}"):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return fmt.format(x)


def _pct(x):
    return _f(None if x is None else 100.0 * x, "{:.1f} %")


class Section:
    def __init__(self, title: str):
        self.title, self.parts = title, []

    def table(self, header, rows, align=None):
        self.parts.append(("table", header, rows, align or ["<"] + [">"] * (len(header) - 1)))

    def text(self, *lines):
        self.parts.append(("text", list(lines)))


def render_text(sections) -> str:
    out = []
    for s in sections:
        out += ["", s.title, "=" * len(s.title)]
        for part in s.parts:
            if part[0] == "text":
                out += part[1] + [""]
                continue
            _, header, rows, align = part
            cells = [list(map(str, header))] + [[str(c) for c in r] for r in rows]
            widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
            fmt = lambda r: "  ".join(f"{c:{a}{w}}" for c, a, w in zip(r, align, widths)).rstrip()
            out += [fmt(cells[0]), "  ".join("-" * w for w in widths)]
            out += [fmt(r) for r in cells[1:]] + [""]
    return "\n".join(out) + "\n"


def render_md(sections, title) -> str:
    out = [f"# {title}", ""]
    for s in sections:
        out += [f"## {s.title}", ""]
        for part in s.parts:
            if part[0] == "text":
                out += [x for line in part[1] if line for x in (line, "")]
                continue
            _, header, rows, align = part
            out.append("| " + " | ".join(map(str, header)) + " |")
            out.append("|" + "|".join(":---" if a == "<" else "---:" for a in align) + "|")
            out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows] + [""]
    return "\n".join(out) + "\n"


def headline(R: dict) -> dict:
    """The figures of the four groups in one place, for tools reading bench.json."""
    h = {}
    fr, bt = R.get("fmu_replay"), R.get("block_timing")
    if fr:
        st = fr["per_call_ns"]["fmi2DoStep"]
        h["doStep_ns"] = {k: st[k] for k in ("median", "p99", "max")}
        m = fr["meta"]["malloc"]
        h["heap_calls_in_doStep_loop"] = m["loop_total"] if m["counting"] else None
        h["ticks_measured"] = fr["measured_ticks"]
    if bt:
        h["block_share"] = {g: v["share_of_median_sum"] for g, v in bt["groups_ns"].items()}
    if R.get("closed_loop"):
        b = R["closed_loop"]["breakdown"]
        for k in ("real_time_factor", "real_time_factor_loop", "per_period_us",
                  "host_fmu_share_of_loop", "host_fmu_share_of_wall"):
            h[k] = b[k]
    if R.get("physics_alone"):
        h["physics_bound_real_time_factor"] = R["physics_alone"]["physics_bound_real_time_factor"]
    if R.get("campaign"):
        c = R["campaign"]
        h["campaign_runs_per_minute"] = {n: v["runs_per_minute"]
                                         for n, v in c["by_workers"].items()}
        h["campaign_scaling_efficiency"] = c.get("scaling_efficiency")
    if R.get("reference") and fr:
        h["reference_over_fmu"] = _reference_over_fmu(R)
    if R.get("fmpy") and fr:
        pc = R["fmpy"]["per_call_ns"]
        h["six_calls_per_period_ns"] = {p: pc[p]["period"]["median"]
                                        for p in ("high_level", "prealloc", "ctypes", "master")}
        h["six_calls_per_period_ns"]["c"] = fr["period_ns"]["median"]
    return h


def evaluate_targets(R: dict) -> list[dict]:
    t = []
    fr = R.get("fmu_replay")
    if fr:
        step = fr["per_call_ns"]["fmi2DoStep"]
        t.append({"target": "doStep median <= 3 us", "key": "median",
                  "measured": f"{step['median'] / 1e3:.2f} us",
                  "met": step["median"] <= TARGETS["doStep_median_ns"]})
        t.append({"target": "doStep p99 <= 6 us", "key": "p99",
                  "measured": f"{step['p99'] / 1e3:.2f} us (costliest recorded tick, median over "
                              f"the passes: {fr['worst_row']['median_over_passes_ns'] / 1e3:.2f})",
                  "met": step["p99"] <= TARGETS["doStep_p99_ns"]})
        m = fr["meta"]["malloc"]
        ok = m["counting"] and m["calibration_instantiate"] > 0
        t.append({"target": "zero heap calls in the doStep loop", "key": "alloc",
                  "measured": (f"{m['loop_total']} in {fr['meta']['ticks']:,} ticks" if ok
                               else "not measured (counter not loaded)"),
                  "met": bool(ok and m["loop_total"] == TARGETS["allocations"])})
    cl = R.get("closed_loop")
    if cl:
        b = cl["breakdown"]
        t.append({"target": "co-simulation >= 3x real time", "key": "rtf",
                  "measured": f"{b['real_time_factor']:.2f}x whole run, "
                              f"{b['real_time_factor_loop']:.2f}x loop",
                  "met": b["real_time_factor"] >= TARGETS["real_time_factor"]})
        t.append({"target": "host + FMU <= 10 % of the wall time", "key": "share",
                  "measured": f"{_pct(b['host_fmu_share_of_loop'])} of the loop, "
                              f"{_pct(b['host_fmu_share_of_wall'])} of the whole run",
                  "met": b["host_fmu_share_of_loop"] <= TARGETS["host_fmu_share"]})
    return t + _targets_11(R)


def _reference_over_fmu(R: dict) -> float:
    """The NumPy reference's median tick over the FMU's median doStep."""
    return (R["reference"]["tick_us"]["median"] * 1e3
            / R["fmu_replay"]["per_call_ns"]["fmi2DoStep"]["median"])


def _targets_11(R: dict) -> list[dict]:
    """Issue 11's targets. "Host + FMU" there is all of the loop but the engine's own step:
    the plant's Python around the step (servos, bush, torque-limit repeats) is host work too."""
    t, T = [], TARGETS_11
    fr = R.get("fmu_replay")
    if fr:
        med = fr["per_call_ns"]["fmi2DoStep"]["median"]
        t.append({"target": "doStep median <= 2 us (issue 11)", "key": "median11",
                  "measured": f"{med / 1e3:.2f} us", "met": med <= T["doStep_median_ns"]})
        if R.get("reference"):
            ratio = _reference_over_fmu(R)
            t.append({"target": "NumPy reference per tick >= 1000x doStep (issue 11)",
                      "key": "reference", "measured": f"{ratio:,.0f}x",
                      "met": ratio >= T["reference_over_fmu"]})
    cl = (R.get("engines") or {}).get("closed_loop", {})
    mj, pb = cl.get("mujoco"), cl.get("pybullet")
    if mj:
        bound = mj.get("physics_bound_real_time_factor")
        t.append({"target": "MuJoCo closed loop >= 8x real time, loop phases (issue 11)",
                  "key": "mujoco_rtf",
                  "measured": f"{mj['real_time_factor_loop']:.2f}x loop, "
                              f"{mj['real_time_factor']:.2f}x whole run"
                              + (f"; the engine's step alone bounds it at {bound:.2f}x"
                                 if bound else ""),
                  "met": mj["real_time_factor_loop"] >= T["mujoco_loop_real_time_factor"]})
        if "not_engine_share_of_loop" in mj:
            t.append({"target": "MuJoCo: host + FMU <= 25 % of the loop (issue 11)",
                      "key": "mujoco_share",
                      "measured": f"{_pct(mj['not_engine_share_of_loop'])} (all but mj_step; "
                                  f"outside the physics phase "
                                  f"{_pct(mj['host_fmu_share_of_loop'])})",
                      "met": mj["not_engine_share_of_loop"] <= T["mujoco_not_engine_share"]})
    if pb:
        t.append({"target": "PyBullet closed loop >= 1.7x real time, loop phases (issue 11)",
                  "key": "pybullet_rtf",
                  "measured": f"{pb['real_time_factor_loop']:.2f}x loop, "
                              f"{pb['real_time_factor']:.2f}x whole run",
                  "met": pb["real_time_factor_loop"] >= T["pybullet_loop_real_time_factor"]})
    return t


def closing_notes(R: dict, targets) -> list[str]:
    """What bounds each missed target, from this run's figures."""
    notes = []
    missed = {x["key"] for x in targets if not x["met"]}
    fr, bt, ph = R.get("fmu_replay"), R.get("block_timing"), R.get("physics_alone")
    if missed & {"median", "p99"} and fr and bt:
        g = bt["groups_ns"]
        notes.append(
            f"- doStep: the kinematics bound it: FK/CoM of both postures {g['fk_com']['median']:,.0f} ns "
            f"({_pct(g['fk_com']['share_of_median_sum'])} of the tick) and the IK "
            f"{g['ik']['median']:,.0f} ns ({_pct(g['ik']['share_of_median_sum'])}); estimator and "
            f"layers together {g['estimator']['median'] + g['layers']['median']:,.0f} ns. The p99 "
            f"({fr['per_call_ns']['fmi2DoStep']['p99']:,.0f} ns) is mostly the shared machine: the "
            f"costliest recorded tick, as the median over {fr['meta']['passes']} passes, is "
            f"{fr['worst_row']['median_over_passes_ns']:,.0f} ns.")
    if "rtf" in missed and ph and R.get("closed_loop"):
        b = R["closed_loop"]["breakdown"]
        st = ph["settings"]
        notes.append(
            f"- Real-time factor: bounded by the PyBullet physics. Plant.step alone costs "
            f"{ph['plant_step_us_per_period']['median']:,.0f} us per 5 ms period "
            f"({st['substeps_per_period']} stepSimulation of "
            f"{ph['stepSimulation_us_per_physics_step']['median']:,.0f} us), so a free host and "
            f"FMU would reach at most {ph['physics_bound_real_time_factor']:.2f}x; physics is "
            f"{_pct(b['physics_share_of_loop'])} of the loop.")
    if "share" in missed and R.get("closed_loop"):
        b = R["closed_loop"]["breakdown"]
        notes.append(
            f"- Host + FMU {b['host_fmu_us_per_period']:,.0f} us per period: the FMU calls "
            f"(fmu_set + fmu_step + fmu_get) are {_pct(b['fmu_calls_share_of_loop'])} of the "
            f"loop; the largest host phases: {_largest_host_phases(b)}.")
    cl = (R.get("engines") or {}).get("closed_loop", {})
    for key, e in (("mujoco_rtf", "mujoco"), ("pybullet_rtf", "pybullet")):
        b = cl.get(e)
        if key in missed and b and "engine_us_per_period" in b:
            notes.append(
                f"- {e} loop: the engine's own step {b['engine_us_per_period']:,.0f} us per 5 ms "
                f"period bounds it at {b['physics_bound_real_time_factor']:.2f}x; the rest of "
                f"the {b['loop_us_per_period']:,.0f} us: the plant's work around the step "
                f"{b['plant_overhead_us_per_period']:,.0f} us, {_largest_host_phases(b)}.")
    busy = _busy(R.get("environment", {}))
    if busy:
        notes.append(f"- Context: {busy}.")
    return notes


def _largest_host_phases(b: dict, n: int = 3) -> str:
    """The n costliest loop phases but the physics, of a loop_breakdown."""
    host = sorted(((v, k) for k, v in b["per_period_us"].items() if k != "physics"),
                  reverse=True)
    return ", ".join(f"{k} {v:,.0f} us" for v, k in host[:n])


def _busy(env: dict) -> str:
    """A warning when other work shared the machine (the 1-minute load average)."""
    try:
        loads = [float(env[k].split()[0]) for k in ("loadavg_start", "loadavg_end") if k in env]
    except (ValueError, IndexError):
        return ""
    cpus = env.get("cpus") or 1
    if loads and max(loads) > 0.75 * cpus:
        return (f"the machine was busy (1-minute load average up to {max(loads):.1f} on {cpus} "
                "CPUs, this benchmark counting for about 1): the timings are pessimistic")
    return ""


def _dist_row(name, d, scale=1.0, fmt="{:,.0f}"):
    return [name] + [_f(d[k] * scale, fmt) for k in ("median", "p99", "max", "mean")]


def build_sections(R: dict) -> list[Section]:
    S = []
    env = R["environment"]
    s = Section("Run")
    s.text(f"machine     {env['cpu']} ({env['cpus']} CPUs), {env['kernel']}; load average "
           f"{env['loadavg_start']} at start, {env.get('loadavg_end', 'n/a')} at the end",
           f"FMU         {R['fmu']['path']} (sha256 {R['fmu']['sha256'][:12]}), "
           f"git {env.get('git_head', 'n/a')}",
           f"compiler    {R['build']['cc_version']}; flags {' '.join(R['build']['cflags'])}",
           f"duration    {R.get('duration_s', float('nan')):.1f} s for the whole benchmark")
    rec = R.get("recording")
    if rec:
        sm = rec["summary"]
        how = (f"fell at t = {sm['fall_time']:.3f} s ({sm['fall_reason']})" if sm["fell"]
               else "walked to the end")
        s.text(f"inputs      closed-loop walk (scenario walk, {rec['settings']['steps']} steps of the "
               f"paper's pattern, stabilizer on): {sm['steps_completed']} of {sm['steps_planned']} "
               f"steps, {how}; {rec['rows']} rows (tick 0 + {rec['rows'] - 1} doSteps)")
    S.append(s)

    fr, bt = R.get("fmu_replay"), R.get("block_timing")
    if fr:
        m, fid = fr["meta"], fr["fidelity"]
        s = Section("1. FMU compute cost (bench/fmu_replay.c: the FMU binary through dlopen/FMI)")
        s.text(f"{m['ticks']:,} ticks = {m['passes']} passes of the {m['ticks_per_pass']} recorded "
               f"doSteps (fmi2Reset + re-initialisation between passes, untimed); the first "
               f"{fr['warmup']:,} are warm-up, {fr['measured_ticks']:,} measured; CPU {m['cpu']} "
               f"(pinned), mlockall {'yes' if m['mlock'] else 'no'}; each figure net of one "
               f"clock_gettime read ({fr['timer_ns']:.0f} ns).",
               "Replay check, the first pass against the outputs fmpy got in the closed loop: "
               + ("bit for bit identical" if fid["bitwise_identical"] else
                  f"NOT identical, max |diff| cmd.q {fid['max_abs_diff_cmd_q']:.3g}, all real "
                  f"outputs {fid['max_abs_diff_real_outputs']:.3g}")
               + f" ({fid['rows_compared']} rows); FMI status failures {m['status']['failures']}, "
               f"FMU log messages {m['status']['log_messages']}.")
        rows = [_dist_row(c, fr["per_call_ns"][c]) for c in CALLS]
        rows.append(_dist_row("all six calls", fr["period_ns"]))
        s.table(["ns per call", "median", "p99", "max", "mean"], rows)
        step, pr = fr["per_call_ns"]["fmi2DoStep"], fr["per_row_median_ns"]
        lines = []
        if step.get("chunk_medians"):
            ch = step["chunk_medians"]
            lines.append(f"doStep median of each tenth of the run: {ch['min']:,.0f} .. "
                         f"{ch['max']:,.0f} ns (the shared machine's drift).")
        lines.append(f"doStep per recorded tick, median over the {m['passes']} passes (the code's "
                     f"own spread, without most of the machine's noise): median {pr['median']:,.0f} "
                     f"ns, p99 {pr['p99']:,.0f}, max {pr['max']:,.0f} (row {fr['worst_row']['row']}).")
        s.text(*lines)
        if bt:
            bm = bt["meta"]
            s.text(f"Blocks (bench/block_timing.c: the tick's timed copy generated from "
                   f"fmu_src/controller.c by bench/instrument_tick.py, {bt['measured_ticks']:,} ticks "
                   f"after {bt['warmup']:,} warm-up, {bt['timer_ns']:.0f} ns per clock read "
                   f"subtracted; its outputs {'match' if bm['copy_matches'] else 'DO NOT match'} "
                   "controller_tick's bit for bit):")
            s.table(["block group", "median ns", "p99", "max", "share"],
                    [[title, _f(bt["groups_ns"][g]["median"]), _f(bt["groups_ns"][g]["p99"]),
                      _f(bt["groups_ns"][g]["max"]), _pct(bt["groups_ns"][g]["share_of_median_sum"])]
                     for g, title in GROUP_TITLES.items()])
            s.table(["block (controller.c, in order)", "kind", "median ns", "p99", "share"],
                    [[name, d["kind"], _f(d["median"]), _f(d["p99"]), _pct(d["share_of_median_sum"])]
                     for name, d in bt["blocks_ns"].items()], ["<", "<", ">", ">", ">"])
            ct = bt["controller_tick_ns"]
            s.text(f"controller_tick uninstrumented (same run): median {ct['median']:,.0f} ns, p99 "
                   f"{ct['p99']:,.0f}; sum of the blocks {bt['sum_of_blocks_ns']['median']:,.0f} ns "
                   "median.")
        S.append(s)

        mm = m["malloc"]
        s = Section("2. Real-time safety: heap calls (LD_PRELOAD bench/malloc_counter.c)")
        if mm["counting"]:
            lp = mm["loop"]
            s.table(["window", "malloc", "calloc", "realloc", "free", "memalign", "total"], [
                [f"doStep loop: {m['ticks']:,} ticks x 6 FMI calls", lp["malloc"], lp["calloc"],
                 lp["realloc"], lp["free"], lp["memalign"], mm["loop_total"]],
                [f"fmi2Reset + re-initialisation ({m['passes'] - 1} times)", "", "", "", "", "",
                 mm["reinit_total"]],
                ["fmi2Instantiate (the counter sees the FMU: must be > 0)", "", "", "", "", "",
                 mm["calibration_instantiate"]]])
        else:
            s.text("The heap-call counter was not loaded: no count.")
        S.append(s)

    cl = R.get("closed_loop")
    if cl:
        b = cl["breakdown"]
        s = Section("3. Co-simulation throughput (pybullet_host.master.run, closed-loop walk)")
        s.text("The recording run (no ground truth recorded: the FMU never sees it); master.run's "
               "time_per_period_us, means per 5 ms period:")
        rows = [[k, _f(v, "{:,.1f}"), _pct(v / b["loop_us_per_period"])]
                for k, v in b["per_period_us"].items()]
        rows += [["loop total", _f(b["loop_us_per_period"], "{:,.1f}"), "100.0 %"],
                 ["host + FMU (all but physics)", _f(b["host_fmu_us_per_period"], "{:,.1f}"),
                  _pct(b["host_fmu_share_of_loop"])]]
        s.table(["per 5 ms period", "us", "share"], rows)
        s.text(f"{b['sim_time_s']:.2f} s simulated in {b['wall_time_s']:.2f} s wall: "
               f"{b['real_time_factor']:.2f}x real time for the whole run (pattern generation, plant "
               f"load and settle included, {b['outside_timed_phases_s']:.1f} s outside the loop "
               f"phases), {b['real_time_factor_loop']:.2f}x for the loop phases alone.")
        ph = R.get("physics_alone")
        if ph:
            st = ph["settings"]
            ps, ss = ph["plant_step_us_per_period"], ph["stepSimulation_us_per_physics_step"]
            s.text(f"Physics alone (Plant.step holding the standing pose, {ph['periods']} periods, "
                   f"physics_dt {st['physics_dt'] * 1e3:g} ms x {st['substeps_per_period']}, "
                   f"{st['solver_iterations']} solver iterations):")
            s.table(["physics", "median us", "p99", "max"], [
                ["Plant.step per 5 ms period", _f(ps["median"]), _f(ps["p99"]), _f(ps["max"])],
                ["stepSimulation per physics step", _f(ss["median"]), _f(ss["p99"]), _f(ss["max"])],
                ["Plant.step minus its stepSimulations", _f(ph["servo_commands_us_per_period"]), "", ""]])
            s.text(f"Physics-bound real-time factor (a free host and FMU): "
                   f"{ph['physics_bound_real_time_factor']:.2f}x.")
        S.append(s)

    ref, fo = R.get("reference"), R.get("fmpy")
    if (ref or fo) and fr:
        s = Section("4. Side by side: NumPy reference and fmpy against the FMU's own compute")
        step = fr["per_call_ns"]["fmi2DoStep"]
        if ref:
            t = ref["tick_us"]
            s.table(["per tick", "median us", "p99", "max", "/ FMU doStep"], [
                ["NumPy reference (tests/reference)", _f(t["median"], "{:,.1f}"),
                 _f(t["p99"], "{:,.1f}"), _f(t["max"], "{:,.1f}"),
                 f"{t['median'] * 1e3 / step['median']:,.0f}x"],
                ["FMU fmi2DoStep (C harness)", _f(step["median"] / 1e3, "{:,.2f}"),
                 _f(step["p99"] / 1e3, "{:,.2f}"), _f(step["max"] / 1e3, "{:,.2f}"), "1x"]])
            s.text(f"{ref['ticks_timed']} reference ticks on the recorded inputs (after "
                   f"{ref['warmup']} warm-up); its command against the FMU's: max |diff| "
                   f"{ref['max_abs_diff_cmd_q_vs_fmu']:.2g} rad.")
        if fo:
            pc = fo["per_call_ns"]
            rows = []
            for c in CALLS + ("period",):
                cv = fr["period_ns"]["median"] if c == "period" else fr["per_call_ns"][c]["median"]
                py = [pc[p][c]["median"] for p in ("high_level", "prealloc", "ctypes")]
                rows.append(["all six calls" if c == "period" else c, *map(_f, py), _f(cv),
                             f"{py[1] / cv:.1f}x" if cv > 0 else "n/a"])
            s.text(f"fmpy per call, median ns ({fo['ticks_per_path']:,} ticks per path, "
                   "interleaved, net of one perf_counter_ns read), against the same calls from C:")
            s.table(["call", "FMU2Slave.setReal & co", "fmi2SetReal + buffers", "bare ctypes",
                     "C (FMU alone)", "buffers / C"], rows)
            nc = fo["null_call_ns"]
            mp = pc["master"]
            s.text(f"Fixed cost of a call that does no work (fmi2GetBoolean, nvr = 0): "
                   f"FMU2Slave {nc['high_level']['median']:,.0f} ns, with buffers "
                   f"{nc['prealloc']['median']:,.0f} ns, bare ctypes {nc['ctypes']['median']:,.0f} ns; "
                   f"x 6 calls per period with buffers: {6 * nc['prealloc']['median'] / 1e3:.1f} us "
                   f"of Python/ctypes overhead against the FMU's own {fr['period_ns']['median'] / 1e3:.1f} us.",
                   f"The master's calls (StabilizerFMU, pybullet_host/stabilizer_fmu.py), medians: "
                   f"set_inputs {mp['fmu_set']['median'] / 1e3:.1f} us, step "
                   f"{mp['fmu_step']['median'] / 1e3:.1f} us, outputs {mp['fmu_get']['median'] / 1e3:.1f} "
                   f"us; {mp['period']['median'] / 1e3:.1f} us per period against "
                   f"{fr['period_ns']['median'] / 1e3:.1f} us of the same work from C "
                   f"({mp['period']['median'] / fr['period_ns']['median']:.1f}x).")
        S.append(s)

    cs = R.get("campaign")
    if cs:
        S.append(campaign_section(cs, env))
    if R.get("engines"):
        S.append(engines_section(R["engines"]))

    targets = R.get("targets") or []
    if targets:
        s = Section("Targets (figures, not tests)")
        s.table(["target", "measured", "met"],
                [[t["target"], t["measured"], "yes" if t["met"] else "NO"] for t in targets],
                ["<", "<", "<"])
        if R.get("notes"):
            s.text(*R["notes"])
        S.append(s)
    if R.get("errors"):
        s = Section("Parts that failed in this run")
        s.text(*[f"- {k}: {v}" for k, v in R["errors"].items()])
        S.append(s)
    return S


def engines_section(en: dict) -> Section:
    s = Section("6. The physics engines (bench/engines.py)")
    ph = en["physics"]
    s.text(f"Standing robot, {en['physics_steps']} physics steps of 1 ms held, median of 5 "
           "repeats:")
    s.table(["engine", "engine step us", "plant step us", "plant step / PyBullet's"],
            [[e, _f(ph[e]["engine_step_us"]), _f(ph[e]["plant_step_us"]),
              f"{ph[e]['plant_step_us'] / ph['pybullet']['plant_step_us']:.2f}"] for e in ph])
    cl = en["closed_loop"]
    s.text("The paper's walk in the closed loop (the PyBullet run is group 3's):")
    s.table(["engine", "walked", "real time, whole run", "real time, loop", "physics us/period",
             "of it the engine's step", "host + FMU us/period", "host + FMU share of loop",
             "all but the engine's step", "physics-bound limit"],
            [[e, "yes" if en["walked"][e] else "NO", f"{b['real_time_factor']:.2f}x",
              f"{b['real_time_factor_loop']:.2f}x", _f(b["per_period_us"]["physics"]),
              _f(b.get("engine_us_per_period")), _f(b["host_fmu_us_per_period"]),
              _pct(b["host_fmu_share_of_loop"]), _pct(b.get("not_engine_share_of_loop")),
              _f(b.get("physics_bound_real_time_factor"), "{:.2f}x")]
             for e, b in cl.items()])
    native = en.get("mujoco_native")
    if native is not None:
        where = ("C (mujoco_host/native.py)" if native == "c"
                 else "Python: the C library is not built")
        twin = (f"; the row '{PYTHON_TWIN}' is the same walk with their Python twins"
                if PYTHON_TWIN in cl else "")
        s.text(f"The MuJoCo plant's step loop and truth row ran in {where}{twin}.")
    s.text("Per 5 ms period of each closed loop, where the time goes (us):")
    s.table(["engine"] + list(next(iter(cl.values()))["per_period_us"]),
            [[e] + [_f(v) for v in b["per_period_us"].values()] for e, b in cl.items()])
    return s


def campaign_section(cs: dict, env: dict) -> Section:
    s = Section("5. Campaign throughput (validation.campaign on a Dask LocalCluster)")
    s.text(f"{cs['runs']} distinct closed-loop runs of equal cost (scenario {cs['scenario']}, "
           f"{cs['steps']} steps, {next(iter(cs['by_workers'].values()))['sim_time_s']:.2f} s "
           "simulated each), no run cache; cluster start and the workers' imports timed apart.")
    rows = []
    for n, v in cs["by_workers"].items():
        rows.append([n, _f(v["batch_wall_s"], "{:.1f}"), _f(v["runs_per_minute"], "{:.2f}"),
                     _f(v["run_wall_s_mean"], "{:.1f}"), _f(v["overhead_s_per_run"], "{:.2f}"),
                     _f(v["startup_s"], "{:.1f}")])
    s.table(["workers", "batch wall s", "runs / min", "one run, wall s",
             "outside runs, s / run", "cluster start s"], rows)
    eff = cs.get("scaling_efficiency")
    if eff is not None:
        w = cs["by_workers"]
        noisy = (" Above 100 %: the single-worker batch ran slower per run than the runs side "
                 "by side, i.e. the rest of the machine's load changed between the batches."
                 if eff > 1.0 else "")
        s.text(f"Scaling efficiency 1 -> 2 workers: {_pct(eff)} (rate(2) / (2 rate(1))); one "
               f"run takes {w[2]['run_wall_s_mean'] / w[1]['run_wall_s_mean']:.2f}x as long "
               f"when two run side by side (shared cores, caches and memory bandwidth, and "
               f"whatever else runs on the machine: load average {env.get('loadavg_start')} "
               f"at the start of the benchmark).{noisy} 'Outside runs': a run's share of the "
               f"batch's worker time not spent in master.run (scheduling, moving results, "
               f"storing them, and a worker idle at the batch's end). On a cluster the runs of "
               f"a batch spread over "
               f"all workers: about N x {_f(w[1]['runs_per_minute'], '{:.2f}')} x (this "
               f"node-level efficiency) runs per minute for N workers, as long as the batch "
               f"has N runs or more (README, Campaigns).")
    return s


def write(R: dict, out_dir: Path) -> str:
    sections = build_sections(R)
    text = render_text(sections)
    Path(out_dir, "bench.md").write_text(render_md(sections, "HRP4CStabilizer benchmark (make bench)"))
    clean = {k: v for k, v in R.items() if not k.startswith("_")}
    if "fmu_replay" in clean:
        clean["fmu_replay"] = {k: v for k, v in clean["fmu_replay"].items() if not k.startswith("_")}
    Path(out_dir, "bench.json").write_text(json.dumps(clean, indent=2, default=jsonable) + "\n")
    return text


