"""Footstep plans (walking_pattern.footsteps): timeline, footsteps and their geometry."""
import math

import numpy as np
import pytest

from pattern_checks import separation, sole_corners
from walking_pattern.footsteps import (SCENARIO_DEFAULTS, SCENARIOS, GaitParameters, build_plan,
                                       make_plan)

# Phase boundaries are whole samples: a duration is met to half a sample.
def samples(t, dt):
    return int(round(t / dt))


@pytest.fixture(params=SCENARIOS)
def plan(request, model):
    return make_plan(request.param, model.hip_distance)


def test_phases_tile_the_time_grid(plan):
    assert plan.phases[0].k_start == 0
    for a, b in zip(plan.phases, plan.phases[1:]):
        assert a.k_end == b.k_start and a.k_end > a.k_start
    index = plan.phase_index()
    assert len(index) == plan.n_samples and index[-1] == len(plan.phases) - 1


def test_starts_and_ends_standing_in_double_support(plan):
    p, dt = plan.params, plan.dt
    first, last = plan.phases[0], plan.phases[-1]
    assert first.kind == "DS" and last.kind == "DS"
    assert first.stance[0] >= 0 and first.stance[1] >= 0
    assert last.stance[0] >= 0 and last.stance[1] >= 0
    if plan.scenario == "stand":
        assert len(plan.phases) == 1
        assert first.k_end == samples(p.t_stand_start + p.t_stand_end, dt)
    else:
        # Standing (ZMP still) before the weight shift and after the return.
        assert first.zmp_start == first.zmp_end and first.k_end == samples(p.t_stand_start, dt)
        assert last.zmp_start == last.zmp_end and last.k_end - last.k_start == samples(p.t_stand_end, dt)
        assert first.k_end * dt >= 1.0 - dt / 2 and (last.k_end - last.k_start) * dt >= 1.0 - dt / 2


def test_step_timing_and_alternation(plan):
    p, dt = plan.params, plan.dt
    single = [ph for ph in plan.phases if ph.kind == "SS"]
    assert len(single) == p.n_steps
    n_ss, n_ds = samples(p.period * (1 - p.ds_ratio), dt), samples(p.period * p.ds_ratio, dt)
    for i, ph in enumerate(single):
        assert ph.k_end - ph.k_start == n_ss
        assert ph.swing_side == ("R" if i % 2 == 0 else "L")       # first_swing = R, alternating
        swing_col = 0 if ph.swing_side == "R" else 1
        assert ph.stance[swing_col] == -1 and ph.stance[1 - swing_col] >= 0
        assert plan.footsteps[ph.swing_to].side == ph.swing_side
        assert plan.footsteps[ph.swing_from].side == ph.swing_side
    # Between two steps: one double support of r T; step-to-step time = the period.
    for a, b in zip(single, single[1:]):
        assert b.k_start - a.k_end == n_ds
        assert b.k_start - a.k_start == n_ss + n_ds


def test_initial_feet_at_hip_distance(plan, model):
    right, left = plan.footsteps[0], plan.footsteps[1]
    assert (right.side, left.side) == ("R", "L")
    assert math.hypot(left.x - right.x, left.y - right.y) == pytest.approx(model.hip_distance, abs=1e-15)


def test_straight_walks_step_the_given_length(model):
    for name, (length, period) in {"paper_walk": (0.265, 1.1), "outdoor_walk": (0.2, 1.2)}.items():
        plan = make_plan(name, model.hip_distance)
        assert (plan.params.step_length, plan.params.period) == (length, period)
        steps = plan.footsteps[2:]
        xs = [f.x for f in steps]
        # Footstep k at x = k L; the last one closes beside the one before.
        assert xs[:-1] == pytest.approx([length * (k + 1) for k in range(len(steps) - 1)], abs=1e-12)
        assert xs[-1] == pytest.approx(xs[-2], abs=1e-12)
        for f in steps:
            assert f.yaw == 0.0
            assert f.y == pytest.approx(model.hip_distance / 2 * (1 if f.side == "L" else -1), abs=1e-15)


def test_turn90_turns_clockwise_by_90_degrees(model):
    plan = make_plan("turn90", model.hip_distance)
    yaws = np.array([f.yaw for f in plan.footsteps[2:]])
    assert yaws[-1] == pytest.approx(-math.pi / 2, abs=1e-12)
    assert yaws[-2] == pytest.approx(-math.pi / 2, abs=1e-12)          # feet parallel at the end
    turning = np.diff(np.concatenate([[0.0], yaws]))
    assert np.all(turning <= 1e-15)                                       # clockwise only
    n_turn = int(np.sum(turning < -1e-12))
    assert 4 <= n_turn <= 6                                               # spread over 4-6 steps
    # The final feet are side by side at the hip distance, across the new heading.
    a, b = plan.footsteps[-2], plan.footsteps[-1]
    assert math.hypot(a.x - b.x, a.y - b.y) == pytest.approx(model.hip_distance, abs=1e-12)


def test_step_in_place_and_stand_do_not_move(model):
    for name in ("step_in_place", "stand"):
        plan = make_plan(name, model.hip_distance)
        initial = {f.side: f for f in plan.footsteps[:2]}
        for f in plan.footsteps[2:]:
            assert (f.x, f.y, f.yaw) == pytest.approx((initial[f.side].x, initial[f.side].y, 0.0), abs=1e-15)
    assert make_plan("stand", model.hip_distance).params.n_steps == 0


def test_feet_never_overlap_at_any_footstep_pair(plan, model):
    """Every pair of footsteps the feet stand on together (each double support) is disjoint."""
    for ph in plan.phases:
        if ph.kind != "DS":
            continue
        r, l = (plan.footsteps[i] for i in ph.stance)
        gap = separation(sole_corners(r.x, r.y, r.yaw, "R", model.sole),
                         sole_corners(l.x, l.y, l.yaw, "L", model.sole))
        assert gap > 0.0


def test_overrides_and_invalid_parameters(model):
    plan = make_plan("paper_walk", model.hip_distance, n_steps=3, period=1.0, ds_ratio=0.3)
    assert plan.params.n_steps == 3 and plan.params.period == 1.0 and plan.params.ds_ratio == 0.3
    assert plan.params.step_length == SCENARIO_DEFAULTS["paper_walk"].step_length
    with pytest.raises(ValueError):
        make_plan("paper_walk", model.hip_distance, ds_ratio=1.2)
    with pytest.raises(ValueError):
        make_plan("moonwalk", model.hip_distance)
    with pytest.raises(ValueError):
        build_plan("turn90", GaitParameters(n_steps=2, turn_angle=-1.0), model.hip_distance)


def test_plan_round_trips_through_a_dict(plan):
    from walking_pattern.footsteps import FootstepPlan
    assert FootstepPlan.from_dict(plan.to_dict()) == plan
