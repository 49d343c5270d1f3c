"""The push section's bisections (validation/push_recovery.py), without physics: a stand-in
campaign whose robot survives pushes up to known impulses, walking except at one gait phase
(0.7), so the walking push must be bracketed on 4 of its 5 phases, the standing ones on one run
per value."""
from validation import push_recovery as pr
from validation.report import Context

from stand_in import StandInCampaign


class PushStandIn(StandInCampaign):
    """Standing survives up to STAND_LIMIT N s; walking up to WALK_LIMIT (on) or 2 N s (off),
    except a push at phase 0.7, which always falls."""
    STAND_LIMIT, WALK_LIMIT = 13.0, 8.0

    @staticmethod
    def summary(s):
        impulse = sum(p.force * p.duration for p in s.pushes)
        if s.scenario == "stand":
            walks = impulse <= PushStandIn.STAND_LIMIT
        else:
            late = any(p.phase == 0.7 for p in s.pushes)
            walks = not late and impulse <= (PushStandIn.WALK_LIMIT if s.stabilizer else 2.0)
        steps = s.steps or 1
        return {"fell": not walks, "steps_completed": steps if walks else 0,
                "steps_planned": steps, "fall_time": None if walks else 3.0}


def test_walking_push_is_bracketed_over_five_gait_phases(tmp_path):
    c = PushStandIn(tmp_path / "runs")
    sec = pr.run(Context(tmp_path / "no.fmu", tmp_path, c))
    found = sec.metrics["bisections"]
    on, off = found["push_walk_side_on"], found["push_walk_side_off"]
    assert PushStandIn.WALK_LIMIT - on["resolution"] <= on["result"] <= PushStandIn.WALK_LIMIT
    assert 2.0 - off["resolution"] <= off["result"] <= 2.0
    assert all(f["starts"] == len(pr.WALK_PHASES) for f in on["fractions"])
    assert {f["survived"] for f in on["fractions"]} >= {4}          # 0.7 falls, 4 of 5 walk
    for k, phase in enumerate(pr.WALK_PHASES):
        assert f"push_walk_side_on_0_{k}" in c.names
    stand = found["push_stand_forward_on"]
    assert stand["fractions"] == []                     # one run per value standing
    assert (PushStandIn.STAND_LIMIT - stand["resolution"] <= stand["result"]
            <= PushStandIn.STAND_LIMIT)


def test_push_quick_mode_runs_one_phase(tmp_path):
    """`python -m validation --quick --only push_recovery`: the forward standing push and the
    walking push at the middle of the single support only."""
    c = PushStandIn(tmp_path / "runs")
    sec = pr.run(Context(tmp_path / "no.fmu", tmp_path, c, quick=True))
    assert set(sec.metrics["bisections"]) == {"push_stand_forward_on", "push_stand_forward_off",
                                              "push_walk_side_on", "push_walk_side_off"}
    assert all(n.count("_") == 4 for n in c.names if n.startswith("push_walk"))   # no phase index


def test_an_off_walk_that_falls_unpushed_is_said_so(tmp_path):
    """PyBullet's 3-step walk with the stabilizer off falls without a push: the finding names
    "off" (not both) and still gives the stabilizer's result against the bound."""
    class OffFalls(PushStandIn):
        @staticmethod
        def summary(s):
            out = PushStandIn.summary(s)
            if s.scenario != "stand" and not s.stabilizer:
                out.update(fell=True, steps_completed=0, fall_time=2.0)
            return out

    c = OffFalls(tmp_path / "runs")
    sec = pr.run(Context(tmp_path / "no.fmu", tmp_path, c))
    assert sec.metrics["bisections"]["push_walk_side_off"]["result"] is None
    line = next(x for x in sec.markdown.splitlines() if "unpushed run already fails" in x)
    assert "with the stabilizer off;" in line and "on survives" in line


class OffStandsMore(PushStandIn):
    """Standing, off survives up to 15 N s and on up to 13, except that on with a foot damping
    gain at least four times the default (a stiff ankle) survives what off does."""
    OFF_LIMIT, DEFAULT_D = 15.0, 60.0

    @staticmethod
    def summary(s):
        out = PushStandIn.summary(s)
        if s.scenario == "stand":
            impulse = sum(p.force * p.duration for p in s.pushes)
            stiff = any(v >= 4 * OffStandsMore.DEFAULT_D for k, v in s.fmu_parameters.items()
                        if k.startswith("foot_damping.D_"))
            limit = (OffStandsMore.OFF_LIMIT if not s.stabilizer or stiff
                     else PushStandIn.STAND_LIMIT)
            walks = impulse <= limit
            out.update(fell=not walks, steps_completed=1 if walks else 0,
                       fall_time=None if walks else 3.0)
        return out


def test_a_stiff_ankle_is_tried_where_off_stands_more(tmp_path, monkeypatch):
    """Where off survives more than on standing, on runs again at off's result and at off's
    first failure with the push axis's damping gain x STIFF_ANKLE_FACTOR (D_pitch forward and
    backward, D_roll sideways), and the finding says which of the two it survived."""
    from validation import step_response
    monkeypatch.setattr(step_response, "foot_damping_defaults",
                        lambda fmu: {"D_pitch": OffStandsMore.DEFAULT_D, "D_roll": 150.0,
                                     "T_support": 1.5})
    c = OffStandsMore(tmp_path / "runs")
    sec = pr.run(Context(tmp_path / "no.fmu", tmp_path, c))
    found = sec.metrics["bisections"]
    stiff = sec.metrics["stiff_ankle"]
    assert set(stiff) == {"stand_forward", "stand_backward", "stand_left", "stand_right"}
    fwd = stiff["stand_forward"]
    assert fwd["parameter"] == "foot_damping.D_pitch"
    assert fwd["value"] == pr.STIFF_ANKLE_FACTOR * OffStandsMore.DEFAULT_D
    assert stiff["stand_left"]["parameter"] == "foot_damping.D_roll"
    off = found["push_stand_forward_off"]
    assert [r["impulse_Ns"] for r in fwd["runs"]] == [off["result"], off["failed_at"]]
    assert [r["fell"] for r in fwd["runs"]] == [False, True]       # what off has, no more
    # (surviving off's result needs the gain raised: the stand-in's on falls there otherwise)
    assert [r["command"] for r in fwd["runs"]] == [
        f"cmd push_stand_forward_stiff_ankle_{r['impulse_Ns']:g}" for r in fwd["runs"]]
    line = next(x for x in sec.markdown.splitlines() if x.startswith("- stand_forward, with"))
    assert "gets on what off has, no more" in line


def test_no_stiff_ankle_runs_where_on_stands_as_much_as_off(tmp_path):
    c = PushStandIn(tmp_path / "runs")
    sec = pr.run(Context(tmp_path / "no.fmu", tmp_path, c))
    assert sec.metrics["stiff_ankle"] == {}
    assert not [n for n in c.names if "stiff_ankle" in n]
