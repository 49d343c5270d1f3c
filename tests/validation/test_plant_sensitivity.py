"""The plant-sensitivity section's bisections over five start positions (validation/
plant_sensitivity.py, Campaign.bisect with Bisection.starts), without physics: a stand-in
campaign whose 'robot' walks a slope, a tile amplitude and a push up to thresholds that depend
on the plant, with one start position that always falls on tiles. The section must bracket each
threshold to its resolution, count a value walked at 4 of 5 starts, and report a plant that
falls on flat ground as failing every search at its lower end."""
import math

import pytest

from pybullet_host.disturbances import GaitPush
from pybullet_host.terrain import Slope, Tiles
from validation import plant_sensitivity as ps
from validation import push_recovery as pr
from validation.report import Context

from stand_in import StandInCampaign

# plant key -> (steepest slope deg, largest tile amplitude m, largest push N s); None: falls
# on flat ground
LIMITS = {("compliant", 0.5): (4.0, 0.005, 7.0), ("compliant", 1.0): (7.0, 0.009, 9.0),
          ("compliant", 2.0): (5.0, 0.004, 8.0), ("compliant", 5.0): None, ("rigid", 1.0): None}
BAD_TILE_SEED = 3       # this start falls on any tiles: 4 of 5 still walk


class StandIn(StandInCampaign):
    @staticmethod
    def summary(s):
        limits = LIMITS[(s.plant, s.bush_scale)]
        walks = limits is not None
        if walks and isinstance(s.terrain, Slope):
            walks = math.degrees(s.terrain.angle) <= limits[0]
        if walks and isinstance(s.terrain, Tiles):
            walks = s.terrain.amplitude <= limits[1] and s.terrain.seed != BAD_TILE_SEED
        if walks and s.pushes:
            p = s.pushes[0]
            assert isinstance(p, GaitPush) and p.step == pr.WALK_PUSH_STEP
            walks = p.force * p.duration <= limits[2]
        return {"fell": not walks, "steps_completed": s.steps if walks else 2,
                "steps_planned": s.steps, "fall_time": None if walks else 3.0,
                "rms_zmp_error_mm": {"x": 20.0, "y": 10.0}, "max_com_error_mm": {"x": 5.0}}


@pytest.fixture(scope="module")
def section(tmp_path_factory):
    out = tmp_path_factory.mktemp("sensitivity")
    c = StandIn(out / "runs")
    return ps.run(Context(out / "no.fmu", out, c)), c


def test_each_threshold_is_bracketed_to_its_resolution(section):
    sec, _ = section
    for key, _, profile, scale in ps.PLANTS:
        limits = LIMITS[(profile, scale)]
        for i, s in enumerate(ps.search_table()):
            r = sec.metrics[key][s.name]
            if limits is None:
                assert r["result"] is None and len(r["trials"]) == 1, (key, s.name)
                continue
            assert limits[i] - s.resolution <= r["result"] <= limits[i], (key, s.name, r)
            assert r["failed_at"] is not None and r["failed_at"] > limits[i]


def test_a_value_counts_when_four_of_five_starts_walk(section):
    sec, _ = section
    tiles = sec.metrics["bush_x1"]["tiles"]
    walked_levels = [f for f in tiles["fractions"] if f["value"] <= LIMITS[("compliant", 1.0)][1]]
    assert walked_levels and all(f["survived"] == 4 and f["starts"] == 5 for f in walked_levels)
    walked = {v for v, ok in tiles["trials"] if ok}
    assert len(walked_levels) >= 2 and all(f["value"] in walked for f in walked_levels)
    assert "4/5" in sec.markdown


def test_every_start_runs(section):
    _, c = section
    for k in range(5):
        assert f"sensitivity_bush_x1_slope_0_{k}" in c.names      # lo, every start position
        push_hi = ps.search_table()[2].hi
        assert f"sensitivity_bush_x1_push_{push_hi:g}_{k}" in c.names   # hi, every gait phase


def test_quick_mode_runs_one_start_per_value(tmp_path):
    """`python -m validation --quick --only plant_sensitivity`: the default and the rigid plant,
    the slope search's lower end and one value, one start each."""
    c = StandIn(tmp_path / "runs")
    sec = ps.run(Context(tmp_path / "no.fmu", tmp_path, c, quick=True))
    assert set(k for k in sec.metrics if k.startswith(("bush", "rigid"))) == set(ps.QUICK_PLANTS)
    slope = sec.metrics["bush_x1"]["slope"]
    assert [v for v, _ in slope["trials"]] == [0.0, ps.search_table()[0].resolution]
    assert sec.metrics["rigid"]["slope"]["result"] is None


def test_the_push_search_tries_values_of_the_push_sections_bisection():
    """The walking push's range is the push section's (HI_FACTOR x its capture-point bound),
    at every second of its 16 intervals, so the default plant's trials are that section's."""
    push = next(s for s in ps.search_table() if s.name == "push")
    hi, res = pr.bisection_range(pr.walking_push().bound, pr.LEVELS)
    assert push.hi == hi and push.hi >= pr.HI_FACTOR * pr.walking_push().bound
    assert math.isclose(push.resolution, 2 * res)
