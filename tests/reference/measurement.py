"""Measured ZMP from the ankle F/T sensors and CoM velocity relative to the support
(paper III-A, IV-A; docs/controller.md §2.5)."""
import numpy as np

from .ground_frame import ground_origin
from .rotation import Rz


def measured_zmp(sole_p, sole_R, wrench, h, fz_min):
    """ZMP (world x, y) of both feet on the plane z = h, or None when the total vertical force
    is below fz_min. wrench[i] = (fx, fy, fz, mx, my, mz) of the ground on foot i, in its sole
    frame, moment about the sole origin."""
    F = np.zeros(3)
    M = np.zeros(3)
    for i in range(2):
        R = np.asarray(sole_R[i], dtype=float)
        p = np.asarray(sole_p[i], dtype=float)
        f = R @ np.asarray(wrench[i][0:3], dtype=float)
        m = R @ np.asarray(wrench[i][3:6], dtype=float)
        F += f
        M += np.cross(p, f) + m
    if not F[2] >= fz_min:
        return None
    return np.array([(h * F[0] - M[1]) / F[2], (M[0] + h * F[1]) / F[2]])


class ComVelocity:
    """v_raw = Rz(psi)^T ((c - o) - (c_prev - o_prev)) / dt, o_prev by the current phase rule on
    the previous soles; v = v + beta (v_raw - v), beta = dt / (T + dt); v = 0 at the first call."""

    def __init__(self):
        self.reset()

    def reset(self):
        self.prev_com = np.zeros(3)
        self.prev_sole_p = np.zeros((2, 3))
        self.vel = np.zeros(2)
        self.initialized = False

    def update(self, phase, g, com, sole_p, dt, T):
        com = np.asarray(com, dtype=float)
        sole_p = np.asarray(sole_p, dtype=float)
        if not self.initialized:
            self.vel = np.zeros(2)
            self.initialized = True
        else:
            o_prev = ground_origin(phase, self.prev_sole_p)
            v_raw = (Rz(g.psi).T @ ((com - g.o) - (self.prev_com - o_prev)) / dt)[0:2]
            beta = dt / (T + dt)
            self.vel = self.vel + beta * (v_raw - self.vel)
        self.prev_com = com.copy()
        self.prev_sole_p = sole_p.copy()
        return self.vel.copy()
