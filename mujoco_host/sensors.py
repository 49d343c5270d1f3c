"""The robot's sensors in MuJoCo, in the conventions of `pybullet_host.sensors.SensorReading`
(the imperfections are the same `SensorModel`/`FaultySensors`, applied by the plant).

F/T: MuJoCo's force and torque sensors at a site read the body's `cfrc_int`, the wrench the
parent body exerts on the site body's subtree, at the site and in its axes (MuJoCo
documentation, sensor/force and sensor/torque). The site body is `*_SOLE_LINK`, the F/T sensor
frame above the bush, so its subtree is what hangs below the sensor (the bush and the sole
plate), and the sensor convention (the wrench the ground exerts on the foot, less the weight
and inertia of what hangs below the sensor, in the sole frame) is minus MuJoCo's reading, as
it is minus PyBullet's joint reaction. The values are those of the last step's solve, as
PyBullet's joint reaction after stepSimulation.

IMU: from the free joint's state (the BODY frame is the free joint's frame: position and
quaternion in qpos, linear velocity of the origin in the world frame and angular velocity in
the body frame in qvel), which is the state at the end of the step, in double precision; the
accelerometer and gyro average over the period exactly as the PyBullet plant does.
"""
from __future__ import annotations

import mujoco
import numpy as np


def quat_wxyz_to_matrix(q) -> np.ndarray:
    w, x, y, z = (float(v) for v in q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def base_state(data):
    """(p, R, v of the origin, omega) of the BODY frame, world."""
    qp, qv = data.qpos, data.qvel
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, qp[3:7])
    R = R.reshape(3, 3)
    return qp[0:3].copy(), R, qv[0:3].copy(), R @ qv[3:6]


class ForceTorque:
    """The two ankle F/T sensors: `adr` per side, the sensordata address of its force sensor
    (its torque sensor follows)."""

    def __init__(self, data, adr: dict):
        self.data = data
        self.adr = dict(adr)
        self._R, self._L = self.adr["R"], self.adr["L"]

    def read(self) -> dict:
        """{side: the sensor-convention wrench (6,)}."""
        s = self.data.sensordata
        return {side: -np.array(s[a:a + 6]) for side, a in self.adr.items()}

    def read_into(self, out: np.ndarray, at_R: int, at_L: int) -> None:
        """`read()`'s wrenches written into out[at_R:at_R + 6] and out[at_L:at_L + 6] (the
        plant's sensor vector)."""
        s = self.data.sensordata
        np.negative(s[self._R:self._R + 6], out=out[at_R:at_R + 6])
        np.negative(s[self._L:self._L + 6], out=out[at_L:at_L + 6])
