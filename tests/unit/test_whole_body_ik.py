"""whole_body_ik.c vs the reference (docs/controller.md §2.11): cmd = ref.q + (IK(modified) -
IK(pattern)) for legs and chest, clamps where a correction acts, ref.q bit for bit elsewhere.
Also the C kinematics the controller is built on against the robot_model functions the
reference uses (same CasADi expressions: generated C vs CasADi's virtual machine)."""
import numpy as np
import pytest

from cblocks import NJ, CBlocks, assert_close, body_frames, report_max_dev
from reference import whole_body_ik as ref
from reference.rotation import R_rpy, modify_rp, rpy

BLOCK = "whole_body_ik"


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


@pytest.fixture(scope="module")
def kin():
    k = ref.kinematics()
    assert k.model.nj == NJ
    return k


def random_pattern(rng, kin, knee=(0.3, 1.6)):
    """A pattern posture: random base pose, legs with bent knees, chest/neck/face/arms anywhere
    within the limits; the frames by forward kinematics."""
    m = kin.model
    q = rng.uniform(m.lower, m.upper)
    for s in (0, 1):
        i = kin.leg_index[s]
        q[i] = [rng.uniform(-0.3, 0.3), rng.uniform(-0.2, 0.2), rng.uniform(-0.9, 0.2),
                rng.uniform(*knee), rng.uniform(-0.6, 0.2), rng.uniform(-0.3, 0.3)]
    q[kin.chest_index] = rng.uniform(-0.2, 0.2, 3)
    base_p = np.r_[rng.uniform(-1, 1, 2), rng.uniform(0.6, 0.8)]
    base_rpy = np.r_[rng.uniform(-0.2, 0.2, 2), rng.uniform(-3, 3)]
    f = kin.fk(base_p, base_rpy, q)
    frames = ref.BodyFrames(base_p, f.pelvis_R, [f.sole_R_p, f.sole_L_p], [f.sole_R_R, f.sole_L_R],
                            f.chest_R)
    return q, frames


def modify(frames, pelvis_roll=0.0, feet=((0.0, 0.0), (0.0, 0.0)), dz=0.0, chest=(0.0, 0.0)):
    """The modifications of the controller: pelvis roll (eq. 21), sole heights (eq. 19-20),
    foot roll/pitch (eq. 15), chest roll/pitch (eq. 3)."""
    sole_p = frames.sole_p.copy()
    if dz != 0.0:
        sole_p[0, 2] += dz / 2
        sole_p[1, 2] -= dz / 2
    return ref.BodyFrames(frames.pelvis_p, modify_rp(frames.pelvis_R, pelvis_roll, 0.0), sole_p,
                          [modify_rp(frames.sole_R[i], *feet[i]) for i in range(2)],
                          modify_rp(frames.chest_R, *chest))


def c_frames(f):
    return body_frames(f.pelvis_p, f.pelvis_R, f.sole_p, f.sole_R, f.chest_R)


# The leg IK's "nearest reachable solution" of an unreachable pose is the exactly stretched
# (or folded) knee: legs at their reach limit are held to 1e-9 like everything else; they are
# reported separately so that a failure says which case it was.
IK_BOUNDARY_TOL = 1e-9


def compare_cmd(kin, cmd_c, cmd_r, status, what, block=BLOCK):
    loose = np.zeros(NJ, bool)
    for side, bit in ((0, 1), (1, 2)):
        if status & bit:
            loose[kin.leg_index[side]] = True
    assert_close(cmd_c[~loose], cmd_r[~loose], f"{what}: cmd_q", block)
    if np.any(loose):
        assert_close(cmd_c[loose], cmd_r[loose], f"{what}: cmd_q of a leg at its reach limit",
                     tol=IK_BOUNDARY_TOL)


def compare(lib, kin, ref_q, pattern, modified, what):
    st_c, cmd_c = lib.whole_body_ik(ref_q, c_frames(pattern), c_frames(modified))
    st_r, cmd_r = ref.whole_body_ik(ref_q, pattern, modified, kin)
    assert st_c == st_r, f"{what}: status C {st_c} vs reference {st_r}"
    compare_cmd(kin, cmd_c, cmd_r, st_r, what)
    return st_r, cmd_c


