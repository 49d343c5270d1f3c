"""Swing-foot trajectory: from one footstep to the next, lifted, flat, landing at rest.

With s in [0, 1] the fraction of the single-support phase:

- height z(s) = h * 64 s^3 (1 - s)^3: 0 at both ends with zero velocity and acceleration, the
  lift height h at s = 1/2;
- horizontal position and yaw: the quintic smoothstep sigma(u) = 10 u^3 - 15 u^4 + 6 u^5 of
  u = clamp((s - m) / (1 - 2 m), 0, 1): the foot rises for a margin m of the phase before it
  moves forward (no scuffing at lift-off) and comes down vertically over the last m (it lands
  on the planned footstep, not while sliding onto it); zero velocity and acceleration at
  lift-off and touchdown;
- roll and pitch 0: the sole stays flat, so it lands flat.

At s = 1, sigma = 1 and z = 0 exactly, and the position is written (1 - sigma) start + sigma target,
so the foot lands exactly on the footstep. The yaw turns by the wrapped difference of the
footstep yaws (the short way round).
"""
from __future__ import annotations

import numpy as np

from .footsteps import Footstep, wrap_angle

DEFAULT_LIFT = 0.04          # m, foot clearance at mid-swing
DEFAULT_MARGIN = 0.1         # fraction of single support spent rising / coming down vertically


def smoothstep5(u):
    """10 u^3 - 15 u^4 + 6 u^5: 0 -> 1 with zero first and second derivatives at both ends."""
    u = np.asarray(u, dtype=float)
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u))


def lift_profile(s):
    """64 s^3 (1 - s)^3: 0 at the ends (with zero velocity and acceleration), 1 at s = 1/2."""
    s = np.asarray(s, dtype=float)
    return 64.0 * (s * (1.0 - s)) ** 3


def swing_pose(s, start: Footstep, target: Footstep, lift: float = DEFAULT_LIFT,
               margin: float = DEFAULT_MARGIN) -> np.ndarray:
    """(len(s), 4) sole poses (x, y, z, yaw) of the swing foot at phase fractions s in [0, 1]."""
    if lift < 0:
        raise ValueError("lift must be >= 0")
    if not 0.0 <= margin < 0.5:
        raise ValueError("margin must be in [0, 0.5)")
    s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, 1.0)
    sigma = smoothstep5(np.clip((s - margin) / (1.0 - 2.0 * margin), 0.0, 1.0))
    pose = np.empty((s.size, 4))
    pose[:, 0] = (1.0 - sigma) * start.x + sigma * target.x
    pose[:, 1] = (1.0 - sigma) * start.y + sigma * target.y
    pose[:, 2] = lift * lift_profile(s)
    pose[:, 3] = start.yaw + sigma * wrap_angle(target.yaw - start.yaw)
    return pose
