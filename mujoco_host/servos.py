"""The joint position servos in MuJoCo, as the PyBullet plant's servos behave
(figures and meaning: `plant_description.Servos`; interpolation: `pybullet_host.servos`).

PyBullet's POSITION_CONTROL motor is a velocity-level constraint: each physics step it asks the
joint to end the step at the velocity (btMultiBodyJointMotor::createConstraintRows)
    v* = position_gain (q_target - q) / dt + v + velocity_gain (v_target - v),
with at most the joint's effort. MuJoCo has no velocity constraint on a joint, so each servo is
a velocity actuator, tau = kv (v* - v), with v* set every physics step, and the `discrete`
integrator takes its -kv velocity derivative implicitly, in the constraint solve (contact.py): the joint ends the step
at (M v + dt (f + kv v*)) / (M + dt kv), which is v* to within M / (dt kv). With
kv = 2e4 N.m.s/rad (`model.SERVO_KV`), dt kv = 20 kg m^2 against joint-space inertias of at
most about 1 kg m^2 (an upper body on the chest joint): within 5 % of PyBullet's motor at any
load below the torque limit, and the linear analysis of the discrete loop (M, dt kv > 0) is
stable for any inertia. The references are interpolated at the physics rate with the slope fed
forward, exactly as in `pybullet_host.servos.PositionServos.interpolate`.

Torque limit. The actuators are not force-clamped: a clamp makes the applied force differ from
the linearisation the implicit solve uses (-kv), and the solve then injects energy (measured:
the chest's 200 N.m clamp, reached by a 1e-4 rad command step at this kv, made the standing
robot jump off the ground within 5 ms). The limit is enforced on the step instead, in two parts:
- a first guess, a band on the velocity target: for a joint of joint-space inertia M (the
  diagonal of the mass matrix, at most the joint's effective inertia) free to move, the force
  kv (v* - v_end) stays within the effort E when |v* - v| <= E / kv + E dt / M (one step of
  the implicit update, the link's other forces neglected); the band is taken `BAND_FACTOR`
  times wider, since the effective inertia is often smaller (a floating robot: measured, the
  exact band let the saturated chest use only 64 % of its effort);
- the check: after each physics step the plant reads the force the step applied (`force()`)
  and, where it exceeds the effort by more than `LIMIT_TOLERANCE`, repeats the step from the
  saved state with those joints' targets corrected (`saturate()`: first the target that gives
  the effort at the velocity the joint reached, exact for a blocked joint, at its range limit
  or in a closed chain, then secant steps on the force-target relation for joints that move),
  up to `LIMIT_ITERATIONS` times.
Measured: a 0.3 rad step of the chest's reference, standing, stays within 2 % of each
servo's effort (without the check: 3x) and moves the chest as PyBullet's torque-limited motor
does (tests/mujoco_plant). In the 4-step walk neither part engages (no target clipped, no step
repeated; the largest servo torque is 31 % of the effort, the knees), so walking pays only
the state save of each step.
The force applied over a step is kv (v* - v_end), the implicit update's (mjData.actuator_force
is the force at the step's start): `force()` gives it.
"""
from __future__ import annotations

import numpy as np

from pybullet_host.plant_description import Servos


LIMIT_TOLERANCE = 0.02     # of the effort
BAND_FACTOR = 2.0
LIMIT_ITERATIONS = 8


