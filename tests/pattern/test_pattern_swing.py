"""Swing-foot trajectories (walking_pattern.swing) and their use in the patterns."""
import numpy as np
import pytest

from walking_pattern.footsteps import Footstep
from walking_pattern.swing import DEFAULT_MARGIN, swing_pose

START = Footstep("L", 0.0, 0.0875, 0.0)
TARGET = Footstep("L", 0.53, 0.05, -0.5236)
LIFT = 0.04


def test_ends_are_the_footsteps_and_the_middle_is_the_lift():
    pose = swing_pose([0.0, 0.5, 1.0], START, TARGET, LIFT)
    assert tuple(pose[0]) == (START.x, START.y, 0.0, START.yaw)
    assert tuple(pose[2, :3]) == (TARGET.x, TARGET.y, 0.0)              # lands on the footstep
    assert pose[2, 3] == pytest.approx(TARGET.yaw, abs=4e-16)
    assert pose[1, 2] == LIFT                                           # 64 (1/4)^3 = 1


def test_lands_and_lifts_off_at_rest():
    """Within the margin m the foot moves only vertically, and z = 64 h s^3 (1-s)^3 <= 64 h s^3:
    over the last (first) step h of the phase it moves at most 64 h_lift h^3, so its velocity
    (and acceleration) vanish at touchdown and lift-off."""
    for step in (1e-2, 1e-3, 1e-4):
        assert step < DEFAULT_MARGIN
        end = swing_pose([1.0 - step, 1.0], START, TARGET, LIFT)
        begin = swing_pose([0.0, step], START, TARGET, LIFT)
        for a, b in (end, begin):
            assert np.array_equal(a[[0, 1, 3]], b[[0, 1, 3]])            # no horizontal motion
            assert abs(a[2] - b[2]) <= 64 * LIFT * step ** 3


def test_height_profile_and_monotonic_progress():
    s = np.linspace(0.0, 1.0, 1001)
    pose = swing_pose(s, START, TARGET, LIFT)
    assert pose[:, 2].min() >= 0.0 and pose[:, 2].max() <= LIFT
    progress = (pose[:, 0] - START.x) / (TARGET.x - START.x)
    assert np.all(np.diff(progress) >= -1e-15)                          # never goes back
    with pytest.raises(ValueError):
        swing_pose(s, START, TARGET, -0.01)


def test_pattern_swing_phases_land_on_the_footsteps_at_rest(patterns):
    """In the patterns: at each touchdown sample the foot is on its footstep; over the last
    sample interval of a swing of n samples it moves at most 64 lift / n^3, vertically."""
    for name, pattern in patterns.items():
        lift = pattern.metadata["lift"]
        for phase in pattern.plan.phases:
            if phase.kind != "SS":
                continue
            column = 0 if phase.swing_side == "R" else 1
            n = phase.k_end - phase.k_start
            target = pattern.footsteps[phase.swing_to]
            landed = pattern.soles[phase.k_end, column]
            assert tuple(landed) == (target.x, target.y, 0.0, target.yaw), name
            before = pattern.soles[phase.k_end - 1, column]
            # Within the margin: no horizontal motion (yaw to an ulp of pi/2: start + wrapped delta).
            assert np.abs(before[[0, 1, 3]] - landed[[0, 1, 3]]).max() <= 4.5e-16, name
            assert abs(before[2]) <= 64 * lift / n ** 3, name
