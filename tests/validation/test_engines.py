"""The engines' side-by-side table (validation/engines.py): which figures each section
contributes, and when a difference between the engines counts as a disagreement (each kind by
its own resolution). Synthetic metrics in the sections' own layout; the closed-loop version
runs in test_validation_quick.py."""
import pytest

from validation import engines
from validation.engines import Figure, compare, comparison_rows, figures_of


def _walk_metrics(on_steps, zmp):
    run = {"steps_planned": 20, "steps_completed": on_steps,
           "rms_zmp_error_mm": {"x": 30.0, "y": 30.0}, "rms_com_error_mm": {"x": 3.0, "y": 3.0}}
    off = dict(run, steps_completed=3)
    return {"stabilizer_on": run, "stabilizer_off": off,
            "ground_frame_on": {"rms_zmp_error_mm": {"x": zmp, "y": zmp},
                                "rms_com_error_mm": {"x": 1.0, "y": 2.0}}}


def test_walk_figures_use_the_ground_frame_when_the_section_gives_it():
    figs = {f.quantity: f for f in figures_of("walk", _walk_metrics(20, 12.0))}
    assert figs["paper walk, stabilizer on: steps walked of 20"].value == 20
    assert figs["paper walk, stabilizer off: steps walked of 20"].value == 3
    assert figs["paper walk, ZMP RMS ground frame, x (mm)"].value == 12.0
    assert figs["paper walk, CoM RMS ground frame, y (mm)"].value == 2.0
    assert not any("world" in q for q in figs)


def test_turn_figures_fall_back_to_the_world_frame():
    m = _walk_metrics(8, 0.0)
    del m["ground_frame_on"]
    figs = {f.quantity: f for f in figures_of("turn", m)}
    assert figs["turn 90 deg, ZMP RMS world, x (mm)"].value == 30.0


def test_outdoor_and_push_figures():
    od = {"classes": {"up3": {"on": {"fell": [False, True, False]},
                              "off": {"fell": [True, True, True]}},
                      "up6": {"on": {"fell": [False, False, False]}}}}
    figs = {f.quantity: f for f in figures_of("outdoor", od)}
    assert figs["outdoor up3, stabilizer on: starts walked"].value == [True, False, True]
    assert "outdoor up6, stabilizer off: starts walked" not in figs    # a class without off
    push = {"bisections": {"push_stand_left_on": {"result": 20.0, "resolution": 2.5}}}
    (f,) = figures_of("push_recovery", push)
    assert (f.quantity, f.value, f.resolution) == ("largest push, stand_left_on (N s)", 20.0, 2.5)


def test_step_response_figures():
    m = {"x": {"T_p_s": 0.004, "rms_com_mm": 0.5, "response_rms_com_mm": 5.0}}
    figs = {f.quantity: f for f in figures_of("step_response", m)}
    assert figs["step response x: identified T_p"].resolution == engines.CONTROL_PERIOD
    assert figs["step response x: fit residual / response RMS, CoM (%)"].value == \
        pytest.approx(10.0)


def _f(kind, value, resolution=0.0):
    return Figure("s", "q", kind, value, resolution)


def test_counts_disagree_on_any_difference():
    assert compare(_f("count", 20), _f("count", 20)) == ("+0", False)
    assert compare(_f("count", 20), _f("count", 19)) == ("-1", True)


def test_fractions_are_compared_start_by_start():
    # Same number walked, different starts: still a disagreement (the terrains are paired).
    text, dis = compare(_f("fraction", [True, False, True]), _f("fraction", [False, True, True]))
    assert dis and "1 start(s) walk on mujoco only, 1 on pybullet only" in text
    assert compare(_f("fraction", [True] * 5), _f("fraction", [True] * 5)) == ("same starts",
                                                                                False)
    # Five discordant starts of five in one direction: the exact McNemar p = 2 / 2^5.
    text, dis = compare(_f("fraction", [True] * 5), _f("fraction", [False] * 5))
    assert dis and "p = 0.06" in text
    with pytest.raises(ValueError):
        compare(_f("fraction", [True] * 5), _f("fraction", [True] * 4))


def test_impulses_disagree_beyond_the_bisection_resolution():
    assert not compare(_f("impulse", 20.0, 2.5), _f("impulse", 22.5, 2.5))[1]
    assert compare(_f("impulse", 20.0, 2.5), _f("impulse", 22.6, 2.5))[1]
    assert compare(_f("impulse", None, 2.5), _f("impulse", None, 2.5)) == \
        ("both fail at the lower end", False)
    assert compare(_f("impulse", None, 2.5), _f("impulse", 5.0, 2.5))[1]


def test_delays_disagree_beyond_one_control_period():
    assert not compare(_f("delay", 0.002, 0.005), _f("delay", 0.007, 0.005))[1]
    assert compare(_f("delay", 0.002, 0.005), _f("delay", 0.0071, 0.005))[1]


def test_rms_figures_use_the_stated_ratio_band_above_the_floor():
    lo, hi = engines.RATIO_BAND
    floor = engines.RMS_FLOOR_MM
    assert not compare(_f("rms", 10.0, floor), _f("rms", 10.0 * hi - 1e-9, floor))[1]
    assert compare(_f("rms", 10.0, floor), _f("rms", 10.0 * hi + 1e-6, floor))[1]
    assert compare(_f("rms", 10.0, floor), _f("rms", 10.0 * lo - 1e-6, floor))[1]
    # A ratio of 2 on a 1 mm figure is a 1 mm difference: below the floor, not reported.
    assert not compare(_f("rms", 1.0, floor), _f("rms", 2.0, floor))[1]
    assert compare(_f("rms", 1.0, floor), _f("rms", 3.01, floor))[1]


def test_rows_follow_the_reference_and_mark_missing_figures():
    a = [Figure("walk", "w", "count", 20), Figure("walk", "only ref", "count", 1)]
    b = [Figure("walk", "w", "count", 18), Figure("turn", "only other", "count", 2)]
    rows = comparison_rows({"pybullet": a, "mujoco": b})
    assert [r[1] for r in rows] == ["w", "only ref", "only other"]
    assert rows[0][2:] == ("20", "18", "-2", True)
    assert rows[1][3:] == ("n/a", "not on both engines", False)
    assert rows[2][0] == "turn"
