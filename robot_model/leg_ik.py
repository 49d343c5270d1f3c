"""Analytical leg inverse kinematics (closed form), as CasADi SX Functions.

Python API
----------
``leg_ik_function(side) -> casadi.Function`` (cached), ``side`` in ``("right", "left")``, named
``hrp4c_leg_ik_right`` / ``hrp4c_leg_ik_left``: inputs ``rel_p[3], rel_R 3x3``, the sole pose
relative to the pelvis (BODY) frame, ``rel_p = R_B^T (p_sole - p_B)``, ``rel_R = R_B^T R_sole``;
outputs ``q[6]`` (HIP_Y, HIP_R, HIP_P, KNEE_P, ANKLE_P, ANKLE_R of that leg) and ``status[1]``:
0.0 when the pose is reachable (then FK(q) is the pose to rounding error), 1.0 when it is not
and ``q`` is the nearest reachable solution (clamped). The sole orientation is always met.
A sole too far from (too close to) the hip is pulled (pushed) along the hip-ankle line onto the
reach of the stretched (fully folded) knee: the nearest reachable sole position, whenever that
point keeps the hip at least |d| from the foot's x axis through the ankle. Otherwise the lateral
knee offset cannot be realised (a foot turned about 90 deg from the leg, or an ankle within
sqrt((a-b)^2 + d^2) of the hip) and the ankle roll is solved as if the hip were on that
cylinder: a reachable solution near the target, not necessarily the nearest. ``q`` is
always finite: acos/asin are replaced by atan2 of clamped square roots and the one division is
bounded away from 0. The knee bends positive (``[0, pi]``). Joint limits are not applied here
(the controller clamps them, docs/controller.md 2.11).

``leg_ik_right(rel_p, rel_R) -> (q[6], status)``, ``leg_ik_left(...)``,
``leg_ik(side, rel_p, rel_R)``: NumPy wrappers (``status`` a float, 0.0 or 1.0); a leading batch
dimension N on the inputs gives ``q (N, 6)`` and ``status (N,)``.

Geometry (from the model file, asserted at build time): the hip yaw, roll and pitch axes
intersect at the HIP_Y origin; the knee sits at ``(0, d, -a)`` in the hip-pitch frame
(``d``: the lateral offset along the pitch axes, > 0 right, < 0 left); the ankle pitch
and roll axes intersect at ``(0, 0, -b)`` below the knee; the sole frame is fixed to the
ankle-roll link.
"""
import functools

import casadi as ca
import numpy as np

from .numpy_call import evaluate
from .rotations import coordinate_axis, euler_angles, rot_x, rot_y
from .urdf_model import RobotModel, load_model, rpy_matrix

SIDES = {"right": "R", "left": "L"}
LEG_JOINTS = ("HIP_Y", "HIP_R", "HIP_P", "KNEE_P", "ANKLE_P", "ANKLE_R")
# Joint axes the closed form is written for: z, x, y, y, y, x.
LEG_AXES = (2, 0, 1, 1, 1, 0)


def leg_joint_names(side: str) -> tuple:
    return tuple(f"{SIDES[side]}_{name}" for name in LEG_JOINTS)


def _leg_geometry(model: RobotModel, side: str) -> dict:
    """The figures of one leg, checking the structure the closed form relies on."""
    names = leg_joint_names(side)
    joints = [model.joints[name] for name in names]
    if joints[0].parent != model.root:
        raise ValueError(f"{names[0]} must hang from {model.root}")
    for previous, joint in zip(joints, joints[1:]):
        if joint.parent != previous.child:
            raise ValueError(f"{joint.name} must follow {previous.name}")
    for joint, axis in zip(joints, LEG_AXES):
        if joint.type != "revolute" or coordinate_axis(joint.axis) != axis:
            raise ValueError(f"{joint.name}: the leg IK needs a revolute joint about axis {axis}")
        if np.any(joint.origin_rpy != 0.0):
            raise ValueError(f"{joint.name}: rotated joint origins are not supported by the leg IK")
    hip_y, hip_r, hip_p, knee, ankle_p, ankle_r = joints
    for joint in (hip_r, hip_p, ankle_r):
        if np.any(joint.origin_xyz != 0.0):
            raise ValueError(f"{joint.name}: the hip (ankle) axes must intersect")
    if knee.origin_xyz[0] != 0.0 or knee.origin_xyz[2] >= 0.0:
        raise ValueError(f"{knee.name}: the knee must lie straight below the hip")
    if np.any(ankle_p.origin_xyz[:2] != 0.0) or ankle_p.origin_xyz[2] >= 0.0:
        raise ValueError(f"{ankle_p.name}: the ankle must lie straight below the knee")
    soles = [j for j in model.children(ankle_r.child) if j.type == "fixed"
             and j.child.endswith("SOLE_LINK")]
    if len(soles) != 1:
        raise ValueError(f"{ankle_r.child}: expected one fixed sole link")
    sole = soles[0]
    return dict(hip=hip_y.origin_xyz, d=float(knee.origin_xyz[1]), a=float(-knee.origin_xyz[2]),
                b=float(-ankle_p.origin_xyz[2]), sole_xyz=sole.origin_xyz,
                sole_R=rpy_matrix(sole.origin_rpy), sole_rotated=bool(np.any(sole.origin_rpy != 0.0)))


