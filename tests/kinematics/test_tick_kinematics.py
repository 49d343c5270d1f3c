"""The controller's lean forward kinematics (robot_model.tick_kinematics) against the reference
FK of robot_model.kinematics (the one tested against PyBullet): the single-posture
``hrp4c_fk`` and the tick's ``hrp4c_fk_tick`` give the reference's outputs to rounding.

Both evaluate the same chains in double precision in a different order (the pelvis frame first,
the CoM as a first moment accumulated from the leaves), so they agree to a few 1e-16 over
links under 0.5 m and base positions of a few metres; 1e-12 is far above that and far below
any wrong link, axis or mass (1e-4 and more).
"""
import numpy as np

from robot_model.kinematics import FK_OUTPUTS, fk, fk_function
from robot_model.tick_kinematics import (fk_tick, fk_tick_function, lean_fk, lean_fk_function,
                                         pelvis_frame_outputs)

TOL = 1e-12
N_POSES = 500


def random_postures(model, rng, n):
    """Anywhere within the joint limits and beyond (the inputs are not clamped), any attitude."""
    q = rng.uniform(model.lower - 0.5, model.upper + 0.5, size=(n, model.nj))
    base_p = rng.uniform(-3.0, 3.0, size=(n, 3))
    base_rpy = rng.uniform(-np.pi, np.pi, size=(n, 3))
    return base_p, base_rpy, q


def max_diff(a, b):
    return max(np.abs(np.asarray(x) - np.asarray(y)).max() for x, y in zip(a, b))


def test_lean_fk_equals_the_reference(model, rng):
    base_p, base_rpy, q = random_postures(model, rng, N_POSES)
    worst = max_diff(lean_fk(base_p, base_rpy, q), fk(base_p, base_rpy, q))
    print(f"max |lean FK - FK| over {N_POSES} postures: {worst:.1e}")
    assert worst <= TOL


def test_tick_fk_equals_two_reference_calls(model, rng):
    base_p, base_rpy, q_pat = random_postures(model, rng, N_POSES)
    _, meas_rpy, q_meas = random_postures(model, rng, N_POSES)
    meas_rpy[:, 2] = base_rpy[:, 2]   # the measured robot borrows the pattern's yaw
    pat, meas = fk_tick(base_p, base_rpy, q_pat, meas_rpy[:, :2], q_meas)
    worst_pat = max_diff(pat, fk(base_p, base_rpy, q_pat))
    worst_meas = max_diff(meas, fk(base_p, meas_rpy, q_meas))
    print(f"max |tick FK - FK|: pattern {worst_pat:.1e}, measured {worst_meas:.1e}")
    assert worst_pat <= TOL and worst_meas <= TOL


def test_the_postures_of_a_tick_are_independent(model, rng):
    """Each posture's outputs depend on its own joints only (no input crossed over)."""
    f = fk_tick_function(model)
    n = len(FK_OUTPUTS)
    for i, name in enumerate(f.name_out()):
        deps = {f.name_in(j) for j in range(f.n_in()) if f.sparsity_jac(j, i).nnz() > 0}
        own = "q_pat" if i < n else "q_meas"
        other = "q_meas" if i < n else "q_pat"
        if not name.endswith("pelvis_R"):
            assert own in deps, name
        assert other not in deps and ("meas_rp" not in deps if i < n else True), name


def test_same_interface_and_fewer_operations_than_the_reference(model):
    full, lean, tick = fk_function(model), lean_fk_function(model), fk_tick_function(model)
    assert lean.name() == full.name() == "hrp4c_fk"
    assert lean.name_in() == full.name_in() and lean.name_out() == full.name_out()
    for i in range(full.n_out()):
        assert lean.size_out(i) == full.size_out(i)
        assert tick.size_out(i) == tick.size_out(i + full.n_out()) == full.size_out(i)
    print(f"SX instructions: reference {full.n_instructions()}, lean {lean.n_instructions()}, "
          f"tick (both postures) {tick.n_instructions()}")
    assert tick.n_instructions() < full.n_instructions()


def test_pelvis_frame_com_is_the_mass_weighted_centre(model):
    """At q = 0 the first moment equals the sum of the link centres of the reference."""
    import casadi as ca
    local = pelvis_frame_outputs(model, ca.DM.zeros(model.nj))
    ref = fk(np.zeros(3), np.zeros(3), np.zeros(model.nj))
    assert np.abs(np.array(ca.evalf(local["com"])).ravel() - ref.com).max() <= TOL
