"""ground_frame.c vs the reference (docs/controller.md §2.3-2.4)."""
import math

import numpy as np
import pytest

from cblocks import CBlocks, assert_close, random_rotation, report_max_dev
from reference import ground_frame as ref
from reference.rotation import R_rpy

BLOCK = "ground_frame"
PHASES = (ref.DS, ref.SS_R, ref.SS_L, ref.NONE)


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


def test_support_phase(lib):
    table = {(1, 1): 0, (1, 0): 1, (0, 1): 2, (0, 0): 3}
    for (cR, cL), phase in table.items():
        assert lib.support_phase(cR, cL) == phase
        assert ref.support_phase(bool(cR), bool(cL)) == phase


def random_soles(rng, yaw_R=None, yaw_L=None):
    """Two tilted soles: random yaw, roll and pitch up to 0.3 rad."""
    sole_p = rng.uniform(-1, 1, (2, 3))
    yR = rng.uniform(-math.pi, math.pi) if yaw_R is None else yaw_R
    yL = rng.uniform(-math.pi, math.pi) if yaw_L is None else yaw_L
    sole_R = [R_rpy(*rng.uniform(-0.3, 0.3, 2), yR), R_rpy(*rng.uniform(-0.3, 0.3, 2), yL)]
    return sole_p, sole_R


@pytest.mark.parametrize("phase", PHASES)
def test_ground_frame_from_soles(lib, phase):
    rng = np.random.default_rng(20 + phase)
    cases = [random_soles(rng) for _ in range(200)]
    # yaw difference across +-pi: the average must go the short way round
    cases += [random_soles(rng, 3.0, -3.0), random_soles(rng, -3.0, 3.0),
              random_soles(rng, 3.1, -2.9), random_soles(rng, 0.1, -0.1)]
    for sole_p, sole_R in cases:
        g = lib.ground_frame_from_soles(phase, sole_p, sole_R)
        gr = ref.ground_frame_from_soles(phase, sole_p, sole_R)
        assert_close(np.array(g.o[:]), gr.o, f"phase {phase}: origin", BLOCK)
        # the spec gives psi by a formula (no final wrap): compare the value itself
        assert_close(g.yaw, gr.psi, f"phase {phase}: yaw", BLOCK)
        assert_close(lib.ground_origin(phase, sole_p), gr.o, f"phase {phase}: ground_origin",
                     BLOCK)


def test_reference_double_support_yaw_is_the_short_average():
    sole_p = np.zeros((2, 3))
    g = ref.ground_frame_from_soles(ref.DS, sole_p, [R_rpy(0, 0, 3.0), R_rpy(0, 0, -3.0)])
    assert abs(math.cos(g.psi) + 1) < 1e-9          # halfway is pi, not 0
    g = ref.ground_frame_from_soles(ref.DS, sole_p, [R_rpy(0, 0, 0.2), R_rpy(0, 0, 0.4)])
    assert_close(g.psi, 0.3, "mean yaw")


def test_to_local_and_to_world(lib):
    rng = np.random.default_rng(25)
    for _ in range(300):
        o, yaw, p = rng.uniform(-2, 2, 3), rng.uniform(-4, 4), rng.uniform(-2, 2, 3)
        g, gr = lib.ground_frame(o, yaw), ref.GroundFrame(o, yaw)
        assert_close(lib.ground_to_local(g, p), gr.to_local(p), "ground_to_local", BLOCK)
        assert_close(lib.ground_to_world(g, p), gr.to_world(p), "ground_to_world", BLOCK)
        assert_close(gr.to_world(gr.to_local(p)), p, "reference round trip")