def test_kinematics_shared_with_the_reference(lib, kin):
    rng = np.random.default_rng(100)
    for _ in range(30):
        q, frames = random_pattern(rng, kin)
        base_rpy = rpy(frames.pelvis_R)
        out = lib.robot_fk(frames.pelvis_p, base_rpy, q)
        f = kin.fk(frames.pelvis_p, base_rpy, q)
        from cblocks import from9
        assert_close(from9(out.pelvis_R), f.pelvis_R, "robot_fk pelvis_R", BLOCK)
        assert_close(from9(out.chest_R), f.chest_R, "robot_fk chest_R", BLOCK)
        assert_close(np.ctypeslib.as_array(out.sole_p), [f.sole_R_p, f.sole_L_p], "sole_p", BLOCK)
        for i, R in enumerate((f.sole_R_R, f.sole_L_R)):
            assert_close(from9(out.sole_R[i]), R, "sole_R", BLOCK)
        assert_close(np.array(out.com[:]), f.com, "com", BLOCK)
        for side in (0, 1):
            rel_p, rel_R = ref.leg_relative_pose(frames, side)
            st, q6 = lib.robot_leg_ik(side, rel_p, rel_R)
            q6_r, st_r = kin.leg_ik(side, rel_p, rel_R)
            assert_close(q6, q6_r, "robot_leg_ik", BLOCK)
            assert bool(st) == st_r
            # FK-generated poses are reachable and the IK gives the pattern's joints back
            assert not st_r
            assert_close(q6_r, q[kin.leg_index[side]], "IK(FK(q)) = q", tol=1e-8)
        rel = frames.pelvis_R.T @ frames.chest_R
        assert_close(lib.robot_chest_ik(rel), kin.chest_ik(rel), "robot_chest_ik", BLOCK)
    assert lib.raw.robot_kinematics_check_workspace() == 0


def assert_frames(out, f, what):
    from cblocks import from9
    assert_close(from9(out.pelvis_R), f.pelvis_R, f"{what} pelvis_R", BLOCK)
    assert_close(from9(out.chest_R), f.chest_R, f"{what} chest_R", BLOCK)
    assert_close(np.ctypeslib.as_array(out.sole_p), [f.sole_R_p, f.sole_L_p], f"{what} sole_p",
                 BLOCK)
    for i, R in enumerate((f.sole_R_R, f.sole_L_R)):
        assert_close(from9(out.sole_R[i]), R, f"{what} sole_R", BLOCK)
    assert_close(np.array(out.com[:]), f.com, f"{what} com", BLOCK)


def test_tick_kinematics_equal_two_calls_of_the_reference_fk(lib, kin):
    """robot_fk_tick (both postures of a tick, docs/controller.md 2.2) against the reference's
    FK of each posture: the pattern's, and the measured one with the pattern's yaw."""
    rng = np.random.default_rng(101)
    for _ in range(30):
        q_pat, frames = random_pattern(rng, kin)
        q_meas, _ = random_pattern(rng, kin)
        base_rpy = rpy(frames.pelvis_R)
        meas_rp = rng.uniform(-0.5, 0.5, 2)
        pat, meas = lib.robot_fk_tick(frames.pelvis_p, base_rpy, q_pat, meas_rp, q_meas)
        assert_frames(pat, kin.fk(frames.pelvis_p, base_rpy, q_pat), "robot_fk_tick pattern")
        meas_rpy = [meas_rp[0], meas_rp[1], base_rpy[2]]
        assert_frames(meas, kin.fk(frames.pelvis_p, meas_rpy, q_meas), "robot_fk_tick measured")


def test_nothing_modified_passes_ref_q_bit_for_bit(lib, kin):
    rng = np.random.default_rng(101)
    for k in range(20):
        q, frames = random_pattern(rng, kin)
        # a pattern the IK does not reproduce (motion capture): perturbed ref.q, incl. out of
        # the joint limits
        ref_q = q + rng.normal(0, 0.05, NJ)
        ref_q[3] = kin.upper[3] + 0.1
        st, cmd = compare(lib, kin, ref_q, frames, modify(frames), f"case {k}")
        assert cmd.tobytes() == ref_q.tobytes()
        assert st == 0


