"""The pattern's pelvis acceleration and the accelerometer compensated by it
(docs/controller.md §2.1a; fmu_src/pattern_acceleration.c)."""
import numpy as np

from .rotation import R_rpy


class PatternAcceleration:
    def __init__(self):
        self.p = np.zeros((2, 3))       # pelvis position of ticks k-1, k-2
        self.n = 0

    def update(self, base_p, dt, a_max):
        """Second difference of the last three pelvis positions, each axis within +-a_max."""
        base_p = np.asarray(base_p, dtype=float)
        a = (base_p - 2.0 * self.p[0] + self.p[1]) / (dt * dt) if self.n >= 2 else np.zeros(3)
        self.p = np.array([base_p, self.p[0]])
        self.n = min(self.n + 1, 2)
        return np.clip(a, -a_max, a_max)


def compensate(acc, a_world, roll, pitch, yaw):
    """acc - R_rpy(roll, pitch, yaw)^T a_world."""
    return np.asarray(acc, dtype=float) - R_rpy(roll, pitch, yaw).T @ np.asarray(a_world)
