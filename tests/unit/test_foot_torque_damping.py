"""foot_torque_damping.c vs the reference (docs/controller.md §2.8, eq. 14-17)."""
import numpy as np
import pytest

from cblocks import CBlocks, assert_close, random_rotation, report_max_dev
from reference.foot_torque_damping import FootTorqueDamping

BLOCK = "foot_torque_damping"


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


@pytest.mark.parametrize("seed", [70, 71])
def test_random_sequences(lib, seed):
    rng = np.random.default_rng(seed)
    s, r = lib.foot_torque_damping(), FootTorqueDamping()
    assert np.ctypeslib.as_array(s.delta).tolist() == [[0, 0], [0, 0]]
    D_roll, D_pitch = 10 ** rng.uniform(0.5, 3, 2)
    T, dt, limit = rng.uniform(0.1, 2), 0.005, rng.uniform(0.02, 0.15)
    contacts_seen, n_sat = set(), 0
    for k in range(400):
        contact = (int(rng.random() < 0.7), int(rng.random() < 0.7))
        contacts_seen.add(contact)
        tau_ref = rng.normal(0, 15, (2, 2))
        tau = rng.normal(0, 15, (2, 2)) + (30 if k > 300 else 0)   # a long bias: saturation
        lib.foot_torque_damping_update(s, tau_ref, tau, contact, D_roll, D_pitch, T, dt, limit)
        r.update(tau_ref, tau, contact, D_roll, D_pitch, T, dt, limit)
        assert_close(np.ctypeslib.as_array(s.delta), r.delta, f"tick {k}", BLOCK)
        n_sat += np.sum(np.abs(r.delta) == limit)
        R = random_rotation(rng)
        for side in (0, 1):
            assert_close(lib.foot_torque_damping_apply(s, side, R), r.apply(side, R),
                         f"tick {k} apply side {side}", BLOCK)
    assert contacts_seen == {(0, 0), (0, 1), (1, 0), (1, 1)} and n_sat > 20


def test_roll_and_pitch_use_their_gains_and_axes(lib):
    s, r = lib.foot_torque_damping(), FootTorqueDamping()
    tau_ref, tau = [[1.0, 2.0], [3.0, 4.0]], [[0.0, 0.0], [0.0, 0.0]]
    lib.foot_torque_damping_update(s, tau_ref, tau, (1, 1), 10.0, 100.0, 0.5, 0.01, 1.0)
    r.update(tau_ref, tau, (1, 1), 10.0, 100.0, 0.5, 0.01, 1.0)
    assert_close(np.ctypeslib.as_array(s.delta), [[0.001, 0.0002], [0.003, 0.0004]], "axes",
                 BLOCK)
    assert_close(r.delta, [[0.001, 0.0002], [0.003, 0.0004]], "reference axes")


def test_zero_modification_leaves_frame_bit_for_bit(lib):
    rng = np.random.default_rng(72)
    s, r = lib.foot_torque_damping(), FootTorqueDamping()
    R = random_rotation(rng)
    for side in (0, 1):
        assert lib.foot_torque_damping_apply(s, side, R).tobytes() == R.tobytes()
        assert r.apply(side, R).tobytes() == R.tobytes()
    # one foot modified, the other exactly zero: the other stays bit for bit
    s.delta[0][0] = 0.01
    r.delta[0, 0] = 0.01
    assert lib.foot_torque_damping_apply(s, 1, R).tobytes() == R.tobytes()
    assert_close(lib.foot_torque_damping_apply(s, 0, R), r.apply(0, R), "side 0", BLOCK)
    # pitch only
    s.delta[0][0], s.delta[0][1] = 0.0, -0.02
    r.delta[0] = [0.0, -0.02]
    assert_close(lib.foot_torque_damping_apply(s, 0, R), r.apply(0, R), "pitch only", BLOCK)
