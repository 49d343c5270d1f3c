"""foot_torque_damping.c vs the reference (paper III-D, eq. 14-17; docs/controller.md §2.8):
the torque term on every foot at every tick, D_touchdown for a foot the pattern has in the air
and in the landing window after a measured touchdown, T_support / T_swing by the measured
contact, the swing foot's neutral."""
import numpy as np
import pytest

from cblocks import CBlocks, assert_close, random_rotation, report_max_dev
from reference.foot_torque_damping import FootDampingGains, FootTorqueDamping

BLOCK = "foot_torque_damping"


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


def random_gains(rng):
    D_roll, D_pitch, D_td = 10 ** rng.uniform(0.5, 3, 3)
    return FootDampingGains(D_roll, D_pitch, D_td, rng.uniform(0.1, 2), rng.uniform(0.02, 0.5),
                            rng.uniform(0.02, 0.15), rng.uniform(0.0, 0.05))


@pytest.mark.parametrize("seed", [70, 71, 72])
def test_random_sequences(lib, seed):
    rng = np.random.default_rng(seed)
    s, r = lib.foot_torque_damping(), FootTorqueDamping()
    assert np.ctypeslib.as_array(s.delta).tolist() == [[0, 0], [0, 0]]
    g, dt = random_gains(rng), 0.005
    seen, n_sat = set(), 0
    for k in range(400):
        pc = (int(rng.random() < 0.7), int(rng.random() < 0.7))
        contact = (int(rng.random() < 0.7), int(rng.random() < 0.7))
        seen.add(pc + contact)
        neutral = rng.uniform(-0.2, 0.2, (2, 2))          # beyond the limit at times
        tau_ref = rng.normal(0, 15, (2, 2))
        tau = rng.normal(0, 15, (2, 2)) + (30 if k > 300 else 0)   # a long bias: saturation
        lib.foot_torque_damping_update(s, tau_ref, tau, pc, contact, neutral, g, dt)
        r.update(tau_ref, tau, pc, contact, neutral, g, dt)
        assert_close(np.ctypeslib.as_array(s.delta), r.delta, f"tick {k}", BLOCK)
        assert np.all(np.abs(np.ctypeslib.as_array(s.delta)) <= g.limit)
        n_sat += np.sum(np.abs(r.delta) == g.limit)
        R = random_rotation(rng)
        for side in (0, 1):
            assert_close(lib.foot_torque_damping_apply(s, side, R), r.apply(side, R),
                         f"tick {k} apply side {side}", BLOCK)
    assert len(seen) == 16 and n_sat > 20


def test_one_step_by_hand(lib):
    """delta' = (tau_ref - tau) / D - (delta - n) / T for each case, by hand."""
    g = FootDampingGains(10.0, 100.0, 4.0, 0.5, 0.1, 1.0)
    tau_ref, tau = [[1.0, 2.0], [3.0, 4.0]], [[0.0, 0.0], [0.0, 0.0]]
    neutral = [[0.05, -0.02], [0.03, 0.01]]
    dt = 0.01
    cases = {
        # (pattern contact, contact): expected delta after one step from 0
        ((1, 1), (1, 1)): [[dt * 1 / 10, dt * 2 / 100], [dt * 3 / 10, dt * 4 / 100]],
        # both in the air for the pattern and unloaded: D_touchdown, T_swing, neutral
        ((0, 0), (0, 0)): [[dt * (1 / 4 + 0.05 / 0.1), dt * (2 / 4 - 0.02 / 0.1)],
                           [dt * (3 / 4 + 0.03 / 0.1), dt * (4 / 4 + 0.01 / 0.1)]],
        # right: the pattern has it in the air but it is loaded (early touchdown): D_touchdown,
        # neutral 0; left: on the ground for the pattern, unloaded (late): D, T_swing, neutral
        ((0, 1), (1, 0)): [[dt * 1 / 4, dt * 2 / 4],
                           [dt * (3 / 10 + 0.03 / 0.1), dt * (4 / 100 + 0.01 / 0.1)]],
    }
    for (pc, c), want in cases.items():
        s, r = lib.foot_torque_damping(), FootTorqueDamping()
        lib.foot_torque_damping_update(s, tau_ref, tau, pc, c, neutral, g, dt)
        r.update(tau_ref, tau, pc, c, neutral, g, dt)
        assert_close(np.ctypeslib.as_array(s.delta), want, f"C {pc} {c}", BLOCK)
        assert_close(r.delta, want, f"reference {pc} {c}")


def test_landing_window(lib):
    """A foot the pattern has down that touches down (measured) gets D_touchdown for T_landing,
    then D_roll / D_pitch again; the feet start as standing (no window at the first tick); a
    bounce (contact lost and regained) opens the window again."""
    g = FootDampingGains(100.0, 100.0, 10.0, 1e9, 1e9, 1.0, T_landing=0.02)
    dt, tau_ref, tau = 0.005, [[1.0, 1.0], [0.0, 0.0]], [[0.0, 0.0], [0.0, 0.0]]
    s, r = lib.foot_torque_damping(), FootTorqueDamping()

    def step(contact_R):
        before = np.ctypeslib.as_array(s.delta)[0, 0].copy()
        lib.foot_torque_damping_update(s, tau_ref, tau, (1, 1), (contact_R, 1), None, g, dt)
        r.update(tau_ref, tau, (1, 1), (contact_R, 1), None, g, dt)
        assert_close(np.ctypeslib.as_array(s.delta), r.delta, "landing window", BLOCK)
        return (np.ctypeslib.as_array(s.delta)[0, 0] - before) / dt   # = 1 / D (T huge)

    rates = [step(1), step(0)] + [step(1) for _ in range(6)] + [step(0), step(1)]
    D = 1.0 / np.array(rates)
    # standing; unloaded; landed: 0, 5, 10, 15 ms in the window (< 20 ms), then out; bounce
    np.testing.assert_allclose(D, [100, 100, 10, 10, 10, 10, 100, 100, 100, 10], rtol=1e-6)


def test_unloaded_foot_settles_at_its_neutral(lib):
    """No torque error: an unloaded foot goes to its neutral with T_swing, exponentially
    (forward Euler: (1 - dt/T)^k); a loaded one to 0 with T_support."""
    g = FootDampingGains(50.0, 50.0, 20.0, 1.0, 0.2, 0.15)
    s = lib.foot_torque_damping()
    s.delta[0][0], s.delta[1][0] = 0.1, 0.1
    neutral = [[-0.04, 0.0], [-0.04, 0.0]]
    zero = np.zeros((2, 2))
    for _ in range(200):
        lib.foot_torque_damping_update(s, zero, zero, (1, 0), (1, 0), neutral, g, 0.005)
    d = np.ctypeslib.as_array(s.delta)
    assert_close(d[0, 0], 0.1 * (1 - 0.005 / 1.0) ** 200, "loaded: to 0 with T_support", BLOCK)
    assert_close(d[1, 0], -0.04 + 0.14 * (1 - 0.005 / 0.2) ** 200, "unloaded: to its neutral",
                 BLOCK)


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
