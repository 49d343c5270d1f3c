"""Foot torque control (paper III-D, eq. 14-17; docs/controller.md §2.8).

Per foot i and axis (roll from the x torque, pitch from the y torque), eq. 14 with a neutral:
    delta' = (tau_ref - tau) / D - (delta - n) / T
- the torque term acts at every tick on every foot (eq. 14 as written);
- D: D_roll / D_pitch while the pattern has the foot on the ground, D_touchdown (both axes)
  while the pattern still has it in the air (a foot touching down early) and for T_landing
  after the foot's measured contact began (the landing window; both feet start as standing);
- the measured contact chooses where the foot returns to: loaded, to the pattern's orientation
  (n = 0) with T_support; in the air, to the given neutral (the ground ahead, §2.8a) with
  T_swing.
"""
from dataclasses import dataclass

import numpy as np

from .damping_control import damping_step_to
from .rotation import modify_rp


@dataclass
class FootDampingGains:
    D_roll: float
    D_pitch: float
    D_touchdown: float
    T_support: float
    T_swing: float
    limit: float
    T_landing: float = 0.0


class FootTorqueDamping:
    def __init__(self):
        self.reset()

    SINCE_TOUCH_CAP = 1e3

    def reset(self):
        self.delta = np.zeros((2, 2))   # [side][roll, pitch]
        self.since_touch = np.full(2, self.SINCE_TOUCH_CAP)
        self.was_contact = [True, True]

    def update(self, tau_ref, tau, pattern_contact, contact, neutral, gains, dt):
        """tau_ref, tau: [side][x, y] in the sole frames; pattern_contact, contact: [side];
        neutral: [side][roll, pitch] (or None: 0); gains: FootDampingGains."""
        g = gains
        for i in range(2):
            loaded = bool(contact[i])
            n = (0.0, 0.0) if loaded or neutral is None else (neutral[i][0], neutral[i][1])
            T = g.T_support if loaded else g.T_swing
            if loaded and not self.was_contact[i]:
                self.since_touch[i] = 0.0
            elif loaded and self.since_touch[i] < self.SINCE_TOUCH_CAP:
                self.since_touch[i] += dt
            self.was_contact[i] = loaded
            landing = loaded and self.since_touch[i] < g.T_landing
            soft = not pattern_contact[i] or landing
            Ds = (g.D_touchdown,) * 2 if soft else (g.D_roll, g.D_pitch)
            for a in range(2):
                self.delta[i, a] = damping_step_to(self.delta[i, a], n[a], tau_ref[i][a],
                                                   tau[i][a], Ds[a], T, dt, g.limit, True)

    def apply(self, side, R):
        """eq. 15: R R_rpy(droll, dpitch, 0)."""
        return modify_rp(R, self.delta[side, 0], self.delta[side, 1])
