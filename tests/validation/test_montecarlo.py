"""The Monte Carlo campaign (validation/montecarlo.py, montecarlo_report.py): its samples are
reproducible, stay in their documented distributions' supports and repeat exactly through the
printed command; its report, on synthetic outcomes with known rates, counts what it should;
and `python -m validation montecarlo` runs end to end on a tiny campaign (one trial of a
one-step walk, on and off) and resumes from the run cache."""
import argparse
import json
import math
import shlex

import numpy as np
import pytest

from pybullet_host import cli
from pybullet_host.disturbances import GaitPush
from pybullet_host.terrain import Board, Slope, Tiles
from validation import montecarlo as mc
from validation import montecarlo_report as mr
from validation.campaign import command_line, settings_key

N = 300      # samples for the distribution checks (no run)


@pytest.fixture(scope="module")
def samples():
    return [mc.draw(i, 11) for i in range(N)]


def test_a_trial_is_the_same_sample_whatever_else_is_drawn(samples):
    assert settings_key(mc.draw(7, 11).on) == settings_key(samples[7].on)
    assert settings_key(mc.draw(7, 12).on) != settings_key(samples[7].on)
    assert len({settings_key(s.on) for s in samples}) == N


def test_leaving_a_group_out_keeps_the_other_draws(samples):
    only_terrain = [mc.draw(i, 11, groups=("terrain",)) for i in range(40)]
    for a, b in zip(only_terrain, samples):
        assert a.on.terrain == b.on.terrain and a.factors["terrain"] == b.factors["terrain"]
        assert (a.on.pushes, a.on.sensor_model, a.on.mass_scale, a.on.payloads) == \
            ([], None, 1.0, ())
        assert set(a.factors) <= {f.key for f in mc.FACTORS if f.group == "terrain"}


def test_samples_stay_in_their_distributions(samples):
    kinds = {s.factors["terrain"] for s in samples}
    assert kinds == set(mc.TERRAINS)
    for s in samples:
        f, on = s.factors, s.on
        for factor in mc.FACTORS:
            if factor.bounds and factor.key in f:
                lo, hi = factor.bounds
                assert lo <= f[factor.key] <= hi, (factor.key, f[factor.key])
        assert on.scenario == mc.SCENARIO and on.steps == mc.STEPS and on.stabilizer
        kind = f["terrain"]
        assert isinstance(on.terrain, {"flat": type(None), "slope": Slope, "tiles": Tiles,
                                       "board": Board}[kind])
        if kind == "slope":    # the hinge line crosses the path where the docstring says
            hinge_x = on.terrain.start / math.cos(on.terrain.direction)
            assert hinge_x == pytest.approx(mc.SLOPE_HINGE_X, abs=0.5e-3 / math.cos(math.pi / 3))
        assert 1 <= f["push_step"] <= mc.STEPS
        if f["push_Ns"] > 0:
            (p,) = on.pushes
            assert isinstance(p, GaitPush) and p.duration == mc.PUSH_DURATION
            assert p.force * p.duration == pytest.approx(f["push_Ns"])
        assert on.sensor_model.seed >= 0
        assert all(len(v) == (3 if g in ("gyro", "acc") else 6)
                   for g, v in on.sensor_model.bias.items())
    # The sensor biases are N(0, sigma) per axis: their sample spread is sigma to within the
    # sampling error of a standard deviation from N values (sigma / sqrt(2 N), 5 of them).
    gyro = np.array([s.on.sensor_model.bias.get("gyro", [0, 0, 0]) for s in samples]).ravel()
    assert np.std(gyro) == pytest.approx(0.003, abs=5 * 0.003 / math.sqrt(2 * gyro.size))


def test_every_command_repeats_its_run_exactly(samples):
    parser = argparse.ArgumentParser()
    cli._run_arguments(parser)
    for s in samples[:150]:
        for on in (True, False):
            settings = s.settings(on)
            words = shlex.split(command_line(settings))
            back = cli.settings_from(parser.parse_args(words[4:]))
            assert settings_key(back) == settings_key(settings), command_line(settings)


@pytest.mark.parametrize("kw, match", [({"groups": ("weather",)}, "unknown factor groups"),
                                       ({"steps": 0}, "at least 1 step"),
                                       ({"seed": -1}, "non-negative")])
def test_bad_draws_are_refused(kw, match):
    with pytest.raises(ValueError, match=match):
        mc.draw(0, kw.pop("seed", 0), **kw)


@pytest.mark.parametrize("argv", [["--trials", "0", "--seed", "1"],
                                  ["--trials", "2", "--seed", "1", "--steps", "0"],
                                  ["--trials", "2", "--seed", "1", "--factors", "weather"],
                                  ["--seed", "1"]])
def test_bad_command_lines_exit_2(argv, fmu_path, capsys):
    with pytest.raises(SystemExit) as e:
        mc.main(argv + ["--fmu", str(fmu_path)])
    assert e.value.code == 2