@functools.lru_cache(maxsize=None)
def leg_ik_function(side: str, model: RobotModel | None = None) -> ca.Function:
    model = model or load_model()
    g = _leg_geometry(model, side)
    a, b, d = g["a"], g["b"], g["d"]
    rel_p = ca.SX.sym("rel_p", 3)
    rel_R = ca.SX.sym("rel_R", 3, 3)

    # Ankle-roll (foot) frame from the sole frame.
    foot_R = ca.mtimes(rel_R, ca.DM(g["sole_R"].T)) if g["sole_rotated"] else rel_R
    ankle = rel_p - ca.mtimes(foot_R, ca.DM(g["sole_xyz"]))
    # r: the vector ankle -> hip in the foot frame (Kajita's r = R_7^T (p_1 - p_7)).
    r = ca.mtimes(foot_R.T, ca.DM(g["hip"]) - ankle)

    # With the foot orientation fixed, r and the sole position are related by an isometry, and
    # the ankles the leg can reach form the shell (a-b)^2 + d^2 <= |r|^2 <= (a+b)^2 + d^2 (knee
    # law of cosines): an unreachable r is projected radially onto it, its nearest point.
    reach_max2, reach_min2 = (a + b) ** 2 + d * d, (a - b) ** 2 + d * d
    r2 = ca.dot(r, r)
    too_far, too_close = r2 > reach_max2, r2 < reach_min2
    # The floor on r2 only keeps r = 0 finite (it stays 0: no direction to project along).
    scale = ca.if_else(too_far, ca.sqrt(reach_max2 / ca.fmax(r2, reach_min2)),
                       ca.if_else(too_close, ca.sqrt(reach_min2 / ca.fmax(r2, 1e-300)), 1.0))
    r = scale * r
    rx, ry, rz = r[0], r[1], r[2]

    # The lateral offset d lies along the pitch axes, so it stays constant in every pitch frame:
    # in the ankle-pitch frame the hip is at (w_x, -d, w_z) with w_x = r_x, and the ankle roll
    # turns (-d, w_z) into (r_y, r_z). Reachable iff rho^2 = r_y^2 + r_z^2 >= d^2.
    lateral = ry * ry + rz * rz - d * d
    wz = ca.sqrt(ca.fmax(lateral, 0.0))
    # Ankle roll: the angle from (-d, w_z) to (r_y, r_z), i.e. atan2(r_y, r_z) + asin(d / rho)
    # for w_z >= 0 (the hip above the ankle), written as one atan2 so that it needs no division.
    q_ankle_r = ca.atan2(ry * wz + rz * d, rz * wz - ry * d)

    # Sagittal two-link problem with C^2 = |r|^2 - d^2 (law of cosines for the knee); the half-
    # angle form tan^2(q/2) = ((a+b)^2 - C^2) / (C^2 - (a-b)^2) stays accurate near the
    # stretched knee, where acos loses half the digits, and needs no domain guard.
    # The clamps at 0 absorb the rounding of a pose on the boundary of the shell.
    c2 = rx * rx + wz * wz
    q_knee = 2.0 * ca.atan2(ca.sqrt(ca.fmax((a + b) ** 2 - c2, 0.0)),
                            ca.sqrt(ca.fmax(c2 - (a - b) ** 2, 0.0)))
    # On the projected shell the knee is exactly stretched (0) or folded (pi): the half-angle
    # form has an infinite slope there, and rounding of c2 would move it by ~1e-8 rad.
    q_knee = ca.if_else(too_far, 0.0, ca.if_else(too_close, ca.pi, q_knee))
    # Ankle pitch: the angle from the hip direction in the ankle-pitch frame, w = (r_x, w_z),
    # to the one in the shank frame, u = (-a sin q_knee, b + a cos q_knee) (x, z components).
    ux, uz = -a * ca.sin(q_knee), b + a * ca.cos(q_knee)
    q_ankle_p = ca.atan2(ux * wz - uz * rx, uz * wz + ux * rx)

    # Hip: R_hip = Rz(y) Rx(r) Ry(p) = R_foot Rx(q_ankle_r)^T Ry(q_knee + q_ankle_p)^T.
    hip_R = ca.mtimes([foot_R, rot_x(-q_ankle_r), rot_y(-(q_knee + q_ankle_p))])
    q_hip_y, q_hip_r, q_hip_p = euler_angles(hip_R, LEG_AXES[:3])

    status = ca.logic_or(ca.logic_or(too_far, too_close), lateral < 0.0)
    q = ca.vertcat(q_hip_y, q_hip_r, q_hip_p, q_knee, q_ankle_p, q_ankle_r)
    return ca.Function(f"hrp4c_leg_ik_{side}", [rel_p, rel_R], [q, status],
                       ["rel_p", "rel_R"], ["q", "status"])


def leg_ik(side: str, rel_p, rel_R):
    return evaluate(leg_ik_function(side), rel_p, rel_R)


def leg_ik_right(rel_p, rel_R):
    return leg_ik("right", rel_p, rel_R)


def leg_ik_left(rel_p, rel_R):
    return leg_ik("left", rel_p, rel_R)
