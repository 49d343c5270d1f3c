"""Support phase and ground frame (paper IV-A, Fig. 8; docs/controller.md §2.3-2.4).

A ground frame is ``GroundFrame(o, psi)``: origin on the ground (world 3-vector) and yaw; its
z axis is vertical. ``to_local(p) = Rz(psi)^T (p - o)``, ``to_world(p) = Rz(psi) p + o``.
"""
from dataclasses import dataclass

import numpy as np

from .rotation import Rz, wrap, yaw

DS, SS_R, SS_L, NONE = 0, 1, 2, 3


def support_phase(contact_R, contact_L):
    if contact_R and contact_L:
        return DS
    if contact_R:
        return SS_R
    if contact_L:
        return SS_L
    return NONE


@dataclass
class GroundFrame:
    o: np.ndarray
    psi: float

    def to_local(self, p):
        p = np.asarray(p, dtype=float)
        return Rz(self.psi).T @ (p - self.o)

    def to_world(self, p):
        p = np.asarray(p, dtype=float)
        return Rz(self.psi) @ p + self.o


def ground_origin(phase, sole_p):
    """The origin of the rule of `phase` for the soles `sole_p` ([right, left] world 3-vectors)."""
    p_R = np.asarray(sole_p[0], dtype=float)
    p_L = np.asarray(sole_p[1], dtype=float)
    if phase == SS_R:
        return p_R.copy()
    if phase == SS_L:
        return p_L.copy()
    return (p_R + p_L) / 2.0


def ground_frame_from_soles(phase, sole_p, sole_R):
    o = ground_origin(phase, sole_p)
    yR, yL = yaw(sole_R[0]), yaw(sole_R[1])
    if phase == SS_R:
        psi = yR
    elif phase == SS_L:
        psi = yL
    else:
        psi = yR + wrap(yL - yR) / 2.0
    return GroundFrame(o, psi)
