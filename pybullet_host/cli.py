"""Command line of the co-simulation: `python -m pybullet_host run ...` and `... demo`."""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from .disturbances import GaitPush, Push
from .master import BLOCKS, SCENARIOS, RunSettings, format_summary, run
from .plant_description import PROFILES
from .plant_interface import ENGINES
from .plant_model import Payload
from .sensors import AXES, GROUPS, SensorModel
from .terrain import Board, Flat, Slope, Tiles

DEFAULT_FMU = Path("build/HRP4CStabilizer.fmu")

TERRAIN_HELP = """terrain the robot walks on, knowing nothing of it:
  flat                              level ground (default)
  slope:DEG[:AZIMUTH_DEG[:START_M]] a constant slope of DEG degrees rising towards the azimuth
                                    (degrees from +x, default 0: uphill in the walking
                                    direction), through the origin; with START_M the ground is
                                    flat up to START_M metres along the azimuth
  tiles:AMP_M[:MAX_INCL_DEG[:TILE_M[:SEED[:START_M]]]]
                                    outdoor pavement of tilted tiles: tile-top heights uniform
                                    in +-AMP_M, each tile inclined by up to MAX_INCL_DEG
                                    (default 3) towards a random direction, square tiles of
                                    TILE_M (default 0.25), seed (default 0); with START_M the
                                    ground is flat for x < START_M
  board:HEIGHT_M:X_M:Y_M[:LENGTH_M:WIDTH_M]
                                    a board of HEIGHT_M at (X_M, Y_M), default 0.3 m x 0.3 m
  step:HEIGHT_M:X_M                 a step up of HEIGHT_M across the whole walk at x = X_M"""

PUSH_HELP = """a push: FORCE_N:AZIMUTH_DEG:WHEN:DURATION_S[:LINK], horizontal, AZIMUTH from
+x towards +y (0 forward, 90 to the left, 180 backward, -90 to the right), on LINK (default
BODY, the pelvis) at its origin. WHEN is a plant time in s, or sSTEP@PHASE: at PHASE (0 to 1)
of the single support of step STEP (1 = the first step), e.g. s3@0.5. Impulse = FORCE x
DURATION. Repeat for several pushes"""

STEP_LENGTH = 20.0   # m, the extent of a `step:` terrain beyond its edge


def parse_terrain(text: str):
    kind, *args = text.split(":")
    try:
        vals = [float(a) for a in args]
    except ValueError:
        raise argparse.ArgumentTypeError(f"terrain {text!r}: the values must be numbers") from None
    if kind == "flat" and not vals:
        return Flat()
    if kind == "slope" and 1 <= len(vals) <= 3:
        deg, az = (vals + [0.0])[:2]
        start = vals[2] if len(vals) == 3 else None
        return Slope(angle=math.radians(deg), direction=math.radians(az), start=start)
    if kind == "tiles" and 1 <= len(vals) <= 5:
        amp, incl, tile, seed = (vals + [3.0, 0.25, 0.0][len(vals) - 1:])[:4]
        if seed != int(seed):
            raise argparse.ArgumentTypeError(f"terrain {text!r}: the seed must be a whole number")
        start = vals[4] if len(vals) == 5 else None
        try:
            return Tiles(amplitude=amp, max_inclination=math.radians(incl), tile=tile,
                         seed=int(seed), start=start)
        except ValueError as e:
            raise argparse.ArgumentTypeError(f"terrain {text!r}: {e}") from None
    if kind == "pavement":
        raise argparse.ArgumentTypeError(
            f"terrain {text!r}: the height-field pavement was replaced by a pavement of tilted "
            f"tiles, tiles:AMP_M[:MAX_INCL_DEG[:TILE_M[:SEED[:START_M]]]]")
    if kind == "board" and len(vals) in (3, 5):
        h, x, y, *size = vals
        return Board(thickness=h, center=(x, y), size=tuple(size) if size else (0.3, 0.3))
    if kind == "step" and len(vals) == 2:
        h, x = vals
        return Board(thickness=h, center=(x + STEP_LENGTH / 2, 0.0), size=(STEP_LENGTH, STEP_LENGTH))
    raise argparse.ArgumentTypeError(f"terrain {text!r} not understood\n{TERRAIN_HELP}")


