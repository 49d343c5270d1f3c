"""Foot torque control (paper III-D, eq. 14-17; docs/controller.md §2.8)."""
import numpy as np

from .damping_control import damping_step
from .rotation import modify_rp


class FootTorqueDamping:
    def __init__(self):
        self.reset()

    def reset(self):
        self.delta = np.zeros((2, 2))   # [side][roll, pitch]

    def update(self, tau_ref, tau, contact, D_roll, D_pitch, T, dt, limit):
        """tau_ref, tau: [side][x, y] in the sole frames; contact[side]: confirmed."""
        for i in range(2):
            for a, D in ((0, D_roll), (1, D_pitch)):
                self.delta[i, a] = damping_step(self.delta[i, a], tau_ref[i][a], tau[i][a], D, T,
                                                dt, limit, bool(contact[i]))

    def apply(self, side, R):
        """eq. 15: R R_rpy(droll, dpitch, 0)."""
        return modify_rp(R, self.delta[side, 0], self.delta[side, 1])
