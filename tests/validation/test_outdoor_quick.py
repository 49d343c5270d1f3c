"""The quick version of make validate's outdoor section, as `python -m validation --quick
--only outdoor` runs it: the outdoor pattern (4 steps) on a 3 degree up-slope from x = 0.2 m,
stabilizer on and off. What the section computes and reports from the runs; the success
fractions over five start positions, the other terrain classes and the plant sensitivity are
make validate's."""
import pytest

from validation import outdoor
from validation.campaign import Campaign
from validation.report import Context, Section


@pytest.fixture(scope="module")
def section(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("outdoor_quick")
    with Campaign(fmu_path, out / "runs", workers=2, progress=False) as campaign:
        od = outdoor.run(Context(fmu_path, out, campaign, quick=True))
        runs = campaign.runs + campaign.reused
    return od, runs


def test_section_is_complete(section):
    od, runs = section
    assert isinstance(od, Section)
    assert od.main_table and all(len(row) == 3 for row in od.main_table)
    assert "python -m pybullet_host run" in od.markdown
    assert runs == 2                     # the up-slope, on and off, one start position
    assert od.figures
    for f in od.figures:
        assert f.exists() and f.stat().st_size > 10_000, f


def test_fractions_count_the_runs(section):
    od, _ = section
    m = od.metrics["classes"]["up3"]
    for tag in ("on", "off"):
        r = m[tag]
        assert r["trials"] == 1 and r["walked"] in (0, 1)
        assert 0.0 <= r["wilson"][0] <= r["walked"] / r["trials"] <= r["wilson"][1] <= 1.0
        assert (r["walked"] == 1) == (r["steps_walked"] == [outdoor.QUICK_STEPS]
                                     and not r["fell"][0])


def test_the_stabilizer_walks_the_short_up_slope_and_off_does_not(section):
    """The product's claim in its smallest form: 4 steps of the flat-ground outdoor pattern up
    a 3 degree slope that begins under the second step, stabilizer on, without a fall (make
    validate: 5/5 start positions over 10 steps); with the stabilizer off the compliant plant
    does not walk the outdoor pattern even on its flat start (it falls after 1-2 steps)."""
    od, _ = section
    m = od.metrics["classes"]["up3"]
    assert m["on"]["walked"] == 1, m["on"]
    assert m["off"]["walked"] == 0 and m["off"]["fell"] == [True], m["off"]


def test_a_robot_left_standing_has_not_walked():
    """A run that neither fell nor missed a step but whose CoM stayed behind the pattern's (the
    measured case: 1.71 m behind after walking 9 cm of 1.8 m) is not a success; a run within
    the bound (the 60-step walk's 94 mm of drift) is; a run without ground truth is judged by
    its steps alone. The per-start text marks the first 's', a fall 'x'."""
    base = {"fell": False, "steps_completed": 10, "steps_planned": 10}
    stood = dict(base, max_com_error_mm={"x": 1710.4, "y": 96.3})
    walked = dict(base, max_com_error_mm={"x": 93.7, "y": 40.0})
    fell = dict(base, fell=True, steps_completed=6, max_com_error_mm={"x": 300.0, "y": 9.0})
    assert not outdoor.walked_all(stood) and not outdoor.followed_pattern(stood)
    assert outdoor.walked_all(walked) and outdoor.walked_all(base)
    assert 1000 * outdoor.MAX_COM_ERROR_M > 93.7
    assert outdoor._walked_text([walked, stood, fell]) == "10 10s 6x"
