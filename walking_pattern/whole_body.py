"""Whole-body posture of the pattern: pelvis placed under the planned CoM, legs by the FMU's IK.

Per sample, given both sole poses (flat, yaw psi_R, psi_L) and the planned horizontal CoM:

- pelvis (BODY) and chest upright; pelvis yaw psi_B = psi_R + wrap(psi_L - psi_R) / 2, the mean
  of the sole yaws taken as in the ground frame of docs/controller.md §2.4; chest joints 0, so
  the chest has the pelvis attitude;
- pelvis height fixed (``pelvis_height_for_com_height`` chooses it for z_c);
- legs: the analytical IK of ``robot_model.leg_ik`` (the same CasADi function the FMU is built
  from) with rel_p = R_B^T (p_sole - p_B), rel_R = R_B^T R_sole;
- every other joint at a fixed relaxed pose (``RELAXED_POSE``: arms slightly away from the body,
  elbows a little bent);
- pelvis horizontal position such that the whole-body CoM of ``robot_model.kinematics``
  equals the planned CoM: the root of r(p_B) = c_plan - c(p_B) (x, y) by the chord method
  p_B <- p_B + J^-1 r, J = dc/dp_B estimated once by central differences at the standing pose
  (in the pelvis-yaw frame, turned with the pelvis yaw). The CoM moves with the pelvis by the
  mass fraction that rides on it, about 0.81, and J changes little with the pose: each
  iteration divides the residual by about 20 on the walks of this project (7 iterations from
  the CoM itself to 1e-10 m). All samples are iterated together, one batch of CasADi calls.

One iteration is one call of ``upright_pelvis_function``: both legs' IK and the whole-body CoM in
a single CasADi function of the pelvis and sole poses (the non-leg joints are constants), so a
batch passes 12 numbers a sample in and 17 out instead of the full FK's 48 and 45: converting
the arrays to and from CasADi was half the generator's time. A second placement along a
corrected CoM (the multibody stage, generator step 6) starts from the previous posture moved by
one chord step, which saves the iterations from the CoM itself.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.optimize import brentq

from robot_model import load_model
from robot_model.kinematics import centre_of_mass, link_frames
from robot_model.leg_ik import leg_ik_function, leg_joint_names
from robot_model.numpy_call import evaluate
from robot_model.rotations import rot_z as rot_z_sx

# Joints not set by the IK (rad). Right shoulder roll < 0 and left > 0 turn the arms outwards;
# elbow pitch < 0 bends the forearms forwards. Every other joint is 0 (the leg joints are then
# overwritten by the IK); the non-leg ones are within the limits of the model file (asserted in
# `relaxed_pose`).
RELAXED_POSE = {
    "R_SHOULDER_R": -0.12, "L_SHOULDER_R": 0.12,
    "R_ELBOW_P": -0.25, "L_ELBOW_P": -0.25,
}

SIDE_NAMES = {"R": "right", "L": "left"}


def relaxed_pose(model=None) -> np.ndarray:
    model = model or load_model()
    q = np.zeros(model.nj)
    for name, value in RELAXED_POSE.items():
        q[model.joint_index(name)] = value
    legs = [model.joint_index(n) for side in SIDE_NAMES.values() for n in leg_joint_names(side)]
    others = np.setdiff1d(np.arange(model.nj), legs)
    if np.any(q[others] < model.lower[others]) or np.any(q[others] > model.upper[others]):
        raise ValueError("RELAXED_POSE violates the joint limits of the model file")
    return q


def wrap(a):
    """Angles mapped to (-pi, pi] (docs/controller.md §1), elementwise."""
    w = np.remainder(np.asarray(a, dtype=float) + math.pi, 2.0 * math.pi) - math.pi
    return np.where(w == -math.pi, math.pi, w)


def mean_yaw(yaw_r, yaw_l):
    """Pelvis yaw from the sole yaws: psi_R + wrap(psi_L - psi_R) / 2."""
    return np.asarray(yaw_r) + wrap(np.asarray(yaw_l) - np.asarray(yaw_r)) / 2.0


def rot_z(yaw) -> np.ndarray:
    """(N, 3, 3) rotations about z."""
    yaw = np.atleast_1d(np.asarray(yaw, dtype=float))
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.zeros((yaw.size, 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    return R


@dataclass
class Soles:
    """Sole poses over N samples: position (N, 3) and yaw (N,) of each foot, world frame."""
    p_R: np.ndarray
    yaw_R: np.ndarray
    p_L: np.ndarray
    yaw_L: np.ndarray

    def __len__(self):
        return len(self.yaw_R)


@dataclass
class Posture:
    base_p: np.ndarray        # (N, 3) pelvis position
    base_yaw: np.ndarray      # (N,)
    q: np.ndarray             # (N, 42)
    ik_status: np.ndarray     # (N, 2) right, left: 0 reachable
    com: np.ndarray           # (N, 3) whole-body CoM of (base, q) by fk
    residual: np.ndarray      # (N,) |c_plan - c|, horizontal, m
    iterations: int


class WholeBodySolver:
    def __init__(self, model=None):
        self.model = model or load_model()
        self.q_rest = relaxed_pose(self.model)
        self.leg_index = {side: [self.model.joint_index(n) for n in leg_joint_names(SIDE_NAMES[side])]
                          for side in ("R", "L")}

    def _com_of_pelvis(self, base_p, base_yaw, soles):
        """(CoM (N, 3), q (N, 42), ik_status (N, 2)) of upright pelvis poses (base_p (N, 3),
        base_yaw (N,))."""
        com, q_R, q_L, status = evaluate(upright_pelvis_function(self.model), base_p, base_yaw,
                                         soles.p_R, soles.yaw_R, soles.p_L, soles.yaw_L)
        q = np.repeat(self.q_rest[None, :], len(soles), axis=0)
        q[:, self.leg_index["R"]] = q_R
        q[:, self.leg_index["L"]] = q_L
        return com, q, status

    def com_jacobian(self, soles: Soles, base_p, step: float = 1e-4) -> np.ndarray:
        """2x2 dc_xy/dp_B,xy at one pose (first sample of `soles`), in the pelvis-yaw frame."""
        soles = Soles(soles.p_R[:1], soles.yaw_R[:1], soles.p_L[:1], soles.yaw_L[:1])
        yaw = mean_yaw(soles.yaw_R, soles.yaw_L)
        R = rot_z(yaw)[0, :2, :2]
        J = np.empty((2, 2))
        for axis in range(2):
            delta = np.zeros(3)
            delta[:2] = R[:, axis] * step
            c_plus = self._com_of_pelvis(base_p[:1] + delta, yaw, soles)[0][0]
            c_minus = self._com_of_pelvis(base_p[:1] - delta, yaw, soles)[0][0]
            J[:, axis] = R.T @ (c_plus[:2] - c_minus[:2]) / (2.0 * step)
        return J

    def place_pelvis(self, com_xy, height: float, soles: Soles, tol: float = 1e-10,
                     max_iterations: int = 12, previous: Posture | None = None) -> Posture:
        """Pelvis at `height` with the whole-body CoM horizontally at com_xy (N, 2), to `tol` (m)
        or after max_iterations chord steps; from `previous` (a posture of the same soles and
        height placed for a nearby CoM) moved by one chord step if given, else from the CoM."""
        n = len(soles)
        base_yaw = mean_yaw(soles.yaw_R, soles.yaw_L)
        R2 = rot_z(base_yaw)[:, :2, :2]
        base_p = np.column_stack([com_xy, np.full(n, height)])
        J_inv = np.linalg.inv(self.com_jacobian(soles, base_p))
        # World-frame inverse per sample: R J^-1 R^T.
        J_inv_world = np.einsum("nij,jk,nlk->nil", R2, J_inv, R2)
        if previous is not None:
            base_p[:, :2] = previous.base_p[:, :2] + np.einsum(
                "nij,nj->ni", J_inv_world, com_xy - previous.com[:, :2])
        iterations = 0
        while True:
            com, q, status = self._com_of_pelvis(base_p, base_yaw, soles)
            r = com_xy - com[:, :2]
            residual = np.hypot(r[:, 0], r[:, 1])
            if residual.max() <= tol or iterations >= max_iterations:
                break
            base_p[:, :2] += np.einsum("nij,nj->ni", J_inv_world, r)
            iterations += 1
        return Posture(base_p, base_yaw, q, status, com, residual, iterations)

    def pelvis_height_for_com_height(self, z_c: float, soles: Soles, com_xy) -> float:
        """The pelvis height at which the CoM of the standing pose (first sample of `soles`,
        CoM horizontally at com_xy[0]) is z_c above the ground (z = 0)."""
        first = Soles(soles.p_R[:1], soles.yaw_R[:1], soles.p_L[:1], soles.yaw_L[:1])
        target = np.asarray(com_xy, dtype=float)[:1]

        def com_height_error(h):
            return self.place_pelvis(target, h, first).com[0, 2] - z_c

        # Bracket: from a deep crouch to the stretched legs (the knee straight, IK at its limit).
        low, high = 0.45, self.model.pelvis_height - 1e-6
        if com_height_error(low) > 0 or com_height_error(high) < 0:
            raise ValueError(f"z_c = {z_c} m is outside the CoM heights this model can stand at")
        return brentq(com_height_error, low, high, xtol=1e-12)


@functools.lru_cache(maxsize=None)
def upright_pelvis_function(model) -> ca.Function:
    """(base_p, base_yaw, p_R, yaw_R, p_L, yaw_L) -> (com, q_R, q_L, ik_status): both legs by the
    analytical IK for an upright pelvis and flat soles (rel_p = R_B^T (p_sole - p_B), rel_R =
    Rz(yaw_sole - yaw_B)), every other joint at ``relaxed_pose``, and the whole-body CoM of the
    model file's kinematics for that posture."""
    base_p, p_R, p_L = (ca.SX.sym(name, 3) for name in ("base_p", "p_R", "p_L"))
    base_yaw, yaw_R, yaw_L = (ca.SX.sym(name) for name in ("base_yaw", "yaw_R", "yaw_L"))
    R_B = rot_z_sx(base_yaw)
    q = [ca.SX(value) for value in relaxed_pose(model)]
    legs, status = [], []
    for side, p, yaw in (("R", p_R, yaw_R), ("L", p_L, yaw_L)):
        name = SIDE_NAMES[side]
        q6, unreachable = leg_ik_function(name, model)(ca.mtimes(R_B.T, p - base_p),
                                                     rot_z_sx(yaw - base_yaw))
        for k, joint in enumerate(leg_joint_names(name)):
            q[model.joint_index(joint)] = q6[k]
        legs.append(q6)
        status.append(unreachable)
    com = centre_of_mass(model, link_frames(model, base_p, R_B, ca.vertcat(*q)))
    return ca.Function("upright_pelvis", [base_p, base_yaw, p_R, yaw_R, p_L, yaw_L],
                       [com, legs[0], legs[1], ca.vertcat(*status)],
                       ["base_p", "base_yaw", "p_R", "yaw_R", "p_L", "yaw_L"],
                       ["com", "q_R", "q_L", "ik_status"])
