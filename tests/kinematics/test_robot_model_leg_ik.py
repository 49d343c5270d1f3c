"""Analytical leg IK: round trips through the FK, and the clamped answers to unreachable poses.

Poses are made by the FK of random joint angles within the limits (pelvis at the origin, so the
sole pose is the pelvis-relative pose). The joint limits keep the leg away from its
singularities (the knee's lower limit is above 0, the hip roll far from +-pi/2): there the
closed form loses at most a few hundred ulps, so 1e-9 m / 1e-9 rad tests the formula, not
the rounding.
"""
import numpy as np
import pytest

from robot_model.kinematics import fk
from robot_model.leg_ik import leg_ik, leg_joint_names

N_POSES = 10_000
TOL = 1e-9


def sole_rows(out, side):
    return (out.sole_R_p, out.sole_R_R) if side == "right" else (out.sole_L_p, out.sole_L_R)


def leg_slice(model, side):
    first = model.joint_index(leg_joint_names(side)[0])
    return slice(first, first + 6)


def fk_of_leg(model, side, q_leg, q_rest=None):
    n = q_leg.shape[0]
    q = np.zeros((n, model.nj)) if q_rest is None else q_rest.copy()
    q[:, leg_slice(model, side)] = q_leg
    return sole_rows(fk(np.zeros(3), np.zeros(3), q), side)


def leg_geometry(model, side):
    """The leg's figures from the parsed model (hip centre, thigh, shank, sole offset)."""
    names = leg_joint_names(side)
    hip = model.joints[names[0]].origin_xyz
    knee = model.joints[names[3]].origin_xyz
    shank = model.joints[names[4]].origin_xyz
    sole = next(j for j in model.children(model.joints[names[5]].child) if j.type == "fixed")
    d = knee[1]
    a, b = -knee[2], -shank[2]
    return hip, sole.origin_xyz, np.hypot(a + b, d), np.hypot(a - b, d), d


def random_rotations(rng, n):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q.T
    return np.stack([
        np.column_stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)]),
        np.column_stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)]),
        np.column_stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]),
    ], axis=1)


@pytest.mark.parametrize("side", ["right", "left"])
def test_round_trip_within_limits(model, rng, side):
    q_all = rng.uniform(model.lower, model.upper, size=(N_POSES, model.nj))
    q_leg = q_all[:, leg_slice(model, side)]
    p, R = fk_of_leg(model, side, q_leg, q_all)
    q_ik, status = leg_ik(side, p, R)
    p_back, R_back = fk_of_leg(model, side, q_ik, q_all)
    errors = dict(position=np.abs(p_back - p).max(), rotation=np.abs(R_back - R).max(),
                  joints=np.abs(q_ik - q_leg).max())
    print(f"{side} leg IK over {N_POSES} poses:", ", ".join(f"{k} {v:.1e}" for k, v in errors.items()))
    assert np.all(status == 0.0)
    assert errors["position"] <= TOL
    assert errors["rotation"] <= TOL
    assert errors["joints"] <= TOL


@pytest.mark.parametrize("side", ["right", "left"])
@pytest.mark.parametrize("case", ["too_far", "too_close"])
def test_unreachable_distance_is_projected_onto_the_reach(model, rng, side, case):
    """Too far (too close): status 1, the sole orientation met, and the ankle on the hip-target
    line at the stretched (folded) reach, the nearest reachable point to the target."""
    n = 2000
    hip, sole_offset, reach_max, reach_min, d = leg_geometry(model, side)
    R = random_rotations(rng, n)
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    if case == "too_far":
        distance, reach = reach_max * rng.uniform(1.001, 3.0, n), reach_max
    else:
        distance, reach = reach_min * rng.uniform(0.0, 0.999, n), reach_min
    # The projection is the nearest reachable point where it keeps the hip at least |d| from
    # the foot's x axis through the ankle (else the lateral offset cannot be made, see below):
    # keep those directions, with a margin.
    direction_foot = np.einsum("nji,nj->ni", R, direction)
    keep = np.hypot(direction_foot[:, 1], direction_foot[:, 2]) * reach > 1.05 * abs(d)
    assert keep.sum() > n / 10
    R, direction, distance = R[keep], direction[keep], distance[keep]
    ankle = hip + distance[:, None] * direction
    p = ankle + R @ sole_offset

    q_ik, status = leg_ik(side, p, R)
    assert np.all(status == 1.0)
    assert np.all(np.isfinite(q_ik))
    p_back, R_back = fk_of_leg(model, side, q_ik)
    ankle_back = p_back - R_back @ sole_offset
    expected = hip + reach * direction
    print(f"{side} {case}: max |ankle - projection| {np.abs(ankle_back - expected).max():.1e}")
    assert np.abs(R_back - R).max() <= TOL
    assert np.abs(ankle_back - expected).max() <= TOL


@pytest.mark.parametrize("side", ["right", "left"])
def test_degenerate_poses_give_status_and_finite_angles(model, rng, side):
    hip, sole_offset, reach_max, reach_min, _ = leg_geometry(model, side)
    n = 500
    R = random_rotations(rng, n)
    # The hip on the foot's x axis through the ankle: the lateral knee offset cannot be made.
    along_x = rng.uniform(reach_min, reach_max, n) * rng.choice([-1.0, 1.0], n)
    ankle = hip - along_x[:, None] * R[:, :, 0]
    poses = [(ankle + R @ sole_offset, R)]
    # The ankle exactly at the hip (no direction to project along); a target 1e6 m away.
    poses.append((hip + R @ sole_offset, R))
    poses.append((rng.normal(scale=1e6, size=(n, 3)), R))
    for p, R_target in poses:
        q_ik, status = leg_ik(side, p, R_target)
        assert np.all(status == 1.0)
        assert np.all(np.isfinite(q_ik))
        _, R_back = fk_of_leg(model, side, q_ik)
        assert np.abs(R_back - R_target).max() <= TOL  # the orientation is always met


def test_knee_bends_positive(model, rng):
    q_all = rng.uniform(model.lower, model.upper, size=(200, model.nj))
    for side in ("right", "left"):
        p, R = fk_of_leg(model, side, q_all[:, leg_slice(model, side)])
        q_ik, _ = leg_ik(side, p, R)
        assert np.all(q_ik[:, 3] > 0.0)
