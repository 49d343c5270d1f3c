"""imu_calibration.c vs the reference (docs/controller.md §2.0): the biases measured standing
against the kinematic attitude and motion, their bounds, the sensors corrected; and the pelvis
attitude of level soles."""
import numpy as np
import pytest

from cblocks import CBlocks, arr, assert_close, random_rotation, report_max_dev
from reference.imu_calibration import (ImuCalibration, gravity_in_pelvis,
                                       pelvis_attitude_from_soles)
from reference.rotation import R_rpy

BLOCK = "imu_calibration"
G = 9.81


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


def state(s):
    return dict(samples=s.samples, done=bool(s.done), acc_rejected=bool(s.acc_rejected),
                gyro_bias=arr(s.gyro_bias), acc_bias=arr(s.acc_bias))


def compare(s, r, what):
    c = state(s)
    assert c["samples"] == r.samples and c["done"] == r.done, what
    assert c["acc_rejected"] == r.acc_rejected, what
    assert_close(c["gyro_bias"], r.gyro_bias, what, BLOCK)
    assert_close(c["acc_bias"], r.acc_bias, what, BLOCK)
    assert_close(arr(s.gyro_sum), r.gyro_sum, what, BLOCK)
    assert_close(arr(s.acc_sum), r.acc_sum, what, BLOCK)


def test_reset(lib):
    c = state(lib.imu_calibration())
    assert c["samples"] == 0 and not c["done"] and not c["acc_rejected"]
    assert not c["gyro_bias"].any() and not c["acc_bias"].any()


DT = 0.005
STILL_RP, STILL_SOLES = np.zeros(2), np.array([0.0, 0.0, -0.7])


