"""foot_force_difference.c vs the reference (docs/controller.md §2.9, eq. 18-21)."""
import numpy as np
import pytest

from cblocks import CBlocks, assert_close, random_rotation, report_max_dev
from reference.foot_force_difference import FootForceDifference

BLOCK = "foot_force_difference"


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


def test_random_sequence(lib):
    rng = np.random.default_rng(80)
    s, r = lib.foot_force_difference(), FootForceDifference()
    assert s.z_ctrl == 0.0
    n_active = n_sat = 0
    for k in range(600):
        active = rng.random() < 0.7
        n_active += active
        alpha = rng.uniform(0, 1)
        fz_ref = [alpha * 420.0, (1 - alpha) * 420.0]
        fz = rng.uniform(0, 420, 2) + ([300.0, 0.0] if 400 < k < 500 else 0.0)
        D, T, limit = [10000.0, 500.0][k // 300], 0.5, 0.04
        lib.foot_force_difference_update(s, fz_ref, fz, active, D, T, 0.005, limit)
        r.update(fz_ref, fz, active, D, T, 0.005, limit)
        assert_close(s.z_ctrl, r.z_ctrl, f"tick {k}", BLOCK)
        n_sat += abs(r.z_ctrl) == limit
        w = rng.uniform(0.05, 0.2)
        R_B = random_rotation(rng)
        phi_c, R_c = lib.foot_force_difference_pelvis(s, w, R_B)
        phi_r, R_r = r.pelvis(w, R_B)
        assert_close(phi_c, phi_r, f"tick {k}: phi_ctrl", BLOCK)
        assert_close(R_c, R_r, f"tick {k}: R_B*", BLOCK)
        sole_p = rng.uniform(-1, 1, (2, 3))
        assert_close(lib.foot_force_difference_soles(s, sole_p), r.soles(sole_p),
                     f"tick {k}: soles", BLOCK)
    assert n_active > 300 and n_sat > 10


def test_sign_and_zero(lib):
    """Left foot lighter than its reference: z_ctrl > 0, the left sole goes down, the pelvis
    rolls positive (left hip up relative to the feet = left leg longer)."""
    s, r = lib.foot_force_difference(), FootForceDifference()
    R_B = random_rotation(np.random.default_rng(81))
    phi, R = lib.foot_force_difference_pelvis(s, 0.1, R_B)
    assert phi == 0.0 and R.tobytes() == R_B.tobytes()
    sole_p = np.array([[0.0, -0.09, 0.01], [0.1, 0.09, 0.02]])
    assert lib.foot_force_difference_soles(s, sole_p).tobytes() == sole_p.tobytes()
    for obj, update in ((s, lib.foot_force_difference_update), (r, None)):
        if update:
            update(obj, [200.0, 200.0], [300.0, 100.0], 1, 1000.0, 0.5, 0.005, 0.04)
        else:
            obj.update([200.0, 200.0], [300.0, 100.0], True, 1000.0, 0.5, 0.005, 0.04)
    # (f_Lz^d - f_Rz^d) - (f_Lz - f_Rz) = 0 - (100 - 300) = 200 N
    assert_close(s.z_ctrl, 0.005 * 200.0 / 1000.0, "one step", BLOCK)
    assert_close(r.z_ctrl, 0.001, "reference one step")
    soles = lib.foot_force_difference_soles(s, sole_p)
    assert soles[1, 2] < sole_p[1, 2] and soles[0, 2] > sole_p[0, 2]
    # inactive: only the return to neutral
    lib.foot_force_difference_update(s, [0.0, 400.0], [400.0, 0.0], 0, 1000.0, 0.5, 0.005, 0.04)
    assert_close(s.z_ctrl, 0.001 * (1 - 0.005 / 0.5), "inactive", BLOCK)