def _summary(walked: bool, steps_done: int = 0, fall: float = 3.0) -> dict:
    return {"fell": not walked, "steps_completed": mc.STEPS if walked else steps_done,
            "steps_planned": mc.STEPS, "fall_time": None if walked else fall}


def synthetic_trials(samples):
    """Known rule: with the stabilizer on the robot walks iff the push is below 5 N s; off it
    walks iff on and the terrain is flat. The failures' progress is set by the trial."""
    trials = []
    for s in samples:
        on = s.factors["push_Ns"] < 5.0
        off = on and s.factors["terrain"] == "flat"
        trials.append(mc.Trial(s, _summary(on, s.trial % mc.STEPS, 1.0 + s.trial / N),
                               _summary(off, 1), f"cmd on {s.trial}", f"cmd off {s.trial}"))
    return trials


def test_report_counts_known_outcomes(samples, tmp_path):
    trials = synthetic_trials(samples)
    a = mr.analyse(trials)
    walks_on = sum(s.factors["push_Ns"] < 5.0 for s in samples)
    walks_off = sum(s.factors["push_Ns"] < 5.0 and s.factors["terrain"] == "flat"
                    for s in samples)
    assert (a["on"].k, a["on"].n, a["off"].k) == (walks_on, N, walks_off)
    pc = a["paired"]
    assert (pc.both, pc.a_only, pc.b_only) == (walks_off, walks_on - walks_off, 0)
    assert pc.difference == pytest.approx((walks_on - walks_off) / N)
    # Push bins of 2.5 N s: below the 5 N s threshold every trial walks, above none.
    push = a["by_factor"]["push_Ns"]["on"]
    assert [(b.lo, b.hi) for b in push] == [(0.0, 2.5), (2.5, 5.0), (5.0, 7.5), (7.5, 10.0)]
    assert [b.rate.rate for b in push] == [1.0, 1.0, 0.0, 0.0]
    assert sum(b.rate.n for b in push) == N
    flat_off = a["by_terrain"]["flat"]["off"]
    assert flat_off.k == walks_off and a["by_terrain"]["slope"]["off"].k == 0
    # Worst failures: least progress first, then the earliest fall.
    worst = a["worst"]
    assert len(worst) == mr.WORST and all(not t.on_walked for t in worst)
    keys = [mr._progress(t.on) for t in worst]
    assert keys == sorted(keys) and keys[0][0] == 0.0

    meta = {"trials": N, "seed": 11, "steps": mc.STEPS, "scenario": mc.SCENARIO,
            "factors": list(mc.GROUPS), "campaign": "synthetic outcomes", "fmu": "x.fmu"}
    path = mr.write(tmp_path, trials, meta)
    text = path.read_text()
    assert f"| on | {walks_on}/{N} |" in text and f"| off | {walks_off}/{N} |" in text
    assert all(f"`cmd on {t.sample.trial}`" in text for t in worst)
    data = json.loads((tmp_path / "report.json").read_text())
    assert data["on"]["walked"] == walks_on and data["paired"]["off_only"] == 0
    rows = (tmp_path / "trials.csv").read_text().splitlines()
    assert len(rows) == N + 1
    assert (tmp_path / "success_by_factor.png").stat().st_size > 50_000


def test_montecarlo_command_end_to_end(fmu_path, tmp_path, cluster, capsys):
    argv = ["--trials", "1", "--seed", "3", "--steps", "1", "--fmu", str(fmu_path),
            "--out", str(tmp_path / "mc"), "--cache", str(tmp_path / "cache"),
            "--scheduler", cluster.scheduler_address]
    assert mc.main(argv) == 0
    out = capsys.readouterr().out
    assert "2 closed-loop runs executed, 0 reused from the run cache" in out
    assert "of it in the physics engine's own step" in out
    data = json.loads((tmp_path / "mc" / "report.json").read_text())
    assert data["on"]["n"] == data["off"]["n"] == 1
    row = (tmp_path / "mc" / "trials.csv").read_text().splitlines()[1].split(",")
    header = (tmp_path / "mc" / "trials.csv").read_text().splitlines()[0].split(",")
    record = dict(zip(header, row))
    assert int(record["on_walked"]) == data["on"]["walked"]
    assert int(record["off_walked"]) == data["off"]["walked"]
    text = (tmp_path / "mc" / "report.md").read_text()
    assert "python -m validation montecarlo --trials 1 --seed 3 --steps 1" in text
    # Again: every run comes from the cache, the report is the same.
    assert mc.main(argv) == 0
    again_out = capsys.readouterr().out
    assert "0 closed-loop runs executed, 2 reused" in again_out
    assert "physics engine" not in again_out       # nothing executed, no engine time to tell
    again = json.loads((tmp_path / "mc" / "report.json").read_text())
    assert {k: again[k] for k in ("on", "off", "paired")} == \
        {k: data[k] for k in ("on", "off", "paired")}
