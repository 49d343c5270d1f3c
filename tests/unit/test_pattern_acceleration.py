"""pattern_acceleration.c (docs/controller.md §2.1a) against the reference and closed forms."""
import numpy as np
import pytest

from cblocks import CBlocks, assert_close, report_max_dev
from reference.attitude_estimator import accelerometer_tilt
from reference.pattern_acceleration import PatternAcceleration, compensate
from reference.rotation import R_rpy

BLOCK = "pattern_acceleration"
G = 9.81


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


def test_second_difference_of_a_parabola_is_its_acceleration(lib):
    """p(t) = p0 + v t + a t^2 / 2 sampled every dt: the second difference is a exactly (to
    rounding of p / dt^2, about 1e-16 m / 2.5e-5 s^2 = 4e-12 m/s^2), from the third tick on."""
    dt, a = 0.005, np.array([0.4, -0.3, 0.05])
    p0, v0 = np.array([1.0, -0.2, 0.75]), np.array([0.2, 0.1, 0.0])
    s, r = lib.pattern_acceleration(), PatternAcceleration()
    for k in range(6):
        t = k * dt
        p = p0 + v0 * t + 0.5 * a * t * t
        c = lib.pattern_acceleration_update(s, p, dt, G)
        assert_close(c, r.update(p, dt, G), f"tick {k}", BLOCK)
        if k < 2:
            assert c.tolist() == [0.0, 0.0, 0.0]
        else:
            np.testing.assert_allclose(c, a, atol=1e-9)


def test_a_jump_in_the_pattern_is_limited(lib):
    """A 1 cm jump of the pelvis reference reads 400 m/s^2 by the second difference: limited to
    +-a_max per axis, so one bad sample cannot tilt the estimate."""
    s, r = lib.pattern_acceleration(), PatternAcceleration()
    for k, p in enumerate([[0, 0, 0.7]] * 3 + [[0.01, -0.01, 0.7]]):
        c = lib.pattern_acceleration_update(s, p, 0.005, G)
        assert_close(c, r.update(p, 0.005, G), f"tick {k}", BLOCK)
    assert c.tolist() == [G, -G, 0.0]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_compensation_recovers_the_tilt_of_an_accelerating_pelvis(lib, seed):
    """An accelerometer on a pelvis tilted (roll, pitch, yaw) and accelerating by a reads
    R^T (a + g e_z); less R^T a it reads the pelvis at rest, whose tilt is (roll, pitch)."""
    rng = np.random.default_rng(seed)
    roll, pitch, yaw = rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-3, 3)
    a = rng.uniform(-2.0, 2.0, 3)
    acc = R_rpy(roll, pitch, yaw).T @ (a + [0.0, 0.0, G])
    c = lib.pattern_acceleration_compensate(acc, a, roll, pitch, yaw)
    assert_close(c, compensate(acc, a, roll, pitch, yaw), f"seed {seed}", BLOCK)
    np.testing.assert_allclose(accelerometer_tilt(c), [roll, pitch], atol=1e-12)
    # uncompensated, the same acceleration reads as a tilt error of about |a_h| / g
    assert np.max(np.abs(np.subtract(accelerometer_tilt(acc), [roll, pitch]))) > 1e-3
