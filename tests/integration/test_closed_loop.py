"""Closed-loop smoke test: 4 steps of the paper's walk (0.265 m / 1.1 s) with the stabilizer on,
the FMU co-simulated against the PyBullet plant by the master."""
import math

import numpy as np
import pytest

from pybullet_host.master import RunSettings, run
from robot_model import load_model


@pytest.fixture(scope="module")
def walk(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("closed_loop")
    result = run(RunSettings(scenario="walk", steps=4, stabilizer=True, progress=False),
                 fmu_path, out_dir=out, name="walk4")
    return result


def test_walks_four_steps_without_falling(walk):
    s = walk.summary
    assert not s["fell"], s["fall_reason"]
    assert s["steps_completed"] == s["steps_planned"] == 4
    # It walked: the CoM advanced as far as the pattern's, within a fifth of a step.
    d = walk.trace.as_dict()
    advance = d["truth.com.x"][-1] - d["truth.com.x"][0]
    planned = walk.pattern.com[-1, 0] - walk.pattern.com[0, 0]
    assert abs(advance - planned) < 0.05, (advance, planned)


def test_the_joints_the_pattern_holds_still_are_locked_and_never_asked_to_move(walk):
    """PyBullet simulates the lockable joints the pattern holds still as fixed joints
    (plant_description.Physics.lockable_joints); the FMU passes their references through, so
    no command ever differs from the locked angle."""
    from pybullet_host.plant_description import plant_description
    s = walk.summary
    lockable = set(plant_description().physics.lockable_joints)
    assert set(s["locked_joints"]) == lockable          # the paper's walk holds all of them
    assert s["locked_command_deviation_rad"] == 0.0


def test_zmp_and_com_track_the_pattern(walk):
    """The bound comes from the sole: the pattern puts its single-support ZMP at the centre of
    the support sole's polygon (0.16 m x 0.076 m); a realized ZMP whose RMS distance from it
    reaches the polygon's half-length (x) or half-width (y) would sit on the sole's edges on
    average, i.e. the robot would be rocking on its edges instead of walking on its soles. The
    CoM must track to half of the lateral margin: an offset of the CoM by the margin would need
    the whole margin to hold statically."""
    sole = load_model().sole
    half_length = (sole.x_max - sole.x_min) / 2
    half_width = (sole.y_outer + sole.y_inner) / 2
    s = walk.summary
    assert s["rms_zmp_error_mm"]["x"] < 1000 * half_length, s["rms_zmp_error_mm"]
    assert s["rms_zmp_error_mm"]["y"] < 1000 * half_width, s["rms_zmp_error_mm"]
    assert s["rms_com_error_mm"]["x"] < 1000 * half_width / 2, s["rms_com_error_mm"]
    assert s["rms_com_error_mm"]["y"] < 1000 * half_width / 2, s["rms_com_error_mm"]


def test_the_stabilizers_estimate_follows_the_truth(walk):
    """The FMU sees only the sensors and the pattern; its CoM estimate (forward kinematics of
    the encoders with the estimated pelvis attitude, carried into the world through the
    pattern's ground frame) must agree with the simulator's CoM to within what a 1 degree
    attitude error makes of it at the CoM height, 0.8 m x 0.017 rad = 14 mm, in RMS."""
    d = walk.trace.as_dict()
    ok = d["time"] > 0.5
    for a in "xy":
        e = d[f"est.com.{a}"][ok] - d[f"truth.com.{a}"][ok]
        assert math.sqrt(np.mean(e * e)) < 0.014, a
    assert np.all(d["diag.fallen"] == 0)
