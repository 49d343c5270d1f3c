"""Chest posture control (paper III-B, eq. 1-3; docs/controller.md §2.10)."""
from .rotation import modify_rp, saturate


class ChestPosture:
    def __init__(self):
        self.reset()

    def reset(self):
        self.dphi = 0.0
        self.dtheta = 0.0

    def update(self, rp_ref, rp, k_C, T_C, dt, limit):
        """rp_ref, rp: chest (roll, pitch) of the pattern and measured (eq. 1-2, forward Euler)."""
        dphi = self.dphi + dt * (k_C * (rp_ref[0] - rp[0]) - self.dphi / T_C)
        dtheta = self.dtheta + dt * (k_C * (rp_ref[1] - rp[1]) - self.dtheta / T_C)
        self.dphi = saturate(dphi, limit)
        self.dtheta = saturate(dtheta, limit)

    def apply(self, R):
        """eq. 3: R R_rpy(dphi, dtheta, 0)."""
        return modify_rp(R, self.dphi, self.dtheta)
