"""rotation.c vs the NumPy reference (docs/controller.md §1, §2.11)."""
import math

import numpy as np
import pytest

from cblocks import CBlocks, assert_close, random_rotation, report_max_dev
from reference import rotation as ref

BLOCK = "rotation"


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


def test_rpy_round_trip_and_convention(lib):
    rng = np.random.default_rng(1)
    for _ in range(300):
        phi, theta, psi = rng.uniform(-3.1, 3.1), rng.uniform(-1.5, 1.5), rng.uniform(-3.1, 3.1)
        R_c = lib.rot_rpy(phi, theta, psi)
        R_r = ref.R_rpy(phi, theta, psi)
        assert_close(R_c, R_r, "rot_rpy", BLOCK)
        assert_close(lib.rot_to_rpy(R_r), ref.rpy(R_r), "rot_to_rpy", BLOCK)
        assert_close(ref.rpy(R_r), [phi, theta, psi], "reference rpy(R_rpy) round trip")
        assert_close(lib.rot_yaw(R_r), ref.yaw(R_r), "rot_yaw", BLOCK)
    # the convention itself: R_rpy = Rz Ry Rx, roll about x first in the moving frame
    assert_close(lib.rot_rpy(0.3, 0, 0), ref.Rx(0.3), "roll only", BLOCK)
    assert_close(lib.rot_rpy(0, 0.3, 0), ref.Ry(0.3), "pitch only", BLOCK)
    assert_close(lib.rot_rpy(0, 0, 0.3), ref.Rz(0.3), "yaw only", BLOCK)
    assert_close(lib.rot_rpy(0.1, 0.2, 0.3), ref.Rz(0.3) @ ref.Ry(0.2) @ ref.Rx(0.1), "order",
                 BLOCK)
    # column-major layout: rot_rpy(0, 0, a) has sin(a) at row 1, column 0
    assert lib.rot_rpy(0, 0, 0.3)[1, 0] == pytest.approx(math.sin(0.3), abs=1e-15)


def test_rpy_of_general_matrices(lib):
    """rpy and yaw are formulas on the entries: also on matrices that are not rotations."""
    rng = np.random.default_rng(2)
    for _ in range(100):
        M = rng.normal(size=(3, 3))
        assert_close(lib.rot_to_rpy(M), ref.rpy(M), "rot_to_rpy(general)", BLOCK)
        assert_close(lib.rot_yaw(M), ref.yaw(M), "rot_yaw(general)", BLOCK)


def test_products(lib):
    rng = np.random.default_rng(3)
    for _ in range(200):
        A, B = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
        x, y = rng.normal(size=3), rng.normal(size=3)
        assert_close(lib.rot_mul(A, B), A @ B, "rot_mul", BLOCK)
        assert_close(lib.rot_mul_tn(A, B), A.T @ B, "rot_mul_tn", BLOCK)
        assert_close(lib.rot_apply(A, x), A @ x, "rot_apply", BLOCK)
        assert_close(lib.rot_apply_t(A, x), A.T @ x, "rot_apply_t", BLOCK)
        assert_close(lib.vec_cross(x, y), ref.cross(x, y), "vec_cross", BLOCK)
        assert lib.rot_copy(A).tobytes() == A.tobytes()


def test_modify_rp(lib):
    rng = np.random.default_rng(4)
    for k in range(300):
        R = random_rotation(rng)
        dphi, dtheta = rng.uniform(-0.3, 0.3, 2)
        if k % 3 == 1:
            dphi = 0.0          # one angle zero: still a multiplication
        elif k % 3 == 2:
            dtheta = 0.0
        assert_close(lib.rot_modify_rp(R, dphi, dtheta), ref.modify_rp(R, dphi, dtheta),
                     "rot_modify_rp", BLOCK)
        assert_close(ref.modify_rp(R, dphi, dtheta), R @ ref.R_rpy(dphi, dtheta, 0.0),
                     "reference modify_rp")


@pytest.mark.parametrize("zero", [0.0, -0.0])
def test_modify_rp_zero_leaves_frame_bit_for_bit(lib, zero):
    """§2.11: a modification whose angles are exactly 0 is not a multiplication by identity."""
    rng = np.random.default_rng(5)
    for _ in range(50):
        # with a signed zero and a subnormal entry, which a product with I would not keep
        R = random_rotation(rng)
        R[0, 1] = -0.0
        R[2, 2] = 5e-324
        out = lib.rot_modify_rp(R, zero, zero)
        assert out.tobytes() == R.tobytes()
        assert ref.modify_rp(R, zero, zero).tobytes() == R.tobytes()


def test_clamp(lib):
    rng = np.random.default_rng(6)
    for _ in range(300):
        lo = rng.uniform(-2, 1)
        hi = lo + rng.uniform(0, 2) * (rng.random() < 0.9)    # lo == hi now and then
        x = rng.uniform(-4, 4)
        assert lib.clampd(x, lo, hi) == ref.clamp(x, lo, hi)
    assert lib.clampd(-3.0, -2.0, 2.0) == -2.0
    assert lib.clampd(3.0, -2.0, 2.0) == 2.0
    assert lib.clampd(1.5, -2.0, 2.0) == 1.5


def test_wrap(lib):
    rng = np.random.default_rng(7)
    for a in rng.uniform(-40, 40, 500):
        w = lib.wrap_angle(a)
        assert -math.pi < w <= math.pi
        assert_close(w, ref.wrap(a), "wrap_angle", BLOCK)
    for a in (0.0, 1.0, -1.0, 2 * math.pi, -2 * math.pi, 3.0, -3.0, 7.0, -7.0):
        assert_close(lib.wrap_angle(a), ref.wrap(a), f"wrap_angle({a})", BLOCK)
    # the half-open interval (-pi, pi]
    assert lib.wrap_angle(math.pi) == pytest.approx(math.pi, abs=1e-15)
    assert lib.wrap_angle(-math.pi) == pytest.approx(math.pi, abs=1e-15)
    assert ref.wrap(-math.pi) == math.pi and ref.wrap(math.pi) == math.pi
