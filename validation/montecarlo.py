"""Monte Carlo robustness: over random terrain, pushes, sensor errors and mass errors, how often
does the robot walk, with the stabilizer on and off, and how sure are we?

    python -m validation montecarlo --trials N --seed S [--steps K] [--factors GROUP ...]
                                    [--workers N | --scheduler ADDRESS] [--cache DIR]
    make montecarlo TRIALS=N SEED=S

Each trial draws one sample of the conditions below and runs the outdoor pattern (0.2 m /
1.2 s steps, K steps) on it twice, stabilizer on and off: the comparison is paired, sample by
sample. A trial succeeds when the robot walks every planned step without falling. The report
(montecarlo_report.py) gives the success rates overall, per factor and per terrain kind with 95 %
Wilson intervals, a plot of success against each factor, the worst failures with the command
that repeats each, and on against off (Newcombe's paired interval, exact McNemar test).

Trial i draws from its own random stream, numpy's default generator seeded with (S, i): it is
the same sample in every campaign of seed S, whatever N, so a campaign of 200 trials contains
the 100 of a campaign of 100 and the run cache reuses them. Every value is drawn in a fixed
order whatever --factors says (a group left out keeps its nominal value, the others their
draws). Values are rounded to the digits that the printed command carries
(campaign.command_line writes 6 significant digits), so each command repeats its run exactly.

The distributions (FACTORS holds them as the report prints them):
- terrain: one kind per trial, uniform among flat, slope, tiles, board;
  - slope: angle U(-5, 5) deg (negative: downhill), the direction of steepest ascent
    U(-60, 60) deg from the walking direction; flat ground up to the hinge line, which crosses
    the path 0.3 m ahead (between the first and second footsteps);
  - tiles: tilted paving tiles of 0.25 m, tile-top heights uniform in +-A with A U(0, 6) mm,
    each tilted by up to I with I U(0, 4) deg, a random layout; flat ground for x < 0.1 m;
  - board: a 0.3 m x 0.3 m board of height U(5, 30) mm, centred at x U(0.2, 1.0) m along the
    path and y U(-0.2, 0.2) m across it: under one foot, both, or an edge;
- push: one 0.1 s push at the pelvis, impulse U(0, 10) N s, horizontal, direction U(-180, 180)
  deg from the walking direction, starting at phase U(0, 1) of the single support of step
  U{1, ..., K};
- sensors: biases, per axis, gyro N(0, 0.003) rad/s, accelerometer N(0, 0.05) m/s^2, each F/T
  sensor N(0, 2) N on forces and N(0, 0.2) N m on moments; white noise of U(0, 2) x (encoders
  1e-4 rad, gyro 0.005 rad/s, accelerometer 0.05 m/s^2, F/T 1 N and 1 N m) (1 sigma), seeded;
- mass: the plant's masses x U(0.9, 1.1) (the FMU keeps the nominal model), and a payload of
  U(0, 4) kg on the chest (CHEST_Y_LINK) offset by U(-0.1, 0.1) m in x and y and U(0, 0.2) m
  in z of the link's frame (the FMU is not told of it).
The ranges reach past what the stabilizer survives (the outdoor and push-recovery sections'
bisections find its limits one factor at a time) so that the rates move across each range.
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pybullet_host.disturbances import GaitPush
from pybullet_host.master import RunSettings, completed
from pybullet_host.plant_model import Payload
from pybullet_host.sensors import SensorModel
from pybullet_host.terrain import Board, Slope, Tiles

from .campaign import Job
from .campaign_cli import (add_campaign_arguments, campaign_text, check_campaign_arguments,
                           open_campaign)

SCENARIO = "outdoor"
STEPS = 6
GROUPS = ("terrain", "push", "sensors", "mass")
TERRAINS = ("flat", "slope", "tiles", "board")
SLOPE_HINGE_X = 0.3          # m along the path where the slope's hinge line crosses it
TILE = 0.25                  # m
TILES_START = 0.1            # m
BOARD_SIZE = (0.3, 0.3)      # m
PUSH_DURATION = 0.1          # s
PAYLOAD_LINK = "CHEST_Y_LINK"
NOMINAL_NOISE = {"q": 1e-4, "gyro": 0.005, "acc": 0.05, "ft": 1.0}


@dataclass(frozen=True)
class Factor:
    """One sampled quantity as the report names it: key of Sample.factors, label, unit, its
    group (--factors), its distribution in words, the terrain kind of the factors that exist
    only on one, and the bounds of a uniform draw (the report's bins span them; None: the
    values drawn)."""
    key: str
    label: str
    unit: str
    group: str
    distribution: str
    terrain: str | None = None
    bounds: tuple | None = None


FACTORS = (
    Factor("terrain", "terrain kind", "", "terrain", "uniform: flat, slope, tiles, board"),
    Factor("slope_deg", "slope angle (+ uphill)", "deg", "terrain", "U(-5, 5)", "slope",
           (-5.0, 5.0)),
    Factor("slope_dir_deg", "slope direction from the path", "deg", "terrain", "U(-60, 60)",
           "slope", (-60.0, 60.0)),
    Factor("tile_amp_mm", "tile height amplitude", "mm", "terrain", "U(0, 6)", "tiles",
           (0.0, 6.0)),
    Factor("tile_incl_deg", "tile inclination, largest", "deg", "terrain", "U(0, 4)", "tiles",
           (0.0, 4.0)),
    Factor("board_mm", "board height", "mm", "terrain", "U(5, 30)", "board", (5.0, 30.0)),
    Factor("board_x_m", "board centre along the path", "m", "terrain", "U(0.2, 1.0)", "board",
           (0.2, 1.0)),
    Factor("board_y_m", "board centre across the path", "m", "terrain", "U(-0.2, 0.2)", "board",
           (-0.2, 0.2)),
    Factor("push_Ns", "push impulse", "N s", "push", "U(0, 10), 0.1 s at the pelvis", None,
           (0.0, 10.0)),
    Factor("push_az_deg", "push direction from the path", "deg", "push", "U(-180, 180)", None,
           (-180.0, 180.0)),
    Factor("push_step", "push during step", "", "push", "U{1, ..., K}"),
    Factor("push_phase", "push start, phase of single support", "", "push", "U(0, 1)", None,
           (0.0, 1.0)),
    Factor("gyro_bias", "gyro bias |b|", "rad/s", "sensors", "N(0, 0.003) per axis"),
    Factor("acc_bias", "accelerometer bias |b|", "m/s^2", "sensors", "N(0, 0.05) per axis"),
    Factor("ft_force_bias", "F/T force bias |b|, larger foot", "N", "sensors",
           "N(0, 2) per force axis, N(0, 0.2) N m per moment axis, each sensor"),
    Factor("noise_scale", "sensor noise x nominal", "", "sensors",
           "U(0, 2) x (1e-4 rad, 0.005 rad/s, 0.05 m/s^2, 1 N | N m)", None, (0.0, 2.0)),
    Factor("mass_scale", "plant mass scale", "", "mass", "U(0.9, 1.1)", None, (0.9, 1.1)),
    Factor("payload_kg", "chest payload", "kg", "mass",
           "U(0, 4) at U(-0.1, 0.1), U(-0.1, 0.1), U(0, 0.2) m", None, (0.0, 4.0)),
)


@dataclass
class Sample:
    """One trial: its index, the values drawn (Sample.factors, by Factor.key, only those that
    apply: a slope angle only on a slope, nothing of a group left out) and the settings of its
    run with the stabilizer on (`settings(False)` for the off run)."""
    trial: int
    seed: int
    factors: dict
    on: RunSettings = field(repr=False)

    def settings(self, stabilizer: bool) -> RunSettings:
        return self.on if stabilizer else dataclasses.replace(self.on, stabilizer=False)

    def job(self, stabilizer: bool) -> Job:
        return Job(f"mc_s{self.seed}_t{self.trial:04d}_{'on' if stabilizer else 'off'}",
                   self.settings(stabilizer))


def draw(trial: int, seed: int, steps: int = STEPS, groups=GROUPS,
         scenario: str = SCENARIO) -> Sample:
    """The sample of trial `trial` of a campaign seeded `seed` (module docstring)."""
    unknown = set(groups) - set(GROUPS)
    if unknown:
        raise ValueError(f"unknown factor groups {sorted(unknown)}; groups: {', '.join(GROUPS)}")
    if steps < 1:
        raise ValueError(f"a Monte Carlo walk needs at least 1 step, not {steps}")
    if trial < 0 or seed < 0:
        raise ValueError("trial and seed must be non-negative")
    rng = np.random.default_rng([seed, trial])

    # Rounded to what the command prints; + 0.0 turns a rounded -0.0 into 0.0, which is how
    # the command line reads an axis it does not print.
    def u(lo, hi, decimals):
        return round(float(rng.uniform(lo, hi)), decimals) + 0.0

    def normal(sigma, n, decimals):
        return [round(float(x), decimals) + 0.0 for x in rng.normal(0.0, sigma, n)]

    # The draws, always all of them and in this order (see the module docstring).
    kind = TERRAINS[int(rng.integers(len(TERRAINS)))]
    slope_deg, slope_dir = u(-5.0, 5.0, 2), u(-60.0, 60.0, 1)
    tile_amp, tile_incl, tile_seed = u(0.0, 0.006, 4), u(0.0, 4.0, 2), int(rng.integers(2**31))
    board_h, board_x, board_y = u(0.005, 0.030, 4), u(0.2, 1.0, 3), u(-0.2, 0.2, 3)
    push_force = round(u(0.0, 10.0, 6) / PUSH_DURATION, 1)
    push_az, push_step, push_phase = u(-180.0, 180.0, 1), int(rng.integers(1, steps + 1)), \
        u(0.0, 1.0, 2)
    gyro_b, acc_b = normal(0.003, 3, 5), normal(0.05, 3, 4)
    ft_b = {side: normal(2.0, 3, 2) + normal(0.2, 3, 3) for side in ("ft_R", "ft_L")}
    noise_scale, sensor_seed = u(0.0, 2.0, 2), int(rng.integers(2**31))
    mass_scale = u(0.9, 1.1, 3)
    payload_kg = u(0.0, 4.0, 2)
    payload_at = (u(-0.1, 0.1, 3), u(-0.1, 0.1, 3), u(0.0, 0.2, 3))

    f, kw = {}, {}
    if "terrain" in groups:
        f["terrain"] = kind
        if kind == "slope":
            d = math.radians(slope_dir)
            kw["terrain"] = Slope(angle=math.radians(slope_deg), direction=d,
                                  start=round(SLOPE_HINGE_X * math.cos(d), 3))
            f.update(slope_deg=slope_deg, slope_dir_deg=slope_dir)
        elif kind == "tiles":
            kw["terrain"] = Tiles(amplitude=tile_amp, max_inclination=math.radians(tile_incl),
                                  tile=TILE, seed=tile_seed, start=TILES_START)
            f.update(tile_amp_mm=round(1000.0 * tile_amp, 1), tile_incl_deg=tile_incl)
        elif kind == "board":
            kw["terrain"] = Board(thickness=board_h, size=BOARD_SIZE, center=(board_x, board_y))
            f.update(board_mm=round(1000.0 * board_h, 1), board_x_m=board_x, board_y_m=board_y)
    if "push" in groups:
        a = math.radians(push_az)
        if push_force > 0:
            kw["pushes"] = [GaitPush(force=push_force, direction=(math.cos(a), math.sin(a), 0.0),
                                     step=push_step, phase=push_phase, duration=PUSH_DURATION)]
        f.update(push_Ns=round(push_force * PUSH_DURATION, 2), push_az_deg=push_az,
                 push_step=push_step, push_phase=push_phase)
    if "sensors" in groups:
        bias = {g: v for g, v in (("gyro", gyro_b), ("acc", acc_b), *ft_b.items()) if any(v)}
        # Rounded so that the command shows 0.0875, not the product's 0.08750000000000001.
        noise = ({g: round(s * noise_scale, 9) for g, s in NOMINAL_NOISE.items()}
                 if noise_scale > 0 else None)
        kw["sensor_model"] = SensorModel(noise=noise, bias=bias or None, seed=sensor_seed)
        f.update(gyro_bias=math.hypot(*gyro_b), acc_bias=math.hypot(*acc_b),
                 ft_force_bias=max(math.hypot(*v[:3]) for v in ft_b.values()),
                 noise_scale=noise_scale)
    if "mass" in groups:
        kw["mass_scale"] = mass_scale
        if payload_kg > 0:
            kw["payloads"] = (Payload(PAYLOAD_LINK, payload_kg, payload_at),)
        f.update(mass_scale=mass_scale, payload_kg=payload_kg)
    on = RunSettings(scenario=scenario, steps=steps, stabilizer=True, progress=False, **kw)
    return Sample(trial, seed, f, on)


@dataclass
class Trial:
    """A sample and its two runs' summaries and commands."""
    sample: Sample
    on: dict
    off: dict
    command_on: str
    command_off: str

    @property
    def on_walked(self) -> bool:
        return completed(self.on)

    @property
    def off_walked(self) -> bool:
        return completed(self.off)