def parse_push(text: str) -> Push | GaitPush:
    parts = text.split(":")
    if len(parts) not in (4, 5):
        raise argparse.ArgumentTypeError(f"push {text!r}: need FORCE:AZIMUTH:WHEN:DURATION[:LINK]")
    when = parts[2]
    try:
        force, az, duration = float(parts[0]), float(parts[1]), float(parts[3])
        if when.startswith("s") and "@" in when:
            step_text, phase_text = when[1:].split("@", 1)
            step, phase = int(step_text), float(phase_text)
            start = None
        else:
            start = float(when)
    except ValueError:
        raise argparse.ArgumentTypeError(f"push {text!r}: the values must be numbers, WHEN a "
                                         "time or sSTEP@PHASE") from None
    a = math.radians(az)
    common = dict(force=force, direction=(math.cos(a), math.sin(a), 0.0), duration=duration,
                  link=parts[4] if len(parts) == 5 else "BODY")
    try:
        if start is None:
            return GaitPush(step=step, phase=phase, **common)
        return Push(start=start, **common)
    except ValueError as e:
        raise argparse.ArgumentTypeError(f"push {text!r}: {e}") from None


def parse_payload(text: str) -> Payload:
    parts = text.split(":")
    if len(parts) not in (2, 5):
        raise argparse.ArgumentTypeError(f"payload {text!r}: need LINK:KG[:X:Y:Z]")
    try:
        mass = float(parts[1])
        offset = tuple(float(v) for v in parts[2:]) or (0.0, 0.0, 0.0)
        return Payload(link=parts[0], mass=mass, offset=offset)
    except ValueError as e:
        raise argparse.ArgumentTypeError(f"payload {text!r}: {e}") from None


def parse_group_values(items, what, cast=float, per_axis=True):
    """GROUP=VALUE or GROUP.AXIS=VALUE items -> {group: value or per-axis list}. Groups: q,
    gyro, acc, ft_R, ft_L, ft (both F/T sensors); axes: x y z (gyro, acc), fx fy fz mx my mz
    (F/T), joint names (q). A group's value applies to all its axes; an axis item sets one
    (the group's other axes 0, or the group's value if given first)."""
    out = {}
    for item in items or ():
        if "=" not in item:
            raise argparse.ArgumentTypeError(f"--{what} {item!r}: need GROUP=VALUE or "
                                             "GROUP.AXIS=VALUE")
        key, v = item.split("=", 1)
        g, _, axis = key.partition(".")
        if g not in GROUPS and g != "ft":
            raise argparse.ArgumentTypeError(f"--{what} {item!r}: unknown sensor group {g!r}; "
                                             f"one of {', '.join(GROUPS)}, ft")
        try:
            value = cast(v)
        except ValueError:
            raise argparse.ArgumentTypeError(f"--{what} {item!r}: {v!r} is not a number") from None
        if not axis:
            out[g] = value
            continue
        if not per_axis:
            raise argparse.ArgumentTypeError(f"--{what} {item!r}: set per group, not per axis")
        names = AXES["ft_R" if g == "ft" else g]
        if axis not in names:
            raise argparse.ArgumentTypeError(f"--{what} {item!r}: group {g} has no axis "
                                             f"{axis!r}; one of {', '.join(names)}")
        current = out.get(g, 0.0)
        vec = list(current) if isinstance(current, list) else [current] * len(names)
        vec[names.index(axis)] = value
        out[g] = vec
    return out


def parse_param(text: str):
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"--param {text!r}: need NAME=VALUE")
    name, value = text.split("=", 1)
    low = value.lower()
    if low in ("true", "false"):
        return name, low == "true"
    try:
        v = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--param {text!r}: the value must be a number, "
                                         "true or false") from None
    return name, int(v) if v.is_integer() and "." not in value and "e" not in low else v


def parse_param_at(text: str):
    t, sep, assignment = text.partition(":")
    try:
        t = float(t)
    except ValueError:
        t = None
    if not sep or t is None:
        raise argparse.ArgumentTypeError(f"--param-at {text!r}: need T:NAME=VALUE, T in s")
    return t, dict([parse_param(assignment)])


