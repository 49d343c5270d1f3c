"""The quick version of make validate's gaits section (validation/gaits.py), as `python -m
validation --quick --only gaits` runs it, on the MuJoCo plant (the section's code is the same
on either engine; MuJoCo runs it in a quarter of the time): the fastest and longest gait of the
grid, 0.3 m steps every 0.8 s (1.35 km/h, half again the paper's speed), 4 steps, stabilizer on
and off."""
import pytest

from validation import gaits, walk
from validation.campaign import Campaign
from validation.report import Context


@pytest.fixture(scope="module")
def section(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("gaits_quick")
    with Campaign(fmu_path, out / "runs", workers=2, progress=False,
                  engine="mujoco") as campaign:
        return gaits.run(Context(fmu_path, out, campaign, quick=True))


def test_the_fast_long_gait_walks_within_the_sole_bounds(section):
    (T, L), = gaits.QUICK_GAITS
    m = section.metrics["grid"][f"T{T:g}_L{L:g}"]
    on = m["on"]
    assert not on["fell"], on["fall_reason"]
    assert on["steps_completed"] == on["steps_planned"] == gaits.QUICK_STEPS
    # The walk section's bounds from the sole polygon (walk.sole_bounds_mm), on the FMU's
    # ground-frame measurement, which the section reports.
    b = walk.sole_bounds_mm()
    gf = m["ground_frame_on"]
    for key in ("zmp", "com"):
        for a in "xy":
            assert gf[f"rms_{key}_error_mm"][a] < b[f"{key}_{a}"], (key, a, gf)


def test_the_section_reports_its_runs(section):
    text = section.markdown
    assert text.count("python -m pybullet_host run --scenario walk") == 2
    assert "--period 0.8" in text and "--step-length 0.3" in text
    assert "--engine mujoco" in text
    (row,) = [r for r in section.main_table if r[0].startswith("gaits: periods")]
    assert row[1] == "1 of 1 gaits walk"
    assert "long_walk" not in section.metrics       # the 60-step walk is make validate's only
