"""Pushes deliver their impulse: in zero gravity, far from the ground, the robot's momentum
changes by exactly the applied impulse (internal servo forces cancel)."""
import numpy as np
import pybullet as p
import pytest

from pybullet_host.disturbances import Disturbances, Push
from pybullet_host.plant import Plant, bent_knee_pose


def momenta(plant):
    """Total linear momentum and angular momentum about the CoM, from every link's state."""
    rob, cid = plant.robot, plant.cid
    links = list(range(-1, p.getNumJoints(rob, physicsClientId=cid)))
    P = np.zeros(3)
    rows = []
    for l in links:
        dyn = p.getDynamicsInfo(rob, l, physicsClientId=cid)
        m, I_local = dyn[0], np.array(dyn[2])
        if l == -1:
            c, q = p.getBasePositionAndOrientation(rob, physicsClientId=cid)
            v, w = p.getBaseVelocity(rob, physicsClientId=cid)
        else:
            ls = p.getLinkState(rob, l, computeLinkVelocity=1, physicsClientId=cid)
            c, q, v, w = ls[0], ls[1], ls[6], ls[7]
        R = np.array(p.getMatrixFromQuaternion(q)).reshape(3, 3)  # principal inertia axes
        rows.append((m, np.array(c), np.array(v), R @ np.diag(I_local) @ R.T @ np.array(w)))
        P += m * np.array(v)
    M = sum(r[0] for r in rows)
    com = sum(r[0] * r[1] for r in rows) / M
    L = sum(r[0] * np.cross(r[1] - com, r[2]) + r[3] for r in rows)
    return P, L, com


def floating_plant(**kw):
    plant = Plant(gravity=0.0, **kw)
    plant.reset_base_pose([0.0, 0.0, 3.0], [0.0, 0.0, np.pi / 2],
                          bent_knee_pose(plant.joint_names))
    return plant


def test_push_changes_momentum_by_the_impulse():
    # A window that starts and ends between physics ticks: the partial ticks are weighted.
    push = Push(force=40.0, direction=(1.0, 2.0, -0.5), start=0.0123, duration=0.0305,
                link="CHEST_Y_LINK", point=(0.05, -0.02, 0.1))
    with floating_plant() as plant:
        plant.add_push(push)
        P0, L0, _ = momenta(plant)
        angular_impulse = np.zeros(3)
        q = plant.q_ref
        link = plant.link_index["CHEST_Y_LINK"]
        for k in range(60):  # 1 ms steps to integrate the moment arm as the robot moves
            t0 = plant.time
            w = push.overlap(t0, t0 + plant.physics_dt)
            if w > 0:
                ls = p.getLinkState(plant.robot, link, computeForwardKinematics=1, physicsClientId=plant.cid)
                point = np.array(ls[4]) + np.array(p.getMatrixFromQuaternion(ls[5])).reshape(3, 3) @ push.point
                _, _, com = momenta(plant)
                angular_impulse += np.cross(point - com, push.force_vector) * w * plant.physics_dt
            plant.step(q, duration=plant.physics_dt)
        P1, L1, _ = momenta(plant)
    impulse = push.force_vector * push.duration
    # Without a push the momenta stay exactly 0. With one, the multibody deforms while it
    # spins and semi-implicit Euler conserves momentum only to O(omega dt) ~ 1e-4.
    np.testing.assert_allclose(P1 - P0, impulse, atol=1e-4 * np.linalg.norm(impulse))
    assert np.linalg.norm(P1 - P0) == pytest.approx(push.impulse, rel=1e-4)
    # Angular momentum about the CoM, by the moment of the force about the moving CoM,
    # sampled once a tick: to O(omega dt) as well, 1e-3 with margin.
    np.testing.assert_allclose(L1 - L0, angular_impulse, atol=1e-3 * np.linalg.norm(angular_impulse))


def test_push_in_link_frame_turns_with_the_link():
    # The pelvis is yawed by 90 deg: its x axis is the world's +y.
    dist = Disturbances([Push(force=100.0, direction=(1, 0, 0), start=0.0, duration=0.01,
                              frame="link")])
    with floating_plant(disturbances=dist) as plant:
        P0, _, _ = momenta(plant)
        plant.step(plant.q_ref, duration=0.02)
        P1, _, _ = momenta(plant)
    # 1 N.s along world +y; the pelvis turns by < 1 mrad during the push (its origin is not
    # the CoM), and the force with it.
    np.testing.assert_allclose(P1 - P0, [0.0, 1.0, 0.0], atol=1e-3)


def test_push_on_standing_robot_moves_it_the_push_way():
    with Plant() as plant:
        plant.stand(settle=0.5)
        x0 = plant.ground_truth().com
        plant.add_push(Push(force=30.0, direction=(0, -1, 0), start=0.0, duration=0.1))
        plant.hold(0.1)  # to the end of the push (the robot then rocks back on its soles)
        gt = plant.ground_truth()
        # The soles hold the robot (it rocks rather than slides): of the 0.07 m/s the impulse
        # would give a free body, a fraction shows; the CoM moved the push way (within 30
        # degrees: the lateral push at the pelvis also pitches the robot a little).
        d = gt.com[:2] - x0[:2]
        assert gt.com_vel[1] < -0.005 and d[1] < -1e-3
        assert -d[1] > np.cos(np.radians(30)) * np.linalg.norm(d)
        assert not plant.fallen(truth=gt)
