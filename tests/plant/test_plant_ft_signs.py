"""Sign conventions of the ankle F/T sensors (docs/controller.md section 1): the wrench the
ground exerts on the foot, moment about the sole origin, in the sole frame."""
import numpy as np
import pybullet as p

from plant_helpers import G, contact_wrench_on_link, link_frame, zmp_from_ft


def _ramp_and_hold(plant, q0, q1, ramp=1.0, hold=1.0):
    """A minimum-jerk ramp (no acceleration step at either end): it hardly excites the
    robot's ~2 Hz rocking on its soles, so after `hold` the robot is static and its ZMP is
    the CoM's projection."""
    n = int(round(ramp / plant.control_dt))
    for k in range(1, n + 1):
        s = k / n
        plant.step(q0 + (q1 - q0) * s ** 3 * (10 - 15 * s + 6 * s * s))
    plant.hold(hold)


def _mean_ft_zmp_and_com(plant, duration=0.5):
    """Means over `duration` of the F/T ZMP and the CoM while holding still: averaging over
    one period of the ~2 Hz rocking cancels what is left of it (the mean ZMP is the mean CoM
    projection up to (z_c / g) * (change of CoM velocity) / duration)."""
    zmps, coms = [], []
    for _ in range(int(round(duration / plant.control_dt))):
        plant.step(plant.q_ref)
        r, zmp, com = _ft_zmp_and_com(plant)
        zmps.append(zmp)
        coms.append(com[:2])
    return r, np.mean(zmps, axis=0), np.mean(coms, axis=0)


def _ft_zmp_and_com(plant):
    r = plant.read_sensors()
    poses = {s: link_frame(plant, plant._sole_idx[s]) for s in "RL"}
    zmp = zmp_from_ft(r, {s: poses[s][0] for s in "RL"}, {s: poses[s][1] for s in "RL"})
    return r, zmp, plant.ground_truth().com


def test_ft_reading_is_ground_wrench_about_sole_origin_in_sole_frame(plant):
    names = plant.joint_names
    q = plant.stand(settle=1.0)
    # Lean forward and to the right so that every component is well away from zero.
    q1 = q.copy()
    for n, d in (("R_ANKLE_P", -0.02), ("L_ANKLE_P", -0.02), ("R_HIP_R", 0.03),
                 ("L_HIP_R", 0.03), ("R_ANKLE_R", -0.03), ("L_ANKLE_R", -0.03)):
        q1[names.index(n)] += d
    _ramp_and_hold(plant, q, q1)
    r = plant.read_sensors()
    for side, w in (("R", r.ft_R), ("L", r.ft_L)):
        link = plant._sole_idx[side]
        pos, R = link_frame(plant, link)
        F, M, _, _ = contact_wrench_on_link(plant, link, pos)
        # The sensor sits above the sole link: it also carries the sole's weight, acting at
        # the sole's centre of mass.
        m, c_local = (p.getDynamicsInfo(plant.robot, link, physicsClientId=plant.cid)[0],
                      np.array(p.getLinkState(plant.robot, link, physicsClientId=plant.cid)[2]))
        weight = np.array([0.0, 0.0, -m * G])
        f_expected = R.T @ (F + weight)
        m_expected = R.T @ (M + np.cross(R @ c_local, weight))
        assert w[2] > 100.0  # standing: fz > 0, a good share of M g
        np.testing.assert_allclose(w[:3], f_expected, atol=0.02 * m * G)
        np.testing.assert_allclose(w[3:], m_expected, atol=0.02 * m * G * 0.1)


def test_cop_follows_the_com_forward_and_sideways(plant):
    names = plant.joint_names
    q = plant.stand(settle=1.0)
    r0, zmp0, com0 = _mean_ft_zmp_and_com(plant)

    # Ankle pitch more negative tilts the whole robot forward about the ankles.
    q_fwd = q.copy()
    for n in ("R_ANKLE_P", "L_ANKLE_P"):
        q_fwd[names.index(n)] -= 0.015
    _ramp_and_hold(plant, q, q_fwd, hold=0.5)
    r1, zmp1, com1 = _mean_ft_zmp_and_com(plant)
    d_com, d_zmp = com1 - com0, zmp1 - zmp0
    assert d_com[0] > 0.008  # the CoM went forward ~12 mm
    # Statically the ZMP is under the CoM: the measured one moved forward as much.
    assert abs(d_zmp[0] - d_com[0]) < 1e-3, (d_zmp, d_com)
    # Each sole's CoP moved forward: the paper's foot torque tau_y = -m_y grew.
    for side in ("ft_R", "ft_L"):
        w0, w1 = getattr(r0, side), getattr(r1, side)
        assert -w1[4] / w1[2] > -w0[4] / w0[2] + 0.008

    # Slide the pelvis 2 cm to the right (-y) over the standing soles, both legs re-solved by
    # the model's IK (a pure translation: the feet neither roll nor twist). By the lever rule
    # the right foot takes load from the left: this tells the two sensors apart.
    from robot_model.kinematics import fk
    from robot_model.leg_ik import leg_ik
    q_right = q_fwd.copy()
    frames = fk(np.zeros(3), np.zeros(3), q_fwd)
    for side, p_sole, R_sole in (("right", frames.sole_R_p, frames.sole_R_R),
                                 ("left", frames.sole_L_p, frames.sole_L_R)):
        q6, status = leg_ik(side, np.asarray(p_sole) + [0.0, 0.02, 0.0], R_sole)
        assert status == 0
        first = names.index(f"{side[0].upper()}_HIP_Y")
        q_right[first:first + 6] = q6
    _ramp_and_hold(plant, q_fwd, q_right, hold=0.5)
    r2, zmp2, com2 = _mean_ft_zmp_and_com(plant)
    d_com, d_zmp = com2 - com1, zmp2 - zmp1
    assert d_com[1] < -0.015
    assert abs(d_zmp[1] - d_com[1]) < 1e-3, (d_zmp, d_com)
    # lever rule over the 0.175 m between the soles: about M g * 0.02 / 0.175 = 48 N each way
    assert r2.ft_R[2] > r1.ft_R[2] + 20.0 and r2.ft_L[2] < r1.ft_L[2] - 20.0
