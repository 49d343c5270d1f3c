"""CasADi forward kinematics and whole-body CoM against PyBullet's kinematics of the same file.

Both compute in double precision through chains of at most ~12 transforms of links under 0.5 m:
rounding is of order 1e-15 (see conftest.py for PyBullet's single-precision outputs that the
oracle avoids). The 1e-9 bound sits far above rounding and far below any modelling error (a
float32 link origin alone shows as 1e-8..1e-7).
"""
import numpy as np

from robot_model.kinematics import fk

POSITION_TOL = 1e-9   # m
ROTATION_TOL = 1e-9   # rotation-matrix entries
N_POSES = 200


def rpy_matrix(roll, pitch, yaw):
    """docs/controller.md §1: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch),
                              np.cos(yaw), np.sin(yaw))
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def random_poses(model, rng, n):
    q = rng.uniform(model.lower, model.upper, size=(n, model.nj))
    base_p = rng.uniform(-2.0, 2.0, size=(n, 3))
    base_rpy = np.column_stack([rng.uniform(-np.pi, np.pi, n),
                                rng.uniform(-np.pi / 2, np.pi / 2, n),
                                rng.uniform(-np.pi, np.pi, n)])
    return base_p, base_rpy, q


def test_fk_and_com_match_pybullet(model, pybullet_kinematics, rng):
    base_p, base_rpy, q = random_poses(model, rng, N_POSES)
    ours = fk(base_p, base_rpy, q)  # one batched evaluation
    worst = dict(position=0.0, rotation=0.0, com=0.0)
    for k in range(N_POSES):
        pybullet_kinematics.pose(base_p[k], base_rpy[k], q[k], model.joint_index)
        base_p_pb, base_R_pb = pybullet_kinematics.base_frame()
        frames = {link: pybullet_kinematics.link_frame(link)
                  for link in ("CHEST_Y_LINK", "R_SOLE_LINK", "L_SOLE_LINK")}
        positions = [(ours.sole_R_p[k], frames["R_SOLE_LINK"][0]),
                     (ours.sole_L_p[k], frames["L_SOLE_LINK"][0]),
                     (base_p[k], base_p_pb)]
        rotations = [(ours.pelvis_R[k], base_R_pb),
                     (ours.pelvis_R[k], rpy_matrix(*base_rpy[k])),
                     (ours.chest_R[k], frames["CHEST_Y_LINK"][1]),
                     (ours.sole_R_R[k], frames["R_SOLE_LINK"][1]),
                     (ours.sole_L_R[k], frames["L_SOLE_LINK"][1])]
        worst["position"] = max(worst["position"], *(np.abs(a - b).max() for a, b in positions))
        worst["rotation"] = max(worst["rotation"], *(np.abs(a - b).max() for a, b in rotations))
        worst["com"] = max(worst["com"], np.abs(ours.com[k] - pybullet_kinematics.centre_of_mass()).max())
    print("max |FK - PyBullet| over", N_POSES, "poses:",
          ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
    assert worst["position"] <= POSITION_TOL
    assert worst["rotation"] <= ROTATION_TOL
    assert worst["com"] <= POSITION_TOL


def test_single_pose_call_matches_batch(model, rng):
    base_p, base_rpy, q = random_poses(model, rng, 3)
    batch = fk(base_p, base_rpy, q)
    for k in range(3):
        single = fk(base_p[k], base_rpy[k], q[k])
        for name in single._fields:
            assert getattr(single, name).shape == getattr(batch, name)[k].shape
            np.testing.assert_array_equal(getattr(single, name), getattr(batch, name)[k])


def test_zero_pose_figures(model):
    """All joints at 0: soles level below the hips, at the pelvis height (model figures)."""
    out = fk(np.zeros(3), np.zeros(3), np.zeros(model.nj))
    assert np.allclose(out.sole_R_p[2], -model.pelvis_height, atol=1e-15, rtol=0)
    assert np.allclose(out.sole_L_p[2], -model.pelvis_height, atol=1e-15, rtol=0)
    for R in (out.pelvis_R, out.chest_R, out.sole_R_R, out.sole_L_R):
        np.testing.assert_array_equal(R, np.eye(3))
