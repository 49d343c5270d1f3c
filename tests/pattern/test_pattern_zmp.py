"""ZMP reference (walking_pattern.zmp_reference): inside the support polygon at every sample."""
import numpy as np
import pytest

from pattern_checks import GEOMETRY_TOL, sole_corners, support_polygon_check
from walking_pattern.footsteps import SCENARIOS, make_plan
from walking_pattern.zmp_reference import zmp_reference


@pytest.mark.parametrize("interpolation", ["smooth", "linear"])
@pytest.mark.parametrize("name", SCENARIOS)
def test_zmp_inside_support_polygon(name, interpolation, model):
    plan = make_plan(name, model.hip_distance)
    zmp = zmp_reference(plan, model.sole, interpolation=interpolation)
    assert zmp.shape == (plan.n_samples, 2)
    assert support_polygon_check(plan, zmp, model.sole) == plan.n_samples


def test_zmp_at_a_polygon_corner_is_still_inside(model):
    """The containment check is not vacuous at the boundary: the outermost front corner."""
    plan = make_plan("turn90", model.hip_distance)
    corner = (model.sole.x_max, model.sole.y_outer)
    zmp = zmp_reference(plan, model.sole, offset=corner)
    support_polygon_check(plan, zmp, model.sole)


def test_offset_outside_the_polygon_is_refused(model):
    plan = make_plan("paper_walk", model.hip_distance)
    with pytest.raises(ValueError):
        zmp_reference(plan, model.sole, offset=(model.sole.x_max + 0.01, 0.0))
    with pytest.raises(ValueError):
        zmp_reference(plan, model.sole, offset=(0.0, -model.sole.y_inner - 0.001))


def test_single_support_zmp_is_the_sole_centre(model):
    """Default ZMP point: the centre of the support sole's polygon, held through single support."""
    plan = make_plan("turn90", model.hip_distance)
    zmp = zmp_reference(plan, model.sole)
    s = model.sole
    for phase in plan.phases:
        if phase.kind != "SS":
            continue
        support = plan.footsteps[max(phase.stance)]
        corners = sole_corners(support.x, support.y, support.yaw, support.side, s)
        centre = corners.mean(axis=0)
        segment = zmp[phase.k_start:phase.k_end + 1]
        assert np.abs(segment - centre).max() <= GEOMETRY_TOL


@pytest.mark.parametrize("interpolation,peak_rate", [("linear", 1.0), ("smooth", 15.0 / 8.0)])
def test_zmp_moves_continuously(interpolation, peak_rate, model):
    """No jumps: per sample the ZMP moves at most (peak of w') x (distance of the move) / (samples
    of the phase); w' peaks at 1 (linear) and 15/8 (quintic smoothstep, at s = 1/2)."""
    plan = make_plan("paper_walk", model.hip_distance)
    zmp = zmp_reference(plan, model.sole, interpolation=interpolation)
    steps = np.hypot(*np.diff(zmp, axis=0).T)
    for phase in plan.phases:
        a = zmp[phase.k_start]
        b = zmp[phase.k_end]
        n = phase.k_end - phase.k_start
        limit = peak_rate * np.hypot(*(b - a)) / n + GEOMETRY_TOL
        assert steps[phase.k_start:phase.k_end].max() <= limit
