"""IMU bias calibration while the robot stands at the start (docs/controller.md §2.0).

Over n unbroken standing ticks (both pattern contacts and both measured contacts; a tick not
standing after the window began starts it again) the gyro reads the pelvis rate plus its bias
and the accelerometer gravity and the pelvis acceleration in the pelvis frame plus its bias; the
pelvis attitude and motion come from the leg kinematics (soles flat on level ground):
    gyro_bias = mean(gyro) - (rp_last - rp_first) / ((n - 1) dt)      (roll, pitch; yaw 0)
    acc_bias  = mean(acc - g R_B^T e_z) - R_B,last^T (v_last - v_first) / ((n - 1 - m) dt)
with v = -d(soles)/dt differenced over m = min(SPAN, (n - 1) // 2) samples at each end of the
window (soles: the soles' midpoint minus the pelvis, world axes). A bias with any axis beyond
its bound (max_gyro, max_acc) is not believed: it stays 0 (acc_rejected for the
accelerometer). Until done, the sensors pass unchanged.
"""
import math

import numpy as np

from .rotation import R_rpy


SPAN = 8      # imu_calibration.h IMU_CALIBRATION_SPAN


class ImuCalibration:
    def __init__(self):
        self.reset()

    def reset(self):
        self.gyro_sum = np.zeros(3)
        self.acc_sum = np.zeros(3)
        self.gravity_sum = np.zeros(3)
        self.samples = 0
        self.done = False
        self.acc_rejected = False
        self.gyro_bias = np.zeros(3)
        self.acc_bias = np.zeros(3)
        self.rp = []          # the window's kinematic roll, pitch per sample
        self.soles = []       # the window's soles-from-pelvis vectors per sample

    def window_motion(self, dt):
        """(mean rate, mean acceleration) of the kinematic pelvis over the window, body frame."""
        n = self.samples
        m = min(SPAN, (n - 1) // 2)
        rate, accel = np.zeros(3), np.zeros(3)
        if m < 1:
            return rate, accel
        rate[:2] = (self.rp[-1] - self.rp[0]) / ((n - 1) * dt)
        v_first = -(self.soles[m] - self.soles[0]) / (m * dt)
        v_last = -(self.soles[n - 1] - self.soles[n - 1 - m]) / (m * dt)
        a_world = (v_last - v_first) / ((n - 1 - m) * dt)
        return rate, R_rpy(self.rp[-1][0], self.rp[-1][1], 0.0).T @ a_world

    def add(self, gyro, acc, gravity_body, rp, soles, dt, standing, n_samples, max_gyro,
            max_acc):
        if self.done:
            return
        if not standing:
            if self.samples > 0:
                self.reset()
            return
        self.gyro_sum += np.asarray(gyro, dtype=float)
        self.acc_sum += np.asarray(acc, dtype=float)
        self.gravity_sum += np.asarray(gravity_body, dtype=float)
        self.rp.append(np.array(rp[:2], dtype=float))
        self.soles.append(np.array(soles, dtype=float))
        self.samples += 1
        if self.samples >= n_samples:
            rate, accel = self.window_motion(dt)
            gb = self.gyro_sum / self.samples - rate
            ab = (self.acc_sum - self.gravity_sum) / self.samples - accel
            gyro_ok = bool(np.all(np.abs(gb) <= max_gyro))
            acc_ok = bool(np.all(np.abs(ab) <= max_acc))
            self.gyro_bias = gb if gyro_ok else np.zeros(3)
            self.acc_bias = ab if acc_ok else np.zeros(3)
            self.acc_rejected = not acc_ok
            self.done = True

    def apply(self, gyro, acc):
        return (np.asarray(gyro, dtype=float) - self.gyro_bias,
                np.asarray(acc, dtype=float) - self.acc_bias)


def pelvis_attitude_from_soles(sole_R_B):
    """Pelvis roll and pitch for which the mean z axis of the two soles (their rotations in the
    pelvis frame) is vertical: R_rpy(roll, pitch, 0) z = |z| e_z."""
    z = 0.5 * (np.asarray(sole_R_B[0])[:, 2] + np.asarray(sole_R_B[1])[:, 2])
    z = z / np.linalg.norm(z)
    # R_rpy(phi, theta, 0)^T e_z = (-sin theta, sin phi cos theta, cos phi cos theta)
    return np.array([math.atan2(z[1], z[2]), math.atan2(-z[0], math.hypot(z[1], z[2]))])


def soles_from_pelvis(rp, sole_p_B):
    """The soles' midpoint seen from the pelvis in world axes (yaw-free): R_rpy(rp, 0) times its
    pelvis-frame value (sole_p_B: the two sole origins in the pelvis frame)."""
    m = 0.5 * (np.asarray(sole_p_B[0], float) + np.asarray(sole_p_B[1], float))
    return R_rpy(rp[0], rp[1], 0.0) @ m


def gravity_in_pelvis(rp, g):
    """g R_B^T e_z for the pelvis attitude R_B = R_rpy(roll, pitch, 0)."""
    return R_rpy(rp[0], rp[1], 0.0).T @ np.array([0.0, 0.0, g])