def _run_arguments(p: argparse.ArgumentParser):
    g = p.add_argument_group("walking pattern")
    g.add_argument("--scenario", choices=sorted(SCENARIOS), default="walk",
                   help="walk: the paper's 0.265 m / 1.1 s walk; outdoor: 0.2 m / 1.2 s; "
                        "turn90: a 90 degree clockwise turn while walking; stand; "
                        "step_in_place (default walk); the pattern generator's names "
                        "paper_walk and outdoor_walk are accepted as well")
    g.add_argument("--steps", type=int, help="number of steps (default: the scenario's)")
    g.add_argument("--step-length", type=float, help="m (default: the scenario's)")
    g.add_argument("--period", type=float, help="s per step (default: the scenario's)")
    g.add_argument("--ds-ratio", type=float, help="share of double support in a step (default 0.2)")
    g.add_argument("--stand-start", type=float,
                   help="s of standing before the first step (default: the scenario's)")
    g.add_argument("--stand-end", type=float,
                   help="s of standing after the last step (default: the scenario's)")
    g.add_argument("--zc", type=float, help="CoM height of the pattern, m (default 0.79: this "
                                            "model's CoM is 0.846 m with straight legs)")
    g.add_argument("--turn", type=float, metavar="DEG",
                   help="total turn of the turning scenario (turn90), degrees, + to the left "
                        "(counter-clockwise), - to the right (default -90)")
    g.add_argument("--pattern", type=Path, metavar="FILE",
                   help="run this pattern trace file (python -m walking_pattern --out FILE) "
                        "instead of a scenario; the gait options above are then ignored")
    g = p.add_argument_group("stabilizer")
    g.add_argument("--stabilizer", choices=("on", "off"), default="on",
                   help="off: every block disabled, the FMU passes the pattern through")
    g.add_argument("--disable", nargs="+", choices=BLOCKS, default=(), metavar="BLOCK",
                   help=f"switch blocks off with the stabilizer on: {', '.join(BLOCKS)}")
    g.add_argument("--param", action="append", type=parse_param, default=[], metavar="NAME=VALUE",
                   help="set an FMU parameter (names as in modelDescription.xml), repeatable")
    g.add_argument("--param-at", action="append", type=parse_param_at, default=[],
                   metavar="T:NAME=VALUE", help="set a tunable FMU parameter from the tick at "
                   "T s on (e.g. 4:lipm.p_aux.x=0.02, the step of IV-B), repeatable")
    g.add_argument("--fmu", type=Path, default=DEFAULT_FMU, help=f"default {DEFAULT_FMU}")
    g = p.add_argument_group("plant")
    _engine_argument(g)
    g.add_argument("--plant", choices=sorted(PROFILES), default="compliant",
                   help="plant profile: compliant (default: foot bush between the ankle F/T "
                        "sensor and the sole) or rigid (no bush: the plant of the first releases)")
    g.add_argument("--bush-scale", type=float, default=1.0, metavar="F",
                   help="foot bush stiffness (roll, pitch, vertical) x F (plant sensitivity)")
    g.add_argument("--payload", action="append", type=parse_payload, default=[],
                   metavar="LINK:KG[:X:Y:Z]", help="a load of KG fixed to LINK (e.g. "
                   "CHEST_Y_LINK:3.5) at its centre of mass, or offset by X Y Z m in the link "
                   "frame; the FMU is not told of it; repeatable")
    g.add_argument("--terrain", type=parse_terrain, default=Flat(), help=TERRAIN_HELP)
    g.add_argument("--push", action="append", type=parse_push, default=[], help=PUSH_HELP)
    g.add_argument("--noise", nargs="+", metavar="GROUP[.AXIS]=STD",
                   help="white sensor noise, standard deviation per group or axis (q rad, "
                        "gyro rad/s, acc m/s^2, ft_R/ft_L/ft N and N.m); axes x y z, "
                        "fx fy fz mx my mz, or a joint name: e.g. acc.x=0.05 ft.fz=2")
    g.add_argument("--bias", nargs="+", metavar="GROUP[.AXIS]=VALUE",
                   help="constant sensor bias, per group or axis as --noise: e.g. acc.x=0.1 "
                        "gyro.y=0.005")
    g.add_argument("--delay", nargs="+", metavar="GROUP=N", help="delay in 5 ms periods")
    g.add_argument("--dropout", nargs="+", metavar="GROUP=P",
                   help="probability that a sample is lost (the last one repeats)")
    g.add_argument("--seed", type=int, default=0, help="seed of the sensor noise (default 0)")
    g.add_argument("--mass-scale", type=float, default=1.0,
                   help="scale the plant's link masses (the FMU keeps the nominal mass)")
    g.add_argument("--solver-iterations", type=int,
                   help="PyBullet solver iterations per 1 ms step (default 15)")
    g.add_argument("--servo-every-joint", action="store_true",
                   help="PyBullet: a position motor on every joint, also on the neck, face, arm "
                        "and hand joints the pattern holds still (by default those are fixed "
                        "joints at their reference: the same rigid joint, without the motor's "
                        "cost)")
    g.add_argument("--physics-dt", type=float, default=1e-3, metavar="S",
                   help="physics step (s, default 0.001; it must divide the 5 ms control "
                        "period): a stiffer foot bush (--bush-scale) needs a shorter one")
    g = p.add_argument_group("output")
    g.add_argument("--out", type=Path, default=Path("build/runs"), help="output folder")
    g.add_argument("--name", default="trace", help="trace file name (default trace)")
    g.add_argument("--snapshot", type=float, nargs="+", default=(), metavar="T",
                   help="save a PNG of the robot at these times (s)")
    g.add_argument("--gui", action="store_true", help="open the PyBullet window")
    g.add_argument("--no-progress", action="store_true", help="no progress bar")


