"""Rotations and small vector helpers (docs/controller.md §1).

``R_rpy(phi, theta, psi) = Rz(psi) Ry(theta) Rx(phi)``; ``rpy`` is its inverse with the formulas
of the spec; ``wrap`` maps to (-pi, pi].
"""
import math

import numpy as np


def Rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def Ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def Rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def R_rpy(phi, theta, psi):
    """Rz(psi) Ry(theta) Rx(phi)."""
    return Rz(psi) @ Ry(theta) @ Rx(phi)


def rpy(R):
    """(phi, theta, psi) of R by the formulas of docs/controller.md §1."""
    R = np.asarray(R, dtype=float)
    phi = math.atan2(R[2, 1], R[2, 2])
    theta = math.atan2(-R[2, 0], math.hypot(R[2, 1], R[2, 2]))
    psi = math.atan2(R[1, 0], R[0, 0])
    return np.array([phi, theta, psi])


def yaw(R):
    return math.atan2(R[1, 0], R[0, 0])


def wrap(a):
    """a mapped to (-pi, pi]."""
    w = math.fmod(a, 2.0 * math.pi)          # (-2pi, 2pi), sign of a
    if w > math.pi:
        w -= 2.0 * math.pi
    elif w <= -math.pi:
        w += 2.0 * math.pi
    return w


def clamp(x, lo, hi):
    return min(max(x, lo), hi)


def saturate(x, limit):
    return clamp(x, -limit, limit)


def modify_rp(R, dphi, dtheta):
    """R R_rpy(dphi, dtheta, 0); R itself (bit for bit, a copy) when both angles are exactly 0
    (docs/controller.md §2.11: a zero modification is not a multiplication by identity)."""
    R = np.array(R, dtype=float)
    if dphi == 0.0 and dtheta == 0.0:
        return R
    return R @ R_rpy(dphi, dtheta, 0.0)


def cross(a, b):
    return np.cross(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
