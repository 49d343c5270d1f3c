"""chest_posture.c vs the reference (docs/controller.md §2.10, eq. 1-3)."""
import numpy as np
import pytest

from cblocks import CBlocks, assert_close, random_rotation, report_max_dev
from reference.chest_posture import ChestPosture

BLOCK = "chest_posture"


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


@pytest.mark.parametrize("seed", [90, 91])
def test_random_sequence(lib, seed):
    rng = np.random.default_rng(seed)
    s, r = lib.chest_posture(), ChestPosture()
    assert (s.dphi, s.dtheta) == (0.0, 0.0)
    k_C, T_C, limit = rng.uniform(1, 50), rng.uniform(0.1, 5), rng.uniform(0.02, 0.2)
    n_sat = 0
    for k in range(500):
        rp_ref = rng.normal(0, 0.05, 2)
        rp = rng.normal(0, 0.05, 2) + (0.3 if 300 < k < 400 else 0.0)
        lib.chest_posture_update(s, rp_ref, rp, k_C, T_C, 0.005, limit)
        r.update(rp_ref, rp, k_C, T_C, 0.005, limit)
        assert_close([s.dphi, s.dtheta], [r.dphi, r.dtheta], f"tick {k}", BLOCK)
        n_sat += (abs(r.dphi) == limit) + (abs(r.dtheta) == limit)
        R = random_rotation(rng)
        assert_close(lib.chest_posture_apply(s, R), r.apply(R), f"tick {k}: apply", BLOCK)
    assert n_sat > 20


def test_zero_and_axes(lib):
    s, r = lib.chest_posture(), ChestPosture()
    R = random_rotation(np.random.default_rng(92))
    assert lib.chest_posture_apply(s, R).tobytes() == R.tobytes()
    assert r.apply(R).tobytes() == R.tobytes()
    # roll error drives dphi only, pitch error dtheta only, with the gain k_C
    lib.chest_posture_update(s, [0.1, 0.0], [0.0, 0.0], 10.0, 1.0, 0.01, 1.0)
    assert_close([s.dphi, s.dtheta], [0.01, 0.0], "roll", BLOCK)
    lib.chest_posture_update(s, [0.0, 0.0], [0.0, 0.2], 10.0, 1.0, 0.01, 1.0)
    assert_close([s.dphi, s.dtheta], [0.01 - 0.01 * 0.01, -0.02], "pitch", BLOCK)
