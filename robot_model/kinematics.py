"""Forward kinematics and whole-body centre of mass of the model, as a CasADi SX Function.

Python API
----------
``fk_function() -> casadi.Function`` named ``hrp4c_fk`` (cached), inputs
``base_p[3], base_rpy[3], q[42]``, outputs ``pelvis_R 3x3, chest_R 3x3, sole_R_p[3],
sole_R_R 3x3, sole_L_p[3], sole_L_R 3x3, com[3]``, all in the world frame:

- base = the BODY link frame, at ``base_p`` with ``R = Rz(yaw) Ry(pitch) Rx(roll)``,
  ``base_rpy = (roll, pitch, yaw)``;
- ``q``: the 42 revolute joints in model-file order (``load_model().joint_names``);
- chest = the CHEST_Y_LINK frame; soles = the R_SOLE_LINK / L_SOLE_LINK frames (the sole
  origins are the paper's foot positions p_i, eq. 4-13);
- ``com``: the centre of mass of every link of the file, sole and IMU links included.

``fk(base_p, base_rpy, q) -> FKResult`` (NumPy), a NamedTuple with the same field names as the
outputs: ``(3, 3)`` matrices and ``(3,)`` vectors. Every argument may carry a leading batch
dimension N (then every field does); see ``robot_model.numpy_call``.

``link_frames(model, base_p, base_R, q) -> dict[link name, (p, R)]``: the SX frames of every
link, for other CasADi code built on the same model.
"""
import functools
from typing import NamedTuple

import casadi as ca
import numpy as np

from .numpy_call import evaluate
from .rotations import rot_axis, rpy_to_matrix
from .urdf_model import LEFT_SOLE_LINK, RIGHT_SOLE_LINK, RobotModel, load_model, rpy_matrix

CHEST_LINK = "CHEST_Y_LINK"
FK_OUTPUTS = ("pelvis_R", "chest_R", "sole_R_p", "sole_R_R", "sole_L_p", "sole_L_R", "com")


class FKResult(NamedTuple):
    pelvis_R: np.ndarray
    chest_R: np.ndarray
    sole_R_p: np.ndarray
    sole_R_R: np.ndarray
    sole_L_p: np.ndarray
    sole_L_R: np.ndarray
    com: np.ndarray


def link_frames(model: RobotModel, base_p, base_R, q) -> dict:
    """Frames of all links: child = parent * origin(xyz, rpy) * rotation(axis, q_joint)."""
    index = {name: i for i, name in enumerate(model.joint_names)}
    frames = {model.root: (base_p, base_R)}
    pending = [model.root]
    while pending:
        parent = pending.pop()
        p_parent, r_parent = frames[parent]
        for joint in model.children(parent):
            # Constant parts are skipped when they are the identity, so that a chain of
            # intersecting axes does not accumulate multiplications by 0 and 1.
            p = p_parent + ca.mtimes(r_parent, ca.DM(joint.origin_xyz)) \
                if np.any(joint.origin_xyz != 0.0) else p_parent
            r = ca.mtimes(r_parent, ca.DM(rpy_matrix(joint.origin_rpy))) \
                if np.any(joint.origin_rpy != 0.0) else r_parent
            if joint.type == "revolute":
                r = ca.mtimes(r, rot_axis(joint.axis, q[index[joint.name]]))
            frames[joint.child] = (p, r)
            pending.append(joint.child)
    return frames


def centre_of_mass(model: RobotModel, frames: dict):
    weighted = sum(link.mass * (frames[name][0] + ca.mtimes(frames[name][1], ca.DM(link.com)))
                   for name, link in model.links.items())
    return weighted / model.mass


@functools.lru_cache(maxsize=None)
def fk_function(model: RobotModel | None = None) -> ca.Function:
    model = model or load_model()
    base_p = ca.SX.sym("base_p", 3)
    base_rpy = ca.SX.sym("base_rpy", 3)
    q = ca.SX.sym("q", model.nj)
    base_R = rpy_to_matrix(base_rpy)
    frames = link_frames(model, base_p, base_R, q)
    outputs = [base_R, frames[CHEST_LINK][1],
               frames[RIGHT_SOLE_LINK][0], frames[RIGHT_SOLE_LINK][1],
               frames[LEFT_SOLE_LINK][0], frames[LEFT_SOLE_LINK][1],
               centre_of_mass(model, frames)]
    return ca.Function("hrp4c_fk", [base_p, base_rpy, q], outputs,
                       ["base_p", "base_rpy", "q"], list(FK_OUTPUTS))


def fk(base_p, base_rpy, q) -> FKResult:
    return FKResult(*evaluate(fk_function(), base_p, base_rpy, q))
