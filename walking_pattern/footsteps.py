"""Footstep plans: where each sole stands and when, for the walking scenarios of the project.

A plan is a list of footsteps (sole poses on flat ground, z = 0) and a timeline of support
phases on the sample grid of the pattern (period ``dt``). Every phase boundary is an integer
number of samples, so the contact flags of the pattern change exactly on a sample.

Timeline of a walk of n steps (``T`` the step period, ``r`` the double-support ratio):

    stand (t_stand_start, DS, ZMP between the feet)
    weight shift (shift_time, DS, ZMP from between the feet onto the first support sole)
    n x [ single support (1 - r) T: one foot swings to its next footstep
          double support r T: ZMP from the old support sole to the new one ]
      (after the last step the ZMP goes back between the feet, over shift_time)
    stand (t_stand_end, DS)

So the robot starts and ends standing in double support, long enough for a plant to settle.

Footsteps follow a centre line: frame F_0 = (0, 0, 0) is midway between the initial feet,
F_k = F_{k-1} Rz(dpsi_k/2) Trans(a_k, 0) Rz(dpsi_k/2) (the chord of an arc of turning
dpsi_k), and footstep k is F_k shifted by half the foot separation to its side. The
separation is the model's hip distance, so the legs stand vertical in the frontal plane. With
advances a_k = L for k < n and a_n = 0, the first step moves the swing foot by L, the middle
ones by 2 L (a stride) and the last brings the feet side by side.

Scenarios (``make_plan``): ``paper_walk`` (0.265 m / 1.1 s, Kajita 2010 IV-A), ``outdoor_walk``
(0.2 m / 1.2 s, IV-C), ``turn90`` (a 90 degree clockwise turn while walking, yaw turning on the
middle steps), ``stand`` and ``step_in_place``.

Units: m, s, rad. Sides: "R" and "L".
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

SIDES = ("R", "L")
SCENARIOS = ("paper_walk", "outdoor_walk", "turn90", "stand", "step_in_place")


def wrap_angle(a: float) -> float:
    """a mapped to (-pi, pi] (docs/controller.md §1)."""
    w = math.remainder(a, 2.0 * math.pi)
    return math.pi if w == -math.pi else w


@dataclass(frozen=True)
class Footstep:
    """A sole pose on the ground: sole origin (x, y) at z = 0, yaw; the sole is flat."""
    side: str
    x: float
    y: float
    yaw: float


@dataclass(frozen=True)
class Phase:
    """One support phase, samples [k_start, k_end) of the pattern (the last phase also owns
    the final sample).

    kind: "DS" (both feet on the ground) or "SS" (one foot swings).
    stance: footstep index each side stands on, -1 for the swinging side; in the order SIDES.
    swing_side, swing_from, swing_to: the swinging foot and its footsteps (None, -1, -1 in DS).
    zmp_start, zmp_end: the ZMP reference goes from the mean of the ZMP points of the footsteps
    zmp_start to that of zmp_end during the phase (equal in single support and standing).
    """
    kind: str
    k_start: int
    k_end: int
    stance: tuple
    zmp_start: tuple
    zmp_end: tuple
    swing_side: str | None = None
    swing_from: int = -1
    swing_to: int = -1


@dataclass(frozen=True)
class GaitParameters:
    """The parameters of a plan. Times in s, lengths in m, angles in rad."""
    n_steps: int = 8
    step_length: float = 0.265    # advance of the centre line per step (half a stride)
    period: float = 1.1           # one step: single support + double support
    ds_ratio: float = 0.2         # double-support fraction of the period
    t_stand_start: float = 1.0    # standing before the first weight shift
    t_stand_end: float = 1.0      # standing after the feet are back side by side
    shift_time: float = 0.6       # first weight shift onto the support foot, and the last one back
    turn_angle: float = 0.0       # total yaw change over the turning steps (clockwise < 0)
    first_swing: str = "R"        # the foot that moves first
    dt: float = 0.005             # sample period of the pattern

    def validate(self) -> None:
        if self.n_steps < 0:
            raise ValueError("n_steps must be >= 0")
        if self.period <= 0 or not 0.0 < self.ds_ratio < 1.0:
            raise ValueError("period must be > 0 and ds_ratio in (0, 1)")
        if min(self.t_stand_start, self.t_stand_end) < 0 or self.shift_time <= 0:
            raise ValueError("standing times must be >= 0 and shift_time > 0")
        if self.first_swing not in SIDES:
            raise ValueError(f"first_swing must be one of {SIDES}")
        if self.dt <= 0:
            raise ValueError("dt must be > 0")
        for name in ("period", "shift_time"):
            if round(getattr(self, name) / self.dt) < 1:
                raise ValueError(f"{name} is shorter than one sample")
        if self.n_steps and (round(self.period * self.ds_ratio / self.dt) < 1
                             or round(self.period * (1 - self.ds_ratio) / self.dt) < 1):
            raise ValueError("single and double support must each last at least one sample")


# Defaults per scenario; the CLI and make_plan start from these and override what is given.
SCENARIO_DEFAULTS = {
    "paper_walk": GaitParameters(n_steps=8, step_length=0.265, period=1.1),
    "outdoor_walk": GaitParameters(n_steps=8, step_length=0.2, period=1.2),
    # 90 degrees clockwise over the 6 middle steps (15 degrees per step), shorter steps.
    "turn90": GaitParameters(n_steps=8, step_length=0.15, period=1.1, turn_angle=-math.pi / 2),
    "stand": GaitParameters(n_steps=0, step_length=0.0, t_stand_start=2.5, t_stand_end=2.5),
    "step_in_place": GaitParameters(n_steps=6, step_length=0.0, period=1.1),
}


@dataclass(frozen=True)
class FootstepPlan:
    scenario: str
    params: GaitParameters
    foot_separation: float
    footsteps: tuple        # Footstep; 0 and 1 the initial right and left soles
    phases: tuple           # Phase, contiguous from sample 0

    @property
    def dt(self) -> float:
        return self.params.dt

    @property
    def n_samples(self) -> int:
        """Samples 0 .. k_end of the last phase, both ends included."""
        return self.phases[-1].k_end + 1

    @property
    def duration(self) -> float:
        return self.phases[-1].k_end * self.params.dt

    def times(self) -> np.ndarray:
        return np.arange(self.n_samples) * self.params.dt

    def phase_index(self) -> np.ndarray:
        """Index of the phase of every sample (int array, length n_samples)."""
        index = np.empty(self.n_samples, dtype=int)
        for i, phase in enumerate(self.phases):
            index[phase.k_start:phase.k_end] = i
        index[-1] = len(self.phases) - 1
        return index

    def to_dict(self) -> dict:
        return {
            "scenario": self.scenario,
            "params": dataclasses.asdict(self.params),
            "foot_separation": self.foot_separation,
            "footsteps": [dataclasses.asdict(f) for f in self.footsteps],
            "phases": [dataclasses.asdict(p) for p in self.phases],
        }

    @staticmethod
    def from_dict(data: dict) -> "FootstepPlan":
        phases = []
        for p in data["phases"]:
            p = dict(p)
            for key in ("stance", "zmp_start", "zmp_end"):
                p[key] = tuple(p[key])
            phases.append(Phase(**p))
        return FootstepPlan(scenario=data["scenario"],
                            params=GaitParameters(**data["params"]),
                            foot_separation=float(data["foot_separation"]),
                            footsteps=tuple(Footstep(**f) for f in data["footsteps"]),
                            phases=tuple(phases))


def _compose(frame, advance: float, dyaw: float):
    """F Rz(dyaw/2) Trans(advance, 0) Rz(dyaw/2): the chord of an arc turning by dyaw."""
    x, y, yaw = frame
    mid = yaw + dyaw / 2.0
    return (x + advance * math.cos(mid), y + advance * math.sin(mid), yaw + dyaw)


def _footstep_on(frame, side: str, separation: float) -> Footstep:
    x, y, yaw = frame
    lateral = separation / 2.0 if side == "L" else -separation / 2.0
    return Footstep(side, x - lateral * math.sin(yaw), y + lateral * math.cos(yaw), yaw)


def step_increments(scenario: str, params: GaitParameters) -> list:
    """(advance, yaw change) of the centre line for each of the n steps of the scenario."""
    n, length = params.n_steps, params.step_length
    if scenario == "stand" or n == 0:
        return []
    if scenario == "step_in_place":
        return [(0.0, 0.0)] * n
    if scenario in ("paper_walk", "outdoor_walk"):
        return [(length, 0.0)] * (n - 1) + [(0.0, 0.0)]
    if scenario == "turn90":
        # One straight step to get going, the turn spread evenly over the middle steps, and a
        # closing step that puts the feet side by side.
        if n < 3:
            raise ValueError("turn90 needs at least 3 steps (start, turn, close)")
        n_turn = n - 2
        dyaw = params.turn_angle / n_turn
        return [(length, 0.0)] + [(length, dyaw)] * n_turn + [(0.0, 0.0)]
    raise ValueError(f"unknown scenario {scenario!r}; one of {SCENARIOS}")


def build_plan(scenario: str, params: GaitParameters, foot_separation: float) -> FootstepPlan:
    """The footsteps and the phase timeline of `scenario` with `params`."""
    params.validate()
    if foot_separation <= 0:
        raise ValueError("foot_separation must be > 0")
    increments = step_increments(scenario, params)

    frame = (0.0, 0.0, 0.0)
    footsteps = [_footstep_on(frame, "R", foot_separation), _footstep_on(frame, "L", foot_separation)]
    current = {"R": 0, "L": 1}          # footstep each foot is on
    side = params.first_swing
    steps = []                          # (swing side, from, to)
    for advance, dyaw in increments:
        frame = _compose(frame, advance, dyaw)
        footsteps.append(_footstep_on(frame, side, foot_separation))
        steps.append((side, current[side], len(footsteps) - 1))
        current[side] = len(footsteps) - 1
        side = "L" if side == "R" else "R"

    def samples(t: float) -> int:
        return int(round(t / params.dt))

    phases = []
    k = 0

    def add(kind, n_samples, stance, zmp_start, zmp_end, swing=(None, -1, -1)):
        nonlocal k
        if n_samples <= 0:
            return
        phases.append(Phase(kind, k, k + n_samples, stance, tuple(zmp_start), tuple(zmp_end),
                            swing[0], swing[1], swing[2]))
        k += n_samples

    both = (0, 1)
    if not steps:
        total = samples(params.t_stand_start + params.t_stand_end)
        add("DS", max(total, 1), both, both, both)
    else:
        n_ss = samples(params.period * (1.0 - params.ds_ratio))
        n_ds = samples(params.period * params.ds_ratio)
        n_shift = samples(params.shift_time)
        add("DS", samples(params.t_stand_start), both, both, both)
        on = {"R": 0, "L": 1}
        first_support = "L" if steps[0][0] == "R" else "R"
        add("DS", n_shift, both, both, (on[first_support],))
        for i, (swing, start, target) in enumerate(steps):
            support = "L" if swing == "R" else "R"
            stance = (-1, on["L"]) if swing == "R" else (on["R"], -1)
            add("SS", n_ss, stance, (on[support],), (on[support],), (swing, start, target))
            on[swing] = target
            feet = (on["R"], on["L"])
            if i + 1 < len(steps):
                # The ZMP moves onto the foot that just landed, the next support foot.
                add("DS", n_ds, feet, (on[support],), (target,))
            else:
                add("DS", n_shift, feet, (on[support],), feet)
                add("DS", samples(params.t_stand_end), feet, feet, feet)
    return FootstepPlan(scenario, params, foot_separation, tuple(footsteps), tuple(phases))


def make_plan(scenario: str, foot_separation: float, **overrides) -> FootstepPlan:
    """The plan of `scenario` with its defaults (SCENARIO_DEFAULTS), some overridden by name
    (any GaitParameters field; None leaves the default)."""
    if scenario not in SCENARIO_DEFAULTS:
        raise ValueError(f"unknown scenario {scenario!r}; one of {SCENARIOS}")
    changes = {key: value for key, value in overrides.items() if value is not None}
    params = dataclasses.replace(SCENARIO_DEFAULTS[scenario], **changes)
    return build_plan(scenario, params, foot_separation)
