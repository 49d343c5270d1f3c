"""The controller's kinematics per tick: the FK outputs of ``robot_model.kinematics`` computed
lean, for both postures of a tick in one CasADi SX Function.

``robot_model.kinematics.fk_function`` is the reference: every link's frame in the world, link
by link from the base, and the CoM as the mass-weighted sum of every link's centre (it is the
one tested against PyBullet). The controller needs far less of it (docs/controller.md 2.2):
the chest and sole frames and the whole-body CoM. Here

- the frames are computed in the pelvis (BODY) frame, along the three chains that reach the
  chest and the soles only (the base rotation is applied once per output, not once per link);
- the CoM is the first moment of mass of the whole tree, accumulated from the leaves to the
  pelvis (``S(link) = m c + sum_children (M_child o_j + R_o Rot_j(q_j) S(child))``, in the link
  frame): per joint, one rotation of a vector about the joint axis instead of a 3x3 product and
  two matrix-vector products. The arms, neck and face enter only through it, computed once per
  posture in the pelvis frame;
- each joint's ``sin`` and ``cos`` are built once and shared by the chain and the CoM.

They equal the reference's outputs to rounding (tests/kinematics/test_tick_kinematics.py pins
1e-12 against ``fk_function``).

Python API
----------
``lean_fk_function() -> casadi.Function`` named ``hrp4c_fk`` (cached): the signature and
outputs of ``robot_model.kinematics.fk_function`` (``base_p[3], base_rpy[3], q[42]`` ->
``pelvis_R, chest_R, sole_R_p, sole_R_R, sole_L_p, sole_L_R, com``), lean.

``fk_tick_function() -> casadi.Function`` named ``hrp4c_fk_tick`` (cached): both postures of a
tick (docs/controller.md 2.2), inputs ``base_p[3], base_rpy[3], q_pat[42], meas_rp[2],
q_meas[42]``; outputs ``pat_<o>`` for the pattern ``FK(base_p, base_rpy, q_pat)`` then
``meas_<o>`` for the measured robot ``FK(base_p, (meas_rp[0], meas_rp[1], base_rpy[2]),
q_meas)``, ``<o>`` in ``FK_OUTPUTS``. The postures share the base position and the yaw's
sine and cosine.

``fk_tick(base_p, base_rpy, q_pat, meas_rp, q_meas) -> (FKResult, FKResult)`` (NumPy; batch as
in ``robot_model.numpy_call``).
"""
import functools

import casadi as ca
import numpy as np

from .kinematics import CHEST_LINK, FK_OUTPUTS, FKResult
from .numpy_call import evaluate
from .rotations import rot_axis, rot_x, rot_y, rot_z, rpy_to_matrix
from .urdf_model import LEFT_SOLE_LINK, RIGHT_SOLE_LINK, RobotModel, load_model, rpy_matrix

FRAME_LINKS = (CHEST_LINK, RIGHT_SOLE_LINK, LEFT_SOLE_LINK)
FUNCTION_OPTIONS = {"cse": True}   # common sub-expressions merged (CasADi >= 3.6)


def _joint_rotations(model: RobotModel, q) -> dict:
    """{joint name: Rot(axis, q_j)}, one sin/cos pair per revolute joint."""
    return {j.name: rot_axis(j.axis, q[i]) for i, j in enumerate(model.revolute)}


def _chain_frames(model: RobotModel, rotations: dict, links) -> dict:
    """{link: (p, R)} in the pelvis frame for `links` and the links on their chains."""
    frames = {model.root: (ca.SX.zeros(3, 1), ca.SX.eye(3))}
    for link in links:
        for joint in model.chain(link):
            if joint.child in frames:
                continue
            p_parent, r_parent = frames[joint.parent]
            # As in kinematics.link_frames: identity parts are skipped.
            p = p_parent + ca.mtimes(r_parent, ca.DM(joint.origin_xyz)) \
                if np.any(joint.origin_xyz != 0.0) else p_parent
            r = ca.mtimes(r_parent, ca.DM(rpy_matrix(joint.origin_rpy))) \
                if np.any(joint.origin_rpy != 0.0) else r_parent
            if joint.type == "revolute":
                r = ca.mtimes(r, rotations[joint.name])
            frames[joint.child] = (p, r)
    return frames