def run_trials(campaign, samples: list[Sample], desc: str = "monte carlo") -> list[Trial]:
    """Both runs of every sample through the campaign, in one batch."""
    jobs = [s.job(on) for s in samples for on in (True, False)]
    outs = campaign.run(jobs, desc)
    trials = []
    for s in samples:
        on, off = outs[s.job(True).name], outs[s.job(False).name]
        trials.append(Trial(s, on.summary, off.summary, on.command, off.command))
    return trials


def main(argv=None) -> int:
    from . import montecarlo_report
    parser = argparse.ArgumentParser(prog="python -m validation montecarlo",
                                     description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--trials", type=int, required=True, help="number of samples (each "
                        "runs twice: stabilizer on and off)")
    parser.add_argument("--seed", type=int, required=True,
                        help="campaign seed: trial i draws from the stream (seed, i)")
    parser.add_argument("--steps", type=int, default=STEPS,
                        help=f"steps of the outdoor pattern per run (default {STEPS})")
    parser.add_argument("--factors", nargs="+", choices=GROUPS, default=list(GROUPS),
                        help="the factor groups to sample (the others stay nominal; default all)")
    add_campaign_arguments(parser, Path("build/montecarlo"))
    args = parser.parse_args(argv)
    check_campaign_arguments(parser, args)
    if args.trials < 1:
        parser.error(f"--trials must be at least 1, not {args.trials}")
    if args.seed < 0:
        parser.error(f"--seed must be non-negative, not {args.seed}")
    if args.steps < 1:
        parser.error(f"--steps must be at least 1, not {args.steps}")
    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    samples = [draw(i, args.seed, args.steps, tuple(args.factors)) for i in range(args.trials)]
    with open_campaign(args, args.out / "runs") as campaign:
        trials = run_trials(campaign, samples)
        done = campaign_text(campaign, time.perf_counter() - t0)
    meta = {"trials": args.trials, "seed": args.seed, "steps": args.steps,
            "scenario": SCENARIO, "factors": list(args.factors), "campaign": done,
            "fmu": str(args.fmu)}
    path = montecarlo_report.write(args.out, trials, meta)
    print(montecarlo_report.summary_text(trials))
    print(done)
    print(f"wrote {path}")
    return 0


__all__ = ["FACTORS", "GROUPS", "Sample", "Trial", "draw", "run_trials", "walked"]