def _engine_argument(g) -> None:
    g.add_argument("--engine", choices=ENGINES, default="pybullet",
                   help="physics engine of the plant: pybullet (default) or mujoco (the same "
                        "robot, plant description and terrain; no --gui)")


def settings_from(args) -> RunSettings:
    noise = parse_group_values(args.noise, "noise")
    bias = parse_group_values(args.bias, "bias")
    delay = parse_group_values(args.delay, "delay", int, per_axis=False)
    dropout = parse_group_values(args.dropout, "dropout", per_axis=False)
    sensor_model = (SensorModel(noise=noise or None, bias=bias or None, delay=delay or None,
                                dropout=dropout or None, seed=args.seed)
                    if (noise or bias or delay or dropout) else None)
    return RunSettings(scenario=args.scenario, steps=args.steps, step_length=args.step_length,
                       period=args.period, ds_ratio=args.ds_ratio, z_c=args.zc,
                       turn_angle=None if args.turn is None else math.radians(args.turn),
                       pattern_file=None if args.pattern is None else str(args.pattern),
                       plant=args.plant, engine=args.engine, bush_scale=args.bush_scale,
                       payloads=tuple(args.payload),
                       stand_start=args.stand_start, stand_end=args.stand_end,
                       parameter_schedule=tuple(args.param_at),
                       stabilizer=args.stabilizer == "on", disable=tuple(args.disable),
                       fmu_parameters=dict(args.param), terrain=args.terrain,
                       pushes=list(args.push), sensor_model=sensor_model,
                       mass_scale=args.mass_scale, solver_iterations=args.solver_iterations,
                       physics_dt=args.physics_dt, lock_still_joints=not args.servo_every_joint,
                       gui=args.gui,
                       progress=False if args.no_progress else None,
                       snapshot_times=tuple(args.snapshot))


def cmd_run(args) -> int:
    if not args.fmu.exists():
        print(f"error: {args.fmu} does not exist: build it with `make fmu`", file=sys.stderr)
        return 2
    result = run(settings_from(args), args.fmu, out_dir=args.out, name=args.name)
    text = format_summary(result.summary)
    print(text)
    print(f"trace: {result.trace_path}")
    return 0


def cmd_demo(args) -> int:
    from .demo import demo
    return demo(args.fmu, args.out, steps=args.steps, engine=args.engine)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m pybullet_host",
        description="Co-simulate the HRP4CStabilizer FMU (fmpy) against the PyBullet HRP-4C "
                    "plant: every 5 ms the plant's sensors and the walking pattern go into the "
                    "FMU, its joint commands to the servos. Writes a trace (CSV of every FMU "
                    "input and output and the simulator's ground truth, with a JSON sidecar).")
    sub = parser.add_subparsers(dest="command", required=True)
    p_run = sub.add_parser("run", help="one closed-loop run",
                           formatter_class=argparse.RawTextHelpFormatter)
    _run_arguments(p_run)
    p_run.set_defaults(func=cmd_run)
    p_demo = sub.add_parser("demo", help="the paper's walk with the stabilizer on: trace, "
                                         "figures like the paper's Figs. 12-13, a snapshot and "
                                         "a summary")
    p_demo.add_argument("--fmu", type=Path, default=DEFAULT_FMU)
    p_demo.add_argument("--out", type=Path, default=Path("build/demo"))
    p_demo.add_argument("--steps", type=int, default=10)
    _engine_argument(p_demo)
    p_demo.set_defaults(func=cmd_demo)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, KeyError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