class VelocityServos:
    """The 42 servos: `qadr`, `dadr` the joints' qpos and qvel addresses (model order),
    `ctrl` the data's actuator controls (one velocity actuator per joint, same order)."""

    def __init__(self, data, qadr, dadr, servos: Servos, physics_dt: float, kv=None,
                 effort=None, madr=None):
        self.data = data
        self.kv = np.asarray(kv, float) if kv is not None else None
        self.effort = np.asarray(effort, float) if effort is not None else None
        self.madr = np.asarray(madr, int) if madr is not None else None
        self.qadr = np.asarray(qadr, int)
        self.dadr = np.asarray(dadr, int)
        n = len(self.qadr)
        self.kp = float(servos.position_gain)
        self.kd = float(servos.velocity_gain)
        self.velocity_feedforward = servos.velocity_feedforward
        self.physics_dt = physics_dt
        self.q_ref = np.zeros(n)
        self._target = np.zeros(n)
        self._vel = np.zeros(n)
        if self.effort is not None:
            # The constant parts of the band and of the limit check, computed once (the same
            # operations, in the same order, as the per-step expressions they replace).
            self._effort_kv = self.effort / self.kv
            self._effort_dt = self.effort * self.physics_dt
            self._limit = (1.0 + LIMIT_TOLERANCE) * self.effort

    def command(self) -> None:
        """Set the actuators' velocity targets for the coming physics step."""
        d = self.data
        q = d.qpos[self.qadr]
        v = d.qvel[self.dadr]
        dv = self.kp * (self._target - q) / self.physics_dt + self.kd * (self._vel - v)
        if self.effort is not None:
            # BAND_FACTOR (effort / kv + effort dt / M), dv clipped to +-band
            band = BAND_FACTOR * (self._effort_kv + self._effort_dt / d.M[self.madr])
            np.minimum(np.maximum(dv, -band, out=dv), band, out=dv)
        np.add(v, dv, out=d.ctrl)

    def force(self) -> np.ndarray:
        """N.m, the servo torques the last step applied (its end velocity in kv (v* - v))."""
        return self.kv * (self.data.ctrl - self.data.qvel[self.dadr])

    def over_limit(self) -> np.ndarray | None:
        """The joints whose last step applied more than their effort (None: none did)."""
        if self.effort is None:
            return None
        over = np.abs(self.force()) > self._limit
        return over if over.any() else None

    def saturate(self, over: np.ndarray, history: dict) -> np.ndarray:
        """The targets for a repeated step: those of the step just made, corrected for the
        joints `over` from that step (targets, end velocities, forces) and from `history`,
        this step's earlier tries per joint (target, force), which it updates."""
        d = self.data
        ctrl, v_end, f = d.ctrl.copy(), d.qvel[self.dadr], self.force()
        out = ctrl.copy()
        for j in np.flatnonzero(over):
            goal = np.sign(f[j]) * self.effort[j]
            c, fj = float(ctrl[j]), float(f[j])
            prev = history.get(j)
            if prev is not None and abs(fj - prev[1]) > 1e-9 * self.effort[j] and c != prev[0]:
                new = c + (goal - fj) * (c - prev[0]) / (fj - prev[1])      # secant
            else:
                new = float(v_end[j]) + goal / self.kv[j]                     # blocked joint
            history[j] = (c, fj)
            out[j] = new
        return out

    def hold(self, q: np.ndarray) -> None:
        """Hold `q` from now on (placement: no interpolation, no feed-forward)."""
        self.q_ref = np.asarray(q, float).copy()
        self._target = self.q_ref.copy()
        self._vel = np.zeros_like(self.q_ref)

    def plan(self, q_cmd: np.ndarray, n: int) -> tuple:
        """The line of the next `n` physics steps, from the current reference to `q_cmd`:
        (q0, dq, ff), the target of step i (1..n) being q_cmd when k = i - 1 + ff equals n,
        else q0 + dq k; sets the fed-forward velocity. The target is the reference at the
        start of the tick when the slope is fed forward (see pybullet_host.servos)."""
        dq = (q_cmd - self.q_ref) / n
        self._vel = dq / self.physics_dt if self.velocity_feedforward else np.zeros_like(dq)
        return self.q_ref, dq, 0 if self.velocity_feedforward else 1

    def finish(self, q_cmd: np.ndarray, last_target: np.ndarray) -> None:
        """After the period's steps: `q_cmd` is the reference, `last_target` the target the
        last step held."""
        self._target = last_target
        self.q_ref = np.asarray(q_cmd, float).copy()

    def interpolate(self, q_cmd: np.ndarray, n: int):
        """Targets for each of the next `n` physics steps along the line of `plan` (yields
        before each step; the caller calls `command()`); `q_cmd` is the reference
        afterwards."""
        q0, dq, ff = self.plan(q_cmd, n)
        for i in range(1, n + 1):
            k = i - 1 + ff
            self._target = q_cmd if k == n else q0 + dq * k
            yield
        self.finish(q_cmd, self._target)
