"""PyBullet's locked joints (plant_description.Physics.lockable_joints): a joint the pattern holds
still is simulated as a fixed joint at its reference. It must be the same multibody at that
angle (every link where the servoed model puts it, the same mass), read its angle on the
encoder, carry no motor, and say when a command asked it to move."""
import numpy as np
import pybullet as p
import pytest

from pybullet_host.plant import Plant
from pybullet_host.plant_description import locked_joints_of, plant_description
from pybullet_host.plant_model import build_plant_model

LOCK = {"NECK_P": 0.3, "EYE_Y": -0.2, "R_SHOULDER_P": -0.4, "R_ELBOW_P": -1.1,
        "L_WRIST_R": 0.25, "L_HAND_J0": 0.1}


@pytest.fixture(scope="module")
def plants():
    locked, free = Plant(locked_joints=LOCK), Plant()
    yield locked, free
    locked.close()
    free.close()


def _link_poses(plant, q):
    plant._reset_state(np.array([0.1, -0.2, 0.9]), np.eye(3), q)
    out = {}
    for name, l in plant.link_index.items():
        if l < 0:
            pos, orn = p.getBasePositionAndOrientation(plant.robot, physicsClientId=plant.cid)
        else:
            st = p.getLinkState(plant.robot, l, computeForwardKinematics=1,
                                physicsClientId=plant.cid)
            pos, orn = st[4], st[5]
        out[name] = (np.array(pos), np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3))
    return out


def test_a_locked_joint_puts_every_link_where_the_servoed_model_does(plants):
    """The fixed joint's origin is the revolute joint's turned about its axis by the locked
    angle: with the other joints anywhere, each link frame is the same to rounding."""
    locked, free = plants
    rng = np.random.default_rng(1)
    q = 0.5 * (free.joint_lower + free.joint_upper) + 0.2 * rng.uniform(-1, 1, free.n_joints) * (
        free.joint_upper - free.joint_lower) / 2
    for name, angle in LOCK.items():
        q[free.joint_names.index(name)] = angle
    a, b = _link_poses(locked, q), _link_poses(free, q)
    assert set(a) == set(b)
    for name in a:
        np.testing.assert_allclose(a[name][0], b[name][0], atol=1e-9, err_msg=name)
        np.testing.assert_allclose(a[name][1], b[name][1], atol=1e-9, err_msg=name)
    assert locked.mass == pytest.approx(free.mass, abs=1e-12)


def test_a_locked_joint_reads_its_angle_and_has_no_motor(plants):
    locked, free = plants
    assert len(locked.servos.index) == free.n_joints - len(LOCK)
    assert locked.locked_joints == LOCK
    locked.stand(settle=0.1)
    q = locked.ideal_sensors().q
    for name, angle in LOCK.items():
        assert q[locked.joint_names.index(name)] == angle
    q_truth, dq, tau = locked.joint_states()
    for name, angle in LOCK.items():
        k = locked.joint_names.index(name)
        assert (q_truth[k], dq[k], tau[k]) == (angle, 0.0, 0.0)


def test_a_command_to_move_a_locked_joint_is_not_followed_and_is_reported():
    plant = Plant(locked_joints={"NECK_P": 0.0})
    try:
        q0 = plant.stand(settle=0.1)
        k = plant.joint_names.index("NECK_P")
        assert plant.locked_command_deviation == 0.0
        q1 = q0.copy()
        q1[k] += 0.05
        for _ in range(4):
            plant.step(q1)
        assert plant.locked_command_deviation == pytest.approx(0.05, abs=1e-12)
        assert plant.ideal_sensors().q[k] == 0.0
    finally:
        plant.close()


def test_the_lock_takes_only_lockable_joints_the_pattern_holds_still():
    d = plant_description()
    names = ("R_KNEE_P", "NECK_Y", "NECK_P", "R_ELBOW_P")
    ref = np.array([[0.1, 0.0, 0.2, -0.3],
                    [0.2, 0.0, 0.2, -0.31],     # the knee (not lockable) and the elbow move
                    [0.3, 0.0, 0.2, -0.3]])
    assert locked_joints_of(d, names, ref) == {"NECK_Y": 0.0, "NECK_P": 0.2}
    assert set(d.physics.lockable_joints).isdisjoint(
        {f"{s}_{j}" for s in "RL" for j in ("HIP_Y", "HIP_R", "HIP_P", "KNEE_P", "ANKLE_P",
                                            "ANKLE_R")} | {"CHEST_P", "CHEST_R", "CHEST_Y"})


def test_locking_a_joint_the_controller_moves_is_refused():
    d = plant_description()
    with pytest.raises(ValueError, match="may not be locked"):
        build_plant_model(d, locked={"R_KNEE_P": 0.3})
    with pytest.raises(ValueError, match="not finite"):
        build_plant_model(d, locked={"NECK_P": float("nan")})
