"""Whole-body pattern (walking_pattern.generator / whole_body): the generated joints and base,
checked through the model's forward kinematics and the FMU's leg IK (robot_model)."""
import csv

import numpy as np
import pytest

from pattern_checks import VARIABLES_CSV, separation, sole_corners
from robot_model.kinematics import fk
from robot_model.leg_ik import leg_ik, leg_joint_names

# FK of a chain of ~10 transforms of metre-sized links carries ~1e-15 m of rounding; the IK is
# exact to ~5e-16 (robot_model docs). The requirement is 1e-9 m / 1e-9 rad.
POSE_TOL = 1e-9


def fmu_parameter(name):
    """Start value of an FMU parameter in modelDescription/variables.csv."""
    with open(VARIABLES_CSV, newline="") as f:
        return next(float(r["start"]) for r in csv.DictReader(f) if r["name"] == name)


def rz(yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.zeros((len(yaw), 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    return R


def rotation_error(R, R_ref):
    """Angle (rad) of R_ref^T R, from its skew part (accurate for small angles)."""
    D = np.einsum("nji,njk->nik", R_ref, R)
    w = np.stack([D[:, 2, 1] - D[:, 1, 2], D[:, 0, 2] - D[:, 2, 0], D[:, 1, 0] - D[:, 0, 1]], axis=1) / 2
    return np.arcsin(np.minimum(np.linalg.norm(w, axis=1), 1.0))


@pytest.fixture(scope="module")
def frames(patterns):
    return {name: fk(p.base[:, :3], p.base[:, 3:], p.q) for name, p in patterns.items()}


def test_stance_soles_at_their_footsteps(patterns, frames, scenario):
    pattern, fr = patterns[scenario], frames[scenario]
    index = pattern.plan.phase_index()
    for column, (p_key, R_key) in enumerate((("sole_R_p", "sole_R_R"), ("sole_L_p", "sole_L_R"))):
        stance = np.array([pattern.plan.phases[i].stance[column] for i in index])
        on = stance >= 0
        assert np.array_equal(on, pattern.contact[:, column])          # contact = on a footstep
        steps = np.array([(f.x, f.y, 0.0, f.yaw) for f in pattern.footsteps])[stance[on]]
        p, R = getattr(fr, p_key)[on], getattr(fr, R_key)[on]
        assert np.abs(p - steps[:, :3]).max() <= POSE_TOL
        assert rotation_error(R, rz(steps[:, 3])).max() <= POSE_TOL    # flat, with the footstep yaw


def test_swing_soles_follow_the_plan_flat_and_clear(patterns, frames, model, scenario):
    pattern, fr = patterns[scenario], frames[scenario]
    for column, (p_key, R_key) in enumerate((("sole_R_p", "sole_R_R"), ("sole_L_p", "sole_L_R"))):
        planned = pattern.soles[:, column]
        p, R = getattr(fr, p_key), getattr(fr, R_key)
        assert np.abs(p - planned[:, :3]).max() <= POSE_TOL
        assert rotation_error(R, rz(planned[:, 3])).max() <= POSE_TOL
        assert planned[:, 2].min() >= 0.0                                # never below the ground
        swing = ~pattern.contact[:, column]
        if swing.any():
            lift = pattern.metadata["lift"]
            assert planned[swing, 2].max() == pytest.approx(lift, rel=1e-3)
    # The feet never overlap, seen from above, at any sample.
    for k in range(0, len(pattern), 5):
        (xr, yr, _, ar), (xl, yl, _, al) = pattern.soles[k]
        assert separation(sole_corners(xr, yr, ar, "R", model.sole),
                          sole_corners(xl, yl, al, "L", model.sole)) > 0.0


def test_joints_within_limits(patterns, model, scenario):
    q = patterns[scenario].q
    assert np.all(q >= model.lower) and np.all(q <= model.upper)


def test_leg_ik_of_the_pattern_frames_reproduces_the_joints(patterns, frames, model, scenario):
    """What the FMU does with the pattern (docs/controller.md §2.11): IK of the FK frames of
    ref.q. Every pose is reachable (status 0) and gives back ref.q's leg joints."""
    pattern, fr = patterns[scenario], frames[scenario]
    RBt = np.transpose(fr.pelvis_R, (0, 2, 1))
    base_p = pattern.base[:, :3]
    for side, p_key, R_key in (("right", "sole_R_p", "sole_R_R"), ("left", "sole_L_p", "sole_L_R")):
        rel_p = np.einsum("nij,nj->ni", RBt, getattr(fr, p_key) - base_p)
        rel_R = RBt @ getattr(fr, R_key)
        q6, status = leg_ik(side, rel_p, rel_R)
        assert np.all(status == 0.0)
        columns = [model.joint_index(n) for n in leg_joint_names(side)]
        assert np.abs(q6 - pattern.q[:, columns]).max() <= POSE_TOL


def test_whole_body_com_matches_the_plan(patterns, frames, scenario):
    pattern, fr = patterns[scenario], frames[scenario]
    tol = pattern.metadata["com_tolerance"]
    distance = np.hypot(*(fr.com[:, :2] - pattern.com[:, :2]).T)
    assert distance.max() <= tol + 1e-13                # the stated residual, plus FK rounding
    assert np.abs(distance - pattern.com_residual).max() <= 1e-13
    assert pattern.metadata["com_residual_max"] <= tol
    # The pelvis height puts the standing CoM at z_c (brentq to 1e-12 m of pelvis height).
    assert fr.com[0, 2] == pytest.approx(pattern.z_c, abs=1e-9)


def test_pelvis_and_chest_upright_yaw_between_the_feet(patterns, frames, scenario):
    pattern, fr = patterns[scenario], frames[scenario]
    base = pattern.base
    assert np.all(base[:, 3:5] == 0.0)
    assert np.all(base[:, 2] == pattern.metadata["pelvis_height"])
    yaw_r, yaw_l = pattern.soles[:, 0, 3], pattern.soles[:, 1, 3]
    expected = yaw_r + np.angle(np.exp(1j * (yaw_l - yaw_r))) / 2
    assert np.abs(base[:, 5] - expected).max() <= 1e-15
    assert rotation_error(fr.chest_R, rz(base[:, 5])).max() <= POSE_TOL


def test_knees_stay_bent_enough_for_the_stabilizer(patterns, model, scenario):
    """The foot-force-difference control (paper III-E) raises one hip by up to max_z / 2
    (force_diff.max_z of the FMU, variables.csv): every leg keeps at least that much length in
    reserve before the stretched-knee singularity. Hip-ankle distance of a leg with knee angle
    q: sqrt(a^2 + b^2 + 2 a b cos q + d^2) (thigh a, shank b, lateral knee offset d)."""
    max_z = fmu_parameter("force_diff.max_z")
    knee = model.joints["R_KNEE_P"]
    a, d = -knee.origin_xyz[2], knee.origin_xyz[1]
    b = -model.joints["R_ANKLE_P"].origin_xyz[2]

    def length(q):
        return np.sqrt(a * a + b * b + 2 * a * b * np.cos(q) + d * d)

    stretched = length(model.lower[model.joint_index("R_KNEE_P")])
    q = patterns[scenario].q
    for name in ("R_KNEE_P", "L_KNEE_P"):
        reserve = stretched - length(q[:, model.joint_index(name)])
        assert reserve.min() >= max_z / 2


def test_ankles_keep_room_for_the_foot_damping(patterns, model, scenario):
    """The foot torque damping control (paper III-D) turns each sole by up to
    foot_damping.max_angle in roll and pitch: the pattern's ankle joints stay at least that far
    from their limits."""
    max_angle = fmu_parameter("foot_damping.max_angle")
    q = patterns[scenario].q
    for name in ("R_ANKLE_P", "R_ANKLE_R", "L_ANKLE_P", "L_ANKLE_R"):
        i = model.joint_index(name)
        assert (q[:, i] - model.lower[i]).min() >= max_angle, name
        assert (model.upper[i] - q[:, i]).min() >= max_angle, name


def test_relaxed_upper_body(patterns, model, scenario):
    """Everything but the legs is the fixed relaxed pose: arms away from the body."""
    from walking_pattern.whole_body import RELAXED_POSE
    q = patterns[scenario].q
    legs = [model.joint_index(n) for s in ("right", "left") for n in leg_joint_names(s)]
    others = np.setdiff1d(np.arange(model.nj), legs)
    assert np.all(q[:, others] == q[0, others])
    assert q[0, model.joint_index("R_SHOULDER_R")] < 0 < q[0, model.joint_index("L_SHOULDER_R")]
    for name, value in RELAXED_POSE.items():
        assert q[0, model.joint_index(name)] == value


def test_contact_flags_follow_the_phases(patterns, scenario):
    pattern = patterns[scenario]
    index = pattern.plan.phase_index()
    kinds = np.array([pattern.plan.phases[i].kind for i in index])
    both = pattern.contact.all(axis=1)
    assert np.array_equal(both, kinds == "DS")
    assert np.all(pattern.contact.any(axis=1))           # never both feet in the air
