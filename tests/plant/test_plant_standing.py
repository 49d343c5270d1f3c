"""Standing still at the bent-knee pose: the sensors agree with the simulator's truth."""
import numpy as np
import pybullet as p

from plant_helpers import G, contact_wrench_on_link, link_frame, zmp_from_ft
from pybullet_host.plant import rotation_vector


def test_standing_two_seconds_sensors_agree_with_truth(plant):
    q = plant.stand(settle=1.5)
    Mg = plant.mass * G
    sole_mass = {s: p.getDynamicsInfo(plant.robot, plant._sole_idx[s], physicsClientId=plant.cid)[0]
                 for s in "RL"}
    worst = {"zmp": 0.0, "acc": 0.0, "gyro": 0.0, "cop": 0.0}
    R_prev = plant.ground_truth().body_R
    for k in range(400):  # 2 s
        plant.step(q)
        r = plant.read_sensors()
        gt = plant.ground_truth(zmp_height=0.0)

        # Encoders are the joint angles PyBullet integrates, in model joint order.
        for i in (0, 3, 11, 20, 41):
            j = plant._joint_idx[i]
            assert r.q[i] == p.getJointState(plant.robot, j, physicsClientId=plant.cid)[0]

        # ZMP from the F/T sensors and the sole poses vs ZMP from the contact forces.
        poses = {s: link_frame(plant, plant._sole_idx[s]) for s in "RL"}
        zmp_ft = zmp_from_ft(r, {s: poses[s][0] for s in "RL"}, {s: poses[s][1] for s in "RL"})
        worst["zmp"] = max(worst["zmp"], np.abs(zmp_ft - gt.zmp[:2]).max())

        # Standing still, the accelerometer reads gravity in the body frame, +g on z upright.
        worst["acc"] = max(worst["acc"], np.abs(r.acc - gt.body_R.T @ [0, 0, G]).max())
        # The gyro is the pelvis's mean angular velocity over the period, body frame: the
        # rotation from the last sample's attitude to this one's over the 5 ms.
        mean_rate = rotation_vector(R_prev.T @ gt.body_R) / plant.control_dt
        worst["gyro"] = max(worst["gyro"], np.abs(r.gyro - mean_rate).max())
        R_prev = gt.body_R

        if k % 40 == 0:
            # Each foot's CoP from its moments (sole frame) matches its contact points.
            for side, w in (("R", r.ft_R), ("L", r.ft_L)):
                pos, R = poses[side]
                _, _, pts, fns = contact_wrench_on_link(plant, plant._sole_idx[side], pos)
                cop_contacts = (fns @ pts) / fns.sum()
                cop_ft = pos + R @ np.array([-w[4] / w[2], w[3] / w[2], 0.0])
                worst["cop"] = max(worst["cop"], np.abs(cop_ft - cop_contacts)[:2].max())

    assert worst["zmp"] < 1e-3, worst
    assert worst["cop"] < 1e-3, worst
    assert worst["acc"] < 0.01, worst
    assert worst["gyro"] < 1e-9, worst
    # Each foot carries about half of M g (the CoM is 1.1 mm off the mid-line of feet
    # 0.175 m apart: 1.3 % of M g); together M g less the two sole links below the sensors.
    fz = np.array([r.ft_R[2], r.ft_L[2]])
    assert np.all(np.abs(fz / Mg - 0.5) < 0.05), fz
    # At rest (|a| < 1e-3 m/s^2: M |a| < 0.05 N) the sum tells whether the soles' own
    # weight (0.2 N) is excluded, as it is for a sensor above the sole.
    soles_weight = (sole_mass["R"] + sole_mass["L"]) * G
    assert abs(fz.sum() - (Mg - soles_weight)) < 0.25 * soles_weight, fz.sum()
    # The robot stood still.
    assert np.linalg.norm(gt.com_vel) < 1e-3
    assert not plant.fallen(truth=gt)


def test_static_sink_is_the_contact_spring(plant):
    """Four loaded corners per sole; the mean penetration is the spring's M g / (8 k) plus at
    most PyBullet's contact slop (1e-5 m, a dead band before the spring acts)."""
    plant.stand(settle=1.5)
    depths = [cp[8] for cp in p.getContactPoints(bodyA=plant.robot, physicsClientId=plant.cid)
              if cp[9] > 0]
    assert len(depths) == 8
    spring = plant.mass * G / (8 * plant.contact_stiffness)
    assert 0.98 * spring < -np.mean(depths) < 1.02 * spring + 1e-5
