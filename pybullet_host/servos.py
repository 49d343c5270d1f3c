"""The joint position servos of the plant (figures and their meaning: `plant_description.Servos`).

Each 5 ms reference is interpolated linearly at the physics rate, as a real servo layer does
(holding each target for 5 ticks gives about 12 mm of ZMP jitter: MEASURED_FACTS), with the
slope fed forward as the target velocity: a ramp is then followed without lag (without, the
lag is v dt (1/kp - 1), 5.4 mrad at 0.6 rad/s).
"""
from __future__ import annotations

import numpy as np
import pybullet as p

from .plant_description import Servos


class PositionServos:
    """PyBullet POSITION_CONTROL motors on the servoed joints (`index`: their PyBullet joint
    indices, `positions`: their places among the model's `n_joints` joints), torque limits
    `effort` (N.m, of those). References are of all n_joints (a locked joint's, which no motor
    follows, is kept as given)."""

    def __init__(self, cid: int, robot: int, index, positions, effort, servos: Servos,
                 physics_dt: float, n_joints: int):
        self.cid, self.robot = cid, robot
        self.index = list(index)
        self.positions = np.asarray(positions, dtype=int)
        if len(self.positions) != len(self.index) or len(effort) != len(self.index):
            raise ValueError("servos: one PyBullet index, model position and effort per motor")
        n = len(self.index)
        self.forces = [float(e) for e in effort]
        self.kp = [float(servos.position_gain)] * n
        self.kd = [float(servos.velocity_gain)] * n
        self.velocity_feedforward = servos.velocity_feedforward
        self.physics_dt = physics_dt
        self._zero = [0.0] * n
        self.q_ref = np.zeros(n_joints)

    def _command(self, target, velocity) -> None:
        """target: all n_joints; velocity: the motors' (a list)."""
        p.setJointMotorControlArray(self.robot, self.index, p.POSITION_CONTROL,
                                    targetPositions=target[self.positions].tolist(),
                                    targetVelocities=velocity, forces=self.forces,
                                    positionGains=self.kp, velocityGains=self.kd,
                                    physicsClientId=self.cid)

    def hold(self, q: np.ndarray) -> None:
        """Hold `q` from now on (placement: no interpolation, no feed-forward)."""
        self.q_ref = np.asarray(q, float).copy()
        self._command(self.q_ref, self._zero)

    def interpolate(self, q_cmd: np.ndarray, n: int):
        """Set the motors for each of the next `n` physics steps along the line from the
        current reference to `q_cmd` (yields before each step); `q_cmd` is the reference
        afterwards."""
        dq = (q_cmd - self.q_ref) / n
        vel = ((dq[self.positions] / self.physics_dt).tolist() if self.velocity_feedforward
               else self._zero)
        q0 = self.q_ref
        # PyBullet's motor sets the tick's joint velocity to kp (target - q) / dt + v_target.
        # With the slope fed forward, the target is the reference at the start of the tick:
        # the joint then ends each tick on the reference (a target at the end of the tick
        # would lead by one tick; without feed-forward it lags by v dt (1 / kp - 1)).
        ff = 0 if self.velocity_feedforward else 1
        for i in range(1, n + 1):
            k = i - 1 + ff
            target = q_cmd if k == n else q0 + dq * k
            self._command(target, vel)
            yield
        self.q_ref = np.asarray(q_cmd, float).copy()