@pytest.mark.parametrize("which", ["pelvis", "right foot", "left foot", "soles z", "chest"])
def test_single_modification(lib, kin, which):
    """One frame modified: only the joints of the chains it moves change; the rest bit for bit."""
    rng = np.random.default_rng(102 + len(which))
    for k in range(20):
        q, frames = random_pattern(rng, kin)
        a = rng.uniform(-0.1, 0.1, 2)
        mod = {"pelvis": dict(pelvis_roll=a[0]),
               "right foot": dict(feet=((a[0], a[1]), (0.0, 0.0))),
               "left foot": dict(feet=((0.0, 0.0), (a[0], a[1]))),
               "soles z": dict(dz=a[0] / 5),
               "chest": dict(chest=(a[0], a[1]))}[which]
        st, cmd = compare(lib, kin, q, frames, modify(frames, **mod), f"{which} case {k}")
        untouched = np.ones(NJ, bool)
        if which in ("pelvis", "soles z", "right foot"):
            untouched[kin.leg_index[0]] = False
        if which in ("pelvis", "soles z", "left foot"):
            untouched[kin.leg_index[1]] = False
        if which in ("pelvis", "chest"):
            untouched[kin.chest_index] = False
        assert cmd[untouched].tobytes() == q[untouched].tobytes()
        assert np.any(cmd[~untouched] != q[~untouched])


def test_random_combined_modifications(lib, kin):
    rng = np.random.default_rng(110)
    statuses = set()
    for k in range(200):
        q, frames = random_pattern(rng, kin, knee=(0.02, 1.6) if k % 4 == 0 else (0.3, 1.6))
        big = k % 5 == 0
        s = 0.35 if big else 0.08
        mod = modify(frames, pelvis_roll=rng.uniform(-s, s) * (rng.random() < 0.8),
                     feet=(tuple(rng.uniform(-s, s, 2) * (rng.random() < 0.8)),
                           tuple(rng.uniform(-s, s, 2) * (rng.random() < 0.8))),
                     dz=rng.uniform(-0.04, 0.04) * (rng.random() < 0.5),
                     chest=tuple(rng.uniform(-s, s, 2) * (rng.random() < 0.8)))
        ref_q = q.copy()
        if k % 3 == 0:                  # pattern joints near their limits: the clamps act
            ref_q[kin.chest_index[1]] = kin.upper[kin.chest_index[1]] - 0.01
            ref_q[kin.leg_index[0][5]] = kin.lower[kin.leg_index[0][5]] + 0.01
        st, _ = compare(lib, kin, ref_q, frames, mod, f"case {k}")
        statuses.add(st)
    bits = 0
    for st in statuses:
        bits |= st
    assert bits & 4, statuses                 # joint-limit clamps
    assert 0 in statuses


def test_unreachable_modified_pose(lib, kin):
    """The modified sole out of reach (leg nearly stretched, sole lowered): the IK bit of that
    leg, the nearest solution used."""
    rng = np.random.default_rng(111)
    seen = set()
    for k in range(40):
        q, frames = random_pattern(rng, kin, knee=(0.05, 0.2))
        dz = [0.08, -0.08][k % 2]           # right sole up and left down, or the reverse
        st, cmd = compare(lib, kin, q, frames, modify(frames, dz=dz), f"case {k}")
        want = ref.IK_STATUS_LEFT_LEG if dz > 0 else ref.IK_STATUS_RIGHT_LEG
        assert st & want
        seen.add(st & 3)
        assert np.all(np.isfinite(cmd))
    assert seen == {1, 2}


def pattern_unreachable_cases(kin, n=10):
    """A pattern right-sole pose out of reach (a pattern not made by this model's IK) and a
    modified pose raised back into reach."""
    rng = np.random.default_rng(112)
    for k in range(n):
        q, frames = random_pattern(rng, kin, knee=(0.05, 0.1))
        frames.sole_p[0, 2] -= 0.05
        mod = modify(frames, dz=0.2)
        assert not kin.leg_ik(0, *ref.leg_relative_pose(mod, 0))[1]
        assert kin.leg_ik(0, *ref.leg_relative_pose(frames, 0))[1]
        yield k, q, frames, mod


def test_pattern_pose_unreachable_command(lib, kin):
    for k, q, frames, mod in pattern_unreachable_cases(kin):
        st_c, cmd_c = lib.whole_body_ik(q, c_frames(frames), c_frames(mod))
        st_r, cmd_r = ref.whole_body_ik(q, frames, mod, kin)
        compare_cmd(kin, cmd_c, cmd_r, st_r | st_c, f"case {k}")
        assert st_c & ~1 == st_r & ~1


def test_pattern_pose_unreachable_status(lib, kin):
    for k, q, frames, mod in pattern_unreachable_cases(kin):
        st_c, _ = lib.whole_body_ik(q, c_frames(frames), c_frames(mod))
        st_r, _ = ref.whole_body_ik(q, frames, mod, kin)
        assert st_c & 1 == st_r & 1, f"case {k}: IK bit C {st_c & 1}, reference {st_r & 1}"