@pytest.mark.parametrize("seed", [100, 101, 102, 103, 104, 105])
def test_random_calibrations(lib, seed):
    """C against the reference tick by tick: biases within and beyond their bounds (the seeds
    choose), a moving kinematic pelvis, windows broken by ticks not standing (restarts), the
    corrected sensors before and after."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 150))
    max_gyro, max_acc = rng.uniform(0.005, 0.05), rng.uniform(0.05, 0.3)
    gyro_bias = rng.normal(0, max_gyro, 3)
    acc_bias = rng.normal(0, max_acc, 3)
    rp0, rate = rng.uniform(-0.1, 0.1, 2), rng.normal(0, 0.02, 2)
    soles0, vel = STILL_SOLES + rng.normal(0, 0.01, 3), rng.normal(0, 0.02, 3)
    s, r = lib.imu_calibration(), ImuCalibration()
    k = 0
    while not r.done or k < n + 20:
        standing = rng.random() < 0.98
        rp = rp0 + rate * k * DT + rng.normal(0, 1e-4, 2)
        soles = soles0 - vel * k * DT + rng.normal(0, 1e-5, 3)
        g_b = gravity_in_pelvis(rp, G)
        gyro = gyro_bias + rng.normal(0, 0.01, 3)
        acc = g_b + acc_bias + rng.normal(0, 0.05, 3)
        args = (gyro, acc, g_b, rp, soles, DT, standing, n, max_gyro, max_acc)
        lib.imu_calibration_add(s, *args)
        r.add(*args)
        compare(s, r, f"tick {k}")
        go, ao = lib.imu_calibration_apply(s, gyro, acc)
        gr, ar = r.apply(gyro, acc)
        assert_close(go, gr, f"tick {k} gyro", BLOCK)
        assert_close(ao, ar, f"tick {k} acc", BLOCK)
        k += 1
    assert r.samples == n


@pytest.mark.parametrize("n", [100, 41, 5])
def test_a_moving_pelvis_does_not_bias_the_calibration(lib, n):
    """Property: a pelvis turning at a constant rate and accelerating uniformly on its standing
    legs (what the pattern's preview makes it do at the start) leaves the biases
    found equal to the sensors' biases. The ends' velocities are differences of a quadratic
    path, exact at their spans' midpoints, so the mean acceleration is exact; what remains is
    the rotation of the pelvis over the window, which turns the mean acceleration's axes by at
    most rate x window: |a| x 0.013 rad/s x 0.5 s = 4e-4 m/s^2 here. Without the motion terms
    the biases would be off by the rate (0.013 rad/s) and the acceleration (0.05 m/s^2)."""
    b_gyro, b_acc = np.array([0.003, -0.004, 0.002]), np.array([0.1, -0.1, 0.1])
    rate = np.array([-0.0056, 0.0126])           # rad/s, roll and pitch (measured at the start)
    v0, a = np.array([0.0, 0.0, 0.0]), np.array([0.029, 0.053, 0.014])   # m/s, m/s^2, world
    s = lib.imu_calibration()
    for k in range(n):
        t = k * DT
        rp = rate * t
        R = R_rpy(rp[0], rp[1], 0.0)
        p = v0 * t + 0.5 * a * t * t             # the pelvis, world; the soles stand still
        soles = STILL_SOLES - p
        gyro = np.array([rate[0], rate[1], 0.0]) + b_gyro
        acc = R.T @ (a + np.array([0.0, 0.0, G])) + b_acc
        lib.imu_calibration_add(s, gyro, acc, gravity_in_pelvis(rp, G), rp, soles, DT, 1, n,
                                0.02, 0.15)
    c = state(s)
    assert c["done"] and not c["acc_rejected"]
    window = (n - 1) * DT
    assert_close(c["gyro_bias"], b_gyro, "gyro", tol=1e-12)
    assert_close(c["acc_bias"], b_acc, "acc", tol=float(np.linalg.norm(a)) * 0.0138 * window
                 + 1e-12)


def test_bias_beyond_its_bound_is_rejected(lib):
    """Property: a bias with one axis just beyond its bound is not used (0), the other sensor's
    is; acc_rejected flags only the accelerometer."""
    for gyro_over, acc_over in ((False, False), (True, False), (False, True), (True, True)):
        s = lib.imu_calibration()
        gb = np.array([0.001, -0.002, 0.0199 if not gyro_over else 0.0201])
        ab = np.array([-0.1499 if not acc_over else -0.1501, 0.01, 0.02])
        rp = np.array([0.02, -0.01])
        g_b = gravity_in_pelvis(rp, G)
        for _ in range(10):
            lib.imu_calibration_add(s, gb, g_b + ab, g_b, rp, STILL_SOLES, DT, 1, 10, 0.02, 0.15)
        c = state(s)
        assert c["done"] and c["acc_rejected"] == acc_over
        assert_close(c["gyro_bias"], np.zeros(3) if gyro_over else gb, "gyro", tol=1e-15)
        assert_close(c["acc_bias"], np.zeros(3) if acc_over else ab, "acc", tol=1e-14)
        assert np.all(np.abs(c["gyro_bias"]) <= 0.02) and np.all(np.abs(c["acc_bias"]) <= 0.15)


def test_not_standing_restarts_and_done_ignores_samples(lib):
    """Ticks not standing before the window are skipped; one inside it starts the window again
    (the means need an unbroken window); once done, samples change nothing."""
    def add(s, gyro, acc, standing, n):
        lib.imu_calibration_add(s, gyro, acc, [0, 0, G], STILL_RP, STILL_SOLES, DT, standing,
                                n, 10, 10)
    s = lib.imu_calibration()
    for _ in range(5):
        add(s, [1, 1, 1], [1, 1, 1], 0, 3)
    assert s.samples == 0 and not s.done
    add(s, [5, 5, 5], [5, 5, 5], 1, 3)
    add(s, [5, 5, 5], [5, 5, 5], 0, 3)           # broken: the 5s are forgotten
    assert s.samples == 0 and not s.done
    for _ in range(3):
        add(s, [0.01, 0, 0], [0, 0, G], 1, 3)
    before = state(s)
    add(s, [5, 5, 5], [5, 5, 5], 1, 3)
    add(s, [5, 5, 5], [5, 5, 5], 0, 3)
    after = state(s)
    assert before["done"] and after["samples"] == 3
    assert_close(before["gyro_bias"], [0.01, 0, 0], "gyro", tol=1e-15)
    assert np.array_equal(before["gyro_bias"], after["gyro_bias"])
    # n_samples <= 1: one sample is enough
    s = lib.imu_calibration()
    add(s, [0.01, 0, 0], [0, 0, G], 1, 0)
    assert s.done and s.samples == 1


@pytest.mark.parametrize("seed", [106, 107])
def test_pelvis_attitude_from_soles(lib, seed):
    """C vs reference, and the property: the mean sole z axis turned by R_rpy(roll, pitch, 0)
    is vertical; soles level in the pelvis frame give 0."""
    rng = np.random.default_rng(seed)
    for k in range(300):
        B = R_rpy(*rng.uniform(-0.3, 0.3, 2), 0.0)
        # two soles level in the world (any yaw) up to a small spread, seen from the pelvis
        soles = [B.T @ R_rpy(*rng.normal(0, 0.01, 2), rng.uniform(-np.pi, np.pi))
                 for _ in range(2)]
        rp_c = lib.pelvis_attitude_from_soles(soles)
        rp_r = pelvis_attitude_from_soles(soles)
        assert_close(rp_c, rp_r, f"case {k}", BLOCK)
        z = 0.5 * (soles[0][:, 2] + soles[1][:, 2])
        w = R_rpy(rp_c[0], rp_c[1], 0.0) @ (z / np.linalg.norm(z))
        assert abs(w[0]) < 1e-14 and abs(w[1]) < 1e-14
    level = [R_rpy(0, 0, 0.3), R_rpy(0, 0, -0.2)]
    assert np.all(np.abs(lib.pelvis_attitude_from_soles(level)) < 1e-16)
    # a pelvis rolled by 0.1 sees its level soles rolled by -0.1: the attitude is 0.1
    B = R_rpy(0.1, 0.0, 0.0)
    assert_close(lib.pelvis_attitude_from_soles([B.T, B.T]), [0.1, 0.0], "roll", tol=1e-15)


def test_gravity_in_pelvis_is_what_a_still_accelerometer_reads():
    """The reference's g R_B^T e_z against the attitude estimator's accelerometer tilt: the
    tilt of the gravity it predicts is the attitude itself."""
    from reference.attitude_estimator import accelerometer_tilt
    for rp in ((0.0, 0.0), (0.1, -0.2), (-0.3, 0.25)):
        assert np.allclose(accelerometer_tilt(gravity_in_pelvis(rp, G)), rp, atol=1e-15)
