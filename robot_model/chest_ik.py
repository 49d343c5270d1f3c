"""Chest inverse kinematics: the chest joint angles of a chest orientation relative to the pelvis.

Python API
----------
``chest_ik_function() -> casadi.Function`` named ``hrp4c_chest_ik`` (cached): input ``rel_R``
3x3 = ``R_B^T R_chest`` (CHEST_Y_LINK relative to BODY), output ``q[3]`` = (CHEST_P, CHEST_R,
CHEST_Y) with ``rel_R = Ry(CHEST_P) Rx(CHEST_R) Rz(CHEST_Y)``, CHEST_R in [-pi/2, pi/2]
(III-B, eq. 3: the modified chest frame is turned back into joint angles).

``chest_ik(rel_R) -> q (3,)`` (NumPy; ``(N, 3, 3) -> (N, 3)`` for a batch).

The axis order is read from the model file (CHEST_P about y, CHEST_R about x, CHEST_Y about z,
chained with coinciding origins); the extraction is the generic Euler-angle inverse of
``robot_model.rotations``, so it follows the file if the axes change.
"""
import functools

import casadi as ca
import numpy as np

from .numpy_call import evaluate
from .rotations import coordinate_axis, euler_angles
from .urdf_model import RobotModel, load_model

CHEST_JOINTS = ("CHEST_P", "CHEST_R", "CHEST_Y")


def _chest_axes(model: RobotModel) -> tuple:
    joints = [model.joints[name] for name in CHEST_JOINTS]
    if joints[0].parent != model.root:
        raise ValueError(f"{CHEST_JOINTS[0]} must hang from {model.root}")
    for previous, joint in zip(joints, joints[1:]):
        if joint.parent != previous.child or np.any(joint.origin_xyz != 0.0):
            raise ValueError(f"{joint.name} must follow {previous.name} at the same origin")
    if any(np.any(joint.origin_rpy != 0.0) for joint in joints):
        raise ValueError("rotated chest joint origins are not supported by the chest IK")
    axes = tuple(coordinate_axis(joint.axis) for joint in joints)
    if None in axes or sorted(axes) != [0, 1, 2]:
        raise ValueError(f"the chest joints must turn about three distinct coordinate axes, got {axes}")
    return axes


@functools.lru_cache(maxsize=None)
def chest_ik_function(model: RobotModel | None = None) -> ca.Function:
    model = model or load_model()
    rel_R = ca.SX.sym("rel_R", 3, 3)
    q = ca.vertcat(*euler_angles(rel_R, _chest_axes(model)))
    return ca.Function("hrp4c_chest_ik", [rel_R], [q], ["rel_R"], ["q"])


def chest_ik(rel_R):
    (q,) = evaluate(chest_ik_function(), rel_R)
    return q
