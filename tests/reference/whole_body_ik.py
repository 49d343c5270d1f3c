"""Inverse kinematics of the modified frames to the joint command (paper III-A;
docs/controller.md §2.11).

    cmd = ref.q + (IK(modified frames) - IK(pattern frames))     (legs and chest)

Joints whose correction is not exactly 0 are clamped to the model's limits (status bit 4 when a
clamp changes a value); every other joint passes ref.q through bit for bit. The leg and chest
IK are the CasADi functions of robot_model (verified separately against PyBullet).
"""
from dataclasses import dataclass, field

import numpy as np

IK_STATUS_RIGHT_LEG = 1
IK_STATUS_LEFT_LEG = 2
IK_STATUS_JOINT_LIMIT = 4

LEG_JOINTS = {0: ("R_HIP_Y", "R_HIP_R", "R_HIP_P", "R_KNEE_P", "R_ANKLE_P", "R_ANKLE_R"),
              1: ("L_HIP_Y", "L_HIP_R", "L_HIP_P", "L_KNEE_P", "L_ANKLE_P", "L_ANKLE_R")}
CHEST_JOINTS = ("CHEST_P", "CHEST_R", "CHEST_Y")


@dataclass
class BodyFrames:
    pelvis_p: np.ndarray
    pelvis_R: np.ndarray
    sole_p: np.ndarray          # (2, 3) [right, left]
    sole_R: np.ndarray          # (2, 3, 3)
    chest_R: np.ndarray

    def __post_init__(self):
        self.pelvis_p = np.asarray(self.pelvis_p, dtype=float)
        self.pelvis_R = np.asarray(self.pelvis_R, dtype=float)
        self.sole_p = np.asarray(self.sole_p, dtype=float)
        self.sole_R = np.asarray(self.sole_R, dtype=float)
        self.chest_R = np.asarray(self.chest_R, dtype=float)


class Kinematics:
    """The robot_model CasADi functions, imported once, with the model's joint indices."""

    def __init__(self):
        import robot_model
        from robot_model.chest_ik import chest_ik
        from robot_model.kinematics import fk
        from robot_model.leg_ik import leg_ik

        self.model = robot_model.load_model()
        self.fk = fk
        self._leg_ik = leg_ik
        self._chest_ik = chest_ik
        idx = self.model.joint_index
        self.leg_index = {s: np.array([idx(n) for n in LEG_JOINTS[s]]) for s in (0, 1)}
        self.chest_index = np.array([idx(n) for n in CHEST_JOINTS])
        self.lower = np.asarray(self.model.lower, dtype=float)
        self.upper = np.asarray(self.model.upper, dtype=float)

    def leg_ik(self, side, rel_p, rel_R):
        q, status = self._leg_ik("right" if side == 0 else "left", rel_p, rel_R)
        return np.asarray(q, dtype=float), bool(status != 0.0)

    def chest_ik(self, rel_R):
        return np.asarray(self._chest_ik(rel_R), dtype=float)


_KIN = None


def kinematics():
    global _KIN
    if _KIN is None:
        _KIN = Kinematics()
    return _KIN


def leg_relative_pose(frames, side):
    R_B = frames.pelvis_R
    return R_B.T @ (frames.sole_p[side] - frames.pelvis_p), R_B.T @ frames.sole_R[side]


def whole_body_ik(ref_q, pattern, modified, kin=None):
    """(status bits, cmd_q). A leg's IK bit is set when its modified or its pattern pose is not
    reachable (docs §2.11 does not say which of the two; see the verification report)."""
    kin = kin or kinematics()
    ref_q = np.asarray(ref_q, dtype=float)
    cmd = ref_q.copy()
    status = 0
    corrections = []
    for side, bit in ((0, IK_STATUS_RIGHT_LEG), (1, IK_STATUS_LEFT_LEG)):
        q_mod, st_mod = kin.leg_ik(side, *leg_relative_pose(modified, side))
        q_pat, st_pat = kin.leg_ik(side, *leg_relative_pose(pattern, side))
        if st_mod or st_pat:
            status |= bit
        corrections.append((kin.leg_index[side], q_mod - q_pat))
    q_mod = kin.chest_ik(modified.pelvis_R.T @ modified.chest_R)
    q_pat = kin.chest_ik(pattern.pelvis_R.T @ pattern.chest_R)
    corrections.append((kin.chest_index, q_mod - q_pat))
    for index, corr in corrections:
        for j, c in zip(index, corr):
            if c != 0.0:
                v = ref_q[j] + c
                clamped = min(max(v, kin.lower[j]), kin.upper[j])
                if clamped != v:
                    status |= IK_STATUS_JOINT_LIMIT
                cmd[j] = clamped
    return status, cmd
