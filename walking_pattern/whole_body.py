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
- pelvis horizontal position such that the whole-body CoM of ``robot_model.kinematics.fk``
  equals the planned CoM: the root of r(p_B) = c_plan - c(p_B) (x, y) by the chord method
  p_B <- p_B + J^-1 r, J = dc/dp_B estimated once by central differences at the standing pose
  (in the pelvis-yaw frame, turned with the pelvis yaw). The CoM moves with the pelvis by the
  mass fraction that rides on it, about 0.81, and J changes little with the pose: each
  iteration divides the residual by about 20 on the walks of this project (7 iterations from
  the CoM itself to 1e-10 m). All samples are iterated together, one batch of CasADi calls.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from robot_model import load_model
from robot_model.kinematics import fk
from robot_model.leg_ik import leg_ik, leg_joint_names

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

    def joints(self, base_p, base_yaw, soles: Soles):
        """(q (N, 42), ik_status (N, 2)) for upright pelvis poses (base_p (N, 3), base_yaw (N,))."""
        n = len(soles)
        RBt = np.transpose(rot_z(base_yaw), (0, 2, 1))
        q = np.repeat(self.q_rest[None, :], n, axis=0)
        status = np.empty((n, 2))
        for column, (side, p, yaw) in enumerate((("R", soles.p_R, soles.yaw_R),
                                                 ("L", soles.p_L, soles.yaw_L))):
            rel_p = np.einsum("nij,nj->ni", RBt, p - base_p)
            rel_R = rot_z(yaw - base_yaw)             # R_B^T R_sole for upright frames
            q6, st = leg_ik(SIDE_NAMES[side], rel_p, rel_R)
            q[:, self.leg_index[side]] = q6
            status[:, column] = st
        return q, status

    @staticmethod
    def base_rpy(base_yaw):
        base_yaw = np.atleast_1d(base_yaw)
        return np.column_stack([np.zeros_like(base_yaw), np.zeros_like(base_yaw), base_yaw])

    def com(self, base_p, base_yaw, q):
        return fk(base_p, self.base_rpy(base_yaw), q).com

    def _com_of_pelvis(self, base_p, base_yaw, soles):
        q, status = self.joints(base_p, base_yaw, soles)
        return self.com(base_p, base_yaw, q), q, status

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
                     max_iterations: int = 12) -> Posture:
        """Pelvis at `height` with the whole-body CoM horizontally at com_xy (N, 2), to `tol` (m)
        or after max_iterations chord steps."""
        n = len(soles)
        base_yaw = mean_yaw(soles.yaw_R, soles.yaw_L)
        R2 = rot_z(base_yaw)[:, :2, :2]
        base_p = np.column_stack([com_xy, np.full(n, height)])
        J_inv = np.linalg.inv(self.com_jacobian(soles, base_p))
        # World-frame inverse per sample: R J^-1 R^T.
        J_inv_world = np.einsum("nij,jk,nlk->nil", R2, J_inv, R2)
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