def _first_moment(model: RobotModel, rotations: dict, link: str):
    """(subtree mass, first moment of mass of the subtree in `link`'s frame)."""
    body = model.links[link]
    mass, moment = body.mass, ca.SX(ca.DM(body.mass * body.com))
    for joint in model.children(link):
        child_mass, v = _first_moment(model, rotations, joint.child)
        if joint.type == "revolute":
            v = ca.mtimes(rotations[joint.name], v)
        if np.any(joint.origin_rpy != 0.0):
            v = ca.mtimes(ca.DM(rpy_matrix(joint.origin_rpy)), v)
        if np.any(joint.origin_xyz != 0.0):
            v = v + ca.DM(child_mass * joint.origin_xyz)
        mass += child_mass
        moment = moment + v
    return mass, moment


def pelvis_frame_outputs(model: RobotModel, q) -> dict:
    """The chest and sole frames and the CoM in the pelvis frame: {name: SX}."""
    rotations = _joint_rotations(model, q)
    frames = _chain_frames(model, rotations, FRAME_LINKS)
    _, moment = _first_moment(model, rotations, model.root)
    return {"chest_R": frames[CHEST_LINK][1],
            "sole_R_p": frames[RIGHT_SOLE_LINK][0], "sole_R_R": frames[RIGHT_SOLE_LINK][1],
            "sole_L_p": frames[LEFT_SOLE_LINK][0], "sole_L_R": frames[LEFT_SOLE_LINK][1],
            "com": moment / model.mass}


def _world_outputs(local: dict, base_p, base_R) -> list:
    """The FK outputs in the world, in FK_OUTPUTS order."""
    out = {"pelvis_R": base_R}
    for name, value in local.items():
        out[name] = ca.mtimes(base_R, value) if name.endswith("_R") \
            else base_p + ca.mtimes(base_R, value)
    return [out[name] for name in FK_OUTPUTS]


@functools.lru_cache(maxsize=None)
def lean_fk_function(model: RobotModel | None = None) -> ca.Function:
    model = model or load_model()
    base_p = ca.SX.sym("base_p", 3)
    base_rpy = ca.SX.sym("base_rpy", 3)
    q = ca.SX.sym("q", model.nj)
    base_R = rpy_to_matrix(base_rpy)
    outputs = _world_outputs(pelvis_frame_outputs(model, q), base_p, base_R)
    return ca.Function("hrp4c_fk", [base_p, base_rpy, q], outputs,
                       ["base_p", "base_rpy", "q"], list(FK_OUTPUTS), FUNCTION_OPTIONS)


@functools.lru_cache(maxsize=None)
def fk_tick_function(model: RobotModel | None = None) -> ca.Function:
    model = model or load_model()
    base_p = ca.SX.sym("base_p", 3)
    base_rpy = ca.SX.sym("base_rpy", 3)
    q_pat = ca.SX.sym("q_pat", model.nj)
    meas_rp = ca.SX.sym("meas_rp", 2)
    q_meas = ca.SX.sym("q_meas", model.nj)
    yaw = rot_z(base_rpy[2])   # one sin/cos of the yaw for both postures
    pat_R = ca.mtimes([yaw, rot_y(base_rpy[1]), rot_x(base_rpy[0])])
    meas_R = ca.mtimes([yaw, rot_y(meas_rp[1]), rot_x(meas_rp[0])])
    outputs = (_world_outputs(pelvis_frame_outputs(model, q_pat), base_p, pat_R)
               + _world_outputs(pelvis_frame_outputs(model, q_meas), base_p, meas_R))
    names = [f"pat_{o}" for o in FK_OUTPUTS] + [f"meas_{o}" for o in FK_OUTPUTS]
    return ca.Function("hrp4c_fk_tick", [base_p, base_rpy, q_pat, meas_rp, q_meas], outputs,
                       ["base_p", "base_rpy", "q_pat", "meas_rp", "q_meas"], names,
                       FUNCTION_OPTIONS)


def lean_fk(base_p, base_rpy, q) -> FKResult:
    return FKResult(*evaluate(lean_fk_function(), base_p, base_rpy, q))


def fk_tick(base_p, base_rpy, q_pat, meas_rp, q_meas) -> tuple:
    out = evaluate(fk_tick_function(), base_p, base_rpy, q_pat, meas_rp, q_meas)
    n = len(FK_OUTPUTS)
    return FKResult(*out[:n]), FKResult(*out[n:])
