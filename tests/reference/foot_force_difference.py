"""Foot force difference control (paper III-E, eq. 18-21; docs/controller.md §2.9)."""
import numpy as np

from .damping_control import damping_step
from .rotation import modify_rp


class FootForceDifference:
    def __init__(self):
        self.reset()

    def reset(self):
        self.z_ctrl = 0.0

    def update(self, fz_ref, fz, active, D, T, dt, limit):
        """fz_ref, fz: [right, left]; active: both contacts confirmed (eq. 18)."""
        self.z_ctrl = damping_step(self.z_ctrl, fz_ref[1] - fz_ref[0], fz[1] - fz[0], D, T, dt,
                                   limit, bool(active))

    def pelvis(self, hip_distance, R_B):
        """eq. 21: (phi_ctrl, R_B R_rpy(phi_ctrl, 0, 0))."""
        phi = self.z_ctrl / hip_distance
        return phi, modify_rp(R_B, phi, 0.0)

    def soles(self, sole_p):
        """eq. 19-20: right sole z + z_ctrl/2, left sole z - z_ctrl/2."""
        p = np.array(sole_p, dtype=float)
        p[0, 2] = p[0, 2] + self.z_ctrl / 2.0
        p[1, 2] = p[1, 2] - self.z_ctrl / 2.0
        return p
