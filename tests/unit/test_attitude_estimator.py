"""attitude_estimator.c vs the reference Kalman filter (docs/controller.md §2.1)."""
import math

import numpy as np
import pytest

from cblocks import CBlocks, assert_close, report_max_dev
from reference.attitude_estimator import AttitudeEstimator, accelerometer_tilt
from reference.rotation import R_rpy

BLOCK = "attitude_estimator"


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


def c_state(s):
    """angle, bias, P[axis] as 2x2 (the struct stores P row-major: P00, P01, P10, P11)."""
    P = np.array([list(s.P[a]) for a in range(2)]).reshape(2, 2, 2)
    return np.array(s.angle[:]), np.array(s.bias[:]), P


def compare(s, r, what):
    angle, bias, P = c_state(s)
    assert_close(angle, r.angle, f"{what}: angle", BLOCK)
    assert_close(bias, r.bias, f"{what}: bias", BLOCK)
    assert_close(P, r.P, f"{what}: P (row-major P00 P01 P10 P11)", BLOCK)
    assert bool(s.initialized) == r.initialized


def specific_force(phi, theta, g=9.81):
    """Accelerometer of a body at rest with roll phi and pitch theta: R^T (0, 0, g)."""
    return R_rpy(phi, theta, 0.3).T @ np.array([0.0, 0.0, g])


def test_reset_and_first_update_initialises_from_accelerometer(lib):
    s = lib.attitude_estimator()
    assert s.initialized == 0
    assert list(s.angle) == [0, 0] and list(s.bias) == [0, 0]
    acc = specific_force(0.2, -0.1) + [0.3, -0.2, 0.1]
    lib.attitude_estimator_update(s, [0.5, -0.3, 0.2], acc, 0.005, 1e-4, 1e-7, 0.1)
    r = AttitudeEstimator()
    r.update([0.5, -0.3, 0.2], acc, 0.005, 1e-4, 1e-7, 0.1)
    compare(s, r, "tick 0")
    # nothing but the tilt: the gyro is ignored, P = 0 (the first tilt taken as known)
    assert_close(r.angle, accelerometer_tilt(acc), "reference tick 0")
    assert r.P.tolist() == np.zeros((2, 2, 2)).tolist()
    # a reset starts over
    lib.raw.attitude_estimator_reset(s)
    assert s.initialized == 0
    lib.attitude_estimator_update(s, [0, 0, 0], specific_force(-0.3, 0.4), 0.005, 1e-4, 1e-7, 0.1)
    r.reset()
    r.update([0, 0, 0], specific_force(-0.3, 0.4), 0.005, 1e-4, 1e-7, 0.1)
    compare(s, r, "after reset")


@pytest.mark.parametrize("seed", [11, 12, 13])
def test_random_sequences(lib, seed):
    rng = np.random.default_rng(seed)
    dt = rng.choice([0.001, 0.005, 0.02])
    q_angle, q_bias, r_acc = 10 ** rng.uniform(-6, -1), 10 ** rng.uniform(-9, -3), \
        10 ** rng.uniform(-3, 0)
    s, r = lib.attitude_estimator(), AttitudeEstimator()
    t = 0.0
    for k in range(300):
        # a tilting body (large angles, so that tan(theta) and the cross terms matter) with a
        # biased, noisy gyro and a noisy accelerometer
        phi, theta = 0.6 * math.sin(1.3 * t), 0.5 * math.sin(0.7 * t + 1.0)
        gyro = rng.normal(0, 0.5, 3) + [0.02, -0.01, 0.03]
        acc = specific_force(phi, theta) + rng.normal(0, 0.3, 3)
        lib.attitude_estimator_update(s, gyro, acc, dt, q_angle, q_bias, r_acc)
        r.update(gyro, acc, dt, q_angle, q_bias, r_acc)
        compare(s, r, f"seed {seed} tick {k}")
        t += dt


def test_reference_converges_and_estimates_the_bias():
    """Physical sanity of the reference: at rest with a constant gyro bias, the angle settles on
    the tilt and the bias estimate on the gyro bias."""
    r = AttitudeEstimator()
    phi, theta, bias = 0.1, -0.05, np.array([0.01, -0.02, 0.0])
    for _ in range(40000):
        r.update(bias, specific_force(phi, theta), 0.005, 1e-4, 1e-5, 0.1)
    assert_close(r.angle, [phi, theta], "settled angle", tol=1e-4)
    # Euler rates of the biased gyro at the settled attitude are the rate biases
    rate_bias = [bias[0] + math.sin(phi) * math.tan(theta) * bias[1],
                 math.cos(phi) * bias[1]]
    assert_close(r.bias, rate_bias, "settled bias", tol=1e-4)
