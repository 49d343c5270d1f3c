"""measurement.c vs the reference: ZMP from the F/T sensors and the CoM velocity relative to the
support (docs/controller.md §2.5)."""
import math

import numpy as np
import pytest

from cblocks import CBlocks, assert_close, report_max_dev
from reference import ground_frame as gf
from reference.measurement import ComVelocity, measured_zmp
from reference.rotation import R_rpy

BLOCK = "measurement"


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


def random_feet(rng):
    sole_p = np.array([[rng.uniform(-0.2, 0.2), -0.09, rng.uniform(-0.05, 0.05)],
                       [rng.uniform(-0.2, 0.2), 0.09, rng.uniform(-0.05, 0.05)]])
    sole_R = [R_rpy(*rng.uniform(-0.2, 0.2, 2), rng.uniform(-0.5, 0.5)) for _ in range(2)]
    return sole_p, sole_R


def test_measured_zmp_random(lib):
    rng = np.random.default_rng(30)
    n_ok = n_low = 0
    for k in range(400):
        sole_p, sole_R = random_feet(rng)
        fz = rng.uniform(0, 400, 2) if k % 4 else rng.uniform(-20, 20, 2)   # some unloaded
        wrench = [np.r_[rng.normal(0, 20, 2), fz[i], rng.normal(0, 10, 3)] for i in range(2)]
        h, fz_min = rng.uniform(-0.05, 0.05), 25.0
        ok, zmp = lib.measured_zmp(sole_p, sole_R, wrench, h, fz_min, (123.0, -456.0))
        zr = measured_zmp(sole_p, sole_R, wrench, h, fz_min)
        assert bool(ok) == (zr is not None)
        if zr is None:
            n_low += 1
            assert zmp.tolist() == [123.0, -456.0], "not measurable: zmp must be left untouched"
        else:
            n_ok += 1
            assert_close(zmp, zr, f"case {k}: zmp", BLOCK)
    assert n_ok > 100 and n_low > 20


def test_measured_zmp_threshold_is_inclusive(lib):
    sole_p = np.array([[0.0, -0.09, 0.0], [0.0, 0.09, 0.0]])
    sole_R = [np.eye(3), np.eye(3)]
    wrench = [[0, 0, 10.0, 0.5, -1.0, 0], [0, 0, 15.0, -0.3, 2.0, 0]]
    ok, zmp = lib.measured_zmp(sole_p, sole_R, wrench, 0.0, 25.0)
    assert ok == 1 and measured_zmp(sole_p, sole_R, wrench, 0.0, 25.0) is not None
    assert_close(zmp, measured_zmp(sole_p, sole_R, wrench, 0.0, 25.0), "F_z == fz_min", BLOCK)
    ok, zmp = lib.measured_zmp(sole_p, sole_R, wrench, 0.0, 25.000000001, (1.0, 2.0))
    assert ok == 0 and zmp.tolist() == [1.0, 2.0]


def test_reference_zmp_is_the_centre_of_pressure():
    """A foot whose contact force f acts at the point c of the plane z = h: the ZMP is c."""
    rng = np.random.default_rng(31)
    for _ in range(50):
        sole_p, sole_R = random_feet(rng)
        h = rng.uniform(-0.05, 0.05)
        c = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.1), h])
        f_w = np.r_[rng.normal(0, 20, 2), rng.uniform(100, 400)]
        wrench = []
        for i, share in ((0, 0.3), (1, 0.7)):          # each foot carries part of f at c
            m_w = np.cross(c - sole_p[i], share * f_w)  # moment about the sole origin
            wrench.append(np.r_[sole_R[i].T @ (share * f_w), sole_R[i].T @ m_w])
        assert_close(measured_zmp(sole_p, sole_R, wrench, h, 25.0), c[:2], "ZMP = CoP")


@pytest.mark.parametrize("seed", [32, 33, 34])
def test_com_velocity_random(lib, seed):
    rng = np.random.default_rng(seed)
    dt = rng.choice([0.002, 0.005, 0.01])
    T = [0.0, 0.01, 0.1][seed % 3]      # T = 0: no filtering (beta = 1)
    s, r = lib.com_velocity(), ComVelocity()
    assert s.initialized == 0
    sole_p = np.array([[0.0, -0.09, 0.0], [0.0, 0.09, 0.0]])
    com = np.array([0.0, 0.0, 0.8])
    phase = gf.DS
    phases_seen = set()
    for k in range(300):
        if k % 17 == 0:                 # contact switches: the phase rule changes
            phase = int(rng.integers(0, 4))
        phases_seen.add(phase)
        sole_p = sole_p + rng.normal(0, 0.003, (2, 3))
        com = com + rng.normal(0, 0.002, 3)
        sole_R = [R_rpy(*rng.uniform(-0.1, 0.1, 2), rng.uniform(-0.6, 0.6)) for _ in range(2)]
        g = gf.ground_frame_from_soles(phase, sole_p, sole_R)
        lib.com_velocity_update(s, phase, lib.ground_frame(g.o, g.psi), com, sole_p, dt, T)
        vr = r.update(phase, g, com, sole_p, dt, T)
        if k == 0:
            assert vr.tolist() == [0.0, 0.0] and list(s.vel) == [0.0, 0.0]
        assert_close(np.array(s.vel[:]), vr, f"seed {seed} tick {k}: velocity", BLOCK)
        assert np.array(s.prev_com[:]).tolist() == com.tolist()
        assert np.ctypeslib.as_array(s.prev_sole_p).tolist() == sole_p.tolist()
        assert s.initialized != 0
    assert phases_seen == {0, 1, 2, 3}


def test_reference_com_velocity_ignores_ground_frame_jumps():
    """A CoM at rest over a support at rest has zero velocity even when the ground frame jumps
    (touchdown/liftoff): the origin of the previous tick is taken by the current rule."""
    r = ComVelocity()
    sole_p = np.array([[0.0, -0.09, 0.0], [0.3, 0.09, 0.0]])
    sole_R = [np.eye(3), R_rpy(0, 0, 0.3)]
    com = np.array([0.1, 0.0, 0.8])
    for k, phase in enumerate([gf.DS, gf.DS, gf.SS_R, gf.SS_R, gf.DS, gf.SS_L, gf.NONE]):
        v = r.update(phase, gf.ground_frame_from_soles(phase, sole_p, sole_R), com, sole_p,
                     0.005, 0.01)
        assert_close(v, [0, 0], f"tick {k}")
    # a CoM moving at (0.2, 0.1) m/s in W over support at rest: v -> Rz(psi)^T of it
    r.reset()
    g = gf.ground_frame_from_soles(gf.SS_L, sole_p, sole_R)
    for k in range(400):
        v = r.update(gf.SS_L, g, com + k * 0.005 * np.array([0.2, 0.1, 0.0]), sole_p, 0.005, 0.01)
    c, s = math.cos(0.3), math.sin(0.3)
    assert_close(v, [c * 0.2 + s * 0.1, -s * 0.2 + c * 0.1], "steady velocity")
