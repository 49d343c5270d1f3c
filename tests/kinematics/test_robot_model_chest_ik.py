"""Chest IK (III-B, eq. 3): R_rel = R_B^T R_chest = Ry(CHEST_P) Rx(CHEST_R) Rz(CHEST_Y)."""
import numpy as np
import pytest

from robot_model.chest_ik import CHEST_JOINTS, chest_ik
from robot_model.kinematics import fk
from robot_model.rotations import euler_angles, rot_x, rot_y, rot_z

TOL = 1e-9
N_POSES = 5000


def chest_slice(model):
    first = model.joint_index(CHEST_JOINTS[0])
    return slice(first, first + 3)


def test_round_trip_through_fk(model, rng):
    """Random base poses and joints: the chest relative to the pelvis, back to the 3 joints."""
    n = N_POSES
    q = rng.uniform(model.lower, model.upper, size=(n, model.nj))
    base_rpy = rng.uniform(-1.5, 1.5, size=(n, 3))
    out = fk(rng.normal(size=(n, 3)), base_rpy, q)
    rel_R = np.einsum("nji,njk->nik", out.pelvis_R, out.chest_R)
    q_chest = chest_ik(rel_R)
    q_back = q.copy()
    q_back[:, chest_slice(model)] = q_chest
    out_back = fk(np.zeros((n, 3)), base_rpy, q_back)
    joints = np.abs(q_chest - q[:, chest_slice(model)]).max()
    rotation = np.abs(out_back.chest_R - out.chest_R).max()
    print(f"chest IK over {n} poses: joints {joints:.1e}, rotation {rotation:.1e}")
    assert joints <= TOL
    assert rotation <= TOL


def test_the_documented_axis_order(rng):
    """chest_ik inverts Ry(p) Rx(r) Rz(y), the order of the spec (docs/controller.md 2.11)."""
    import casadi as ca

    for p, r, y in rng.uniform([-1.5, -1.5, -3.1], [1.5, 1.5, 3.1], size=(200, 3)):
        R = np.array(ca.DM(ca.mtimes([rot_y(p), rot_x(r), rot_z(y)])))
        np.testing.assert_allclose(chest_ik(R), [p, r, y], atol=TOL, rtol=0)


@pytest.mark.parametrize("axes", [(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)])
def test_euler_angles_inverts_every_axis_order(axes, rng):
    import casadi as ca

    elementary = (rot_x, rot_y, rot_z)
    for a, b, c in rng.uniform([-3.1, -1.5, -3.1], [3.1, 1.5, 3.1], size=(50, 3)):
        R = ca.DM(ca.mtimes([elementary[axes[0]](a), elementary[axes[1]](b), elementary[axes[2]](c)]))
        got = [float(ca.DM(v)) for v in euler_angles(R, axes)]
        np.testing.assert_allclose(got, [a, b, c], atol=TOL, rtol=0)


def test_gimbal_lock_stays_finite():
    """CHEST_R exactly +-pi/2 (far outside the limits), built with exact zeros so that pitch
    and yaw are indistinguishable: any split will do, but no NaN."""
    import casadi as ca

    for sign in (1.0, -1.0):
        rx = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -sign], [0.0, sign, 0.0]])
        R = np.array(ca.DM(rot_y(0.3))) @ rx @ np.array(ca.DM(rot_z(0.2)))
        q = chest_ik(R)
        assert np.all(np.isfinite(q))
        assert q[1] == pytest.approx(sign * np.pi / 2, abs=TOL)
