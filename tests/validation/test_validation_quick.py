"""The validation code path of `make validate` in quick mode: the step-response section (the
preliminary controller of eq. 24, a 2 cm p_aux step, identification of the ZMP delay T_p of
eq. 22 by fitting eq. 22-23) and the walk section (4 steps of the paper's pattern, stabilizer on
and off), each through its run(ctx) with a two-worker campaign, as `python -m validation
--quick --only step_response walk` runs them. tests/integration/test_closed_loop.py tests the
closed loop itself; this tests what the validation sections compute and report from it."""
import math

import numpy as np
import pytest

from validation import step_response, walk
from validation.campaign import Campaign
from validation.report import Context, Section, write_report


@pytest.fixture(scope="module")
def sections(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("validation_quick")
    with Campaign(fmu_path, out / "runs", workers=2, progress=False) as campaign:
        result = {}
        for name, module in (("step_response", step_response), ("walk", walk)):
            result[name] = module.run(Context(fmu_path, out, campaign, quick=True))
        runs = campaign.runs
    report = write_report(out, list(result.values()), "# quick validation")
    return result, runs, report


def _check_section(section):
    assert isinstance(section, Section)
    assert section.main_table and all(len(row) == 3 for row in section.main_table)
    for f in section.figures:
        assert f.exists() and f.stat().st_size > 10_000, f
    assert "python -m" in section.markdown       # the command that repeats the runs


def test_sections_and_report(sections):
    result, runs, report = sections
    for s in result.values():
        _check_section(s)
    # quick step response: baseline + sagittal step; walk: stabilizer on + off
    assert runs == 4
    text = report.read_text()
    assert all(s.title in text for s in result.values())
    assert (report.parent / "report.json").exists()


def test_step_response_runs(sections):
    m = sections[0]["step_response"].metrics
    assert not any(m["fell"].values()), m["fell"]
    # The step run and the baseline are the same deterministic run up to the step: the
    # response (their difference) then contains the step's effect only.
    assert m["x"]["runs_identical_before_step"]


def test_identified_T_p_is_finite(sections):
    m = sections[0]["step_response"].metrics["x"]
    assert math.isfinite(m["T_p_s"]) and m["T_p_s"] > 0
    assert math.isfinite(m["rms_com_mm"]) and math.isfinite(m["rms_zmp_mm"])


# The two tests below check that the plant behaves as the paper's model of IV-B. On this plant
# it does not (see the step-response section of the report: the fit runs to its lower search
# bound and the model's deviation exceeds the response itself; the plant's ZMP does not follow
# p^{d*} with a lag but settles away from it, as the foot damping law of eq. 14 on a robot
# rigid on its position servos predicts). They are expected failures until that is resolved;
# strict, so that they report when it is.
KNOWN = pytest.mark.xfail(strict=True, reason="the PyBullet plant under eq. 24 is not the LIPM "
                          "with ZMP delay of eq. 22-23 (step-response section of the report)")


@KNOWN
def test_identified_T_p_is_physically_plausible(sections):
    """Lower bound: the control period dt (5 ms): the servos receive each command over one
    period, so a lag shorter than dt cannot be resolved from 5 ms samples, and a fit below it
    (or at the search bound) means the data do not determine T_p. Upper bound: the closed loop
    of eq. 22-24 with the paper's gains is unstable for T_p >= k_d / k_p = 127 ms (Routh), and
    the robot stood, so a T_p of the model describing it lies below that."""
    m = sections[0]["step_response"].metrics
    tp = m["x"]["T_p_s"]
    assert not m["x"]["T_p_at_search_bound"]
    assert m["dt_s"] <= tp < m["T_p_stability_limit_s"], tp


@KNOWN
def test_model_explains_the_response(sections):
    """The model with the identified T_p must explain most of the response: a residual RMS
    below half the RMS of the response itself means the model accounts for at least 3/4 of
    its mean square (R^2 >= 0.75), for the CoM and for the ZMP."""
    m = sections[0]["step_response"].metrics["x"]
    assert m["rms_com_mm"] < 0.5 * m["response_rms_com_mm"], m
    assert m["rms_zmp_mm"] < 0.5 * m["response_rms_zmp_mm"], m


def test_walk_section(sections):
    m = sections[0]["walk"].metrics
    on, off = m["stabilizer_on"], m["stabilizer_off"]
    assert m["steps"] == walk.STEPS_QUICK
    assert not on["fell"], on["fall_reason"]
    assert on["steps_completed"] == on["steps_planned"] == walk.STEPS_QUICK
    # The sole bounds (walk.sole_bounds_mm: the RMS ZMP error reaching half the sole polygon
    # would put the ZMP on the sole's edges on average; the CoM within half the lateral margin).
    b = m["bounds_mm"]
    for key in ("zmp", "com"):
        for a in "xy":
            assert on[f"rms_{key}_error_mm"][a] < b[f"{key}_{a}"], (key, a, on)
            assert on[f"max_{key}_error_mm"][a] >= on[f"rms_{key}_error_mm"][a]
    # The section reports the same numbers as the master's summary it ran on.
    s = sections[0]["walk"]
    row = [r for r in s.main_table if r[0].startswith("walk: ZMP tracking RMS")][0]
    assert row[1] == f"{on['rms_zmp_error_mm']['x']:.1f} / {on['rms_zmp_error_mm']['y']:.1f}"


def test_the_stabilizer_improves_tracking(sections):
    """What the stabilizer is for: with it, the realized CoM and ZMP follow the pattern more
    closely than with the pattern played open loop (RMS of the horizontal error)."""
    m = sections[0]["walk"].metrics
    on, off = m["stabilizer_on"], m["stabilizer_off"]
    for key in ("rms_zmp_error_mm", "rms_com_error_mm"):
        e_on = np.hypot(on[key]["x"], on[key]["y"])
        e_off = np.hypot(off[key]["x"], off[key]["y"])
        assert e_on < e_off, (key, e_on, e_off)
