"""Campaign.bisect's search and the settings key of its memo, without PyBullet: a campaign
whose runs are a stand-in that 'falls' above a known threshold."""
import math

import pytest

from pybullet_host.master import RunSettings
from validation.campaign import Bisection, Campaign, Job, Outcome, settings_key

THRESHOLD = 1.37


class StandIn(Campaign):
    def __init__(self, out_dir, engine=None):
        super().__init__("no.fmu", out_dir, engine=engine)
        self.batches = []

    def run(self, jobs, desc="runs"):
        self.batches.append([j.name for j in jobs])
        return {j.name: Outcome(j.name, {"fell": j.settings.mass_scale > THRESHOLD}, None, "")
                for j in jobs}


def search(name, lo, hi, resolution=0.01):
    return Bisection(name, lambda v: Job("any", RunSettings(mass_scale=v)), lo, hi, resolution)


def test_bisection_brackets_the_threshold_to_the_resolution(tmp_path):
    c = StandIn(tmp_path)
    ok, too_high, hopeless = search("ok", 1.0, 2.0), search("top", 1.0, 1.2), search("no", 1.5, 2.0)
    c.bisect([ok, too_high, hopeless])
    assert THRESHOLD - 0.01 <= ok.result() <= THRESHOLD
    assert [v for v, _, _ in ok.trials[:2]] == [1.0, 2.0]
    n_halvings = math.ceil(math.log2((2.0 - 1.0) / 0.01))
    assert len(ok.trials) == 2 + n_halvings
    assert too_high.result() == 1.2 and len(too_high.trials) == 2    # hi survives: done
    assert hopeless.result() is None and len(hopeless.trials) == 1   # lo fails: done
    # Side by side: the first round holds the first trial of every search, named by value.
    assert c.batches[0] == ["ok_1", "top_1", "no_1.5"]
    assert set(ok.commands) == {v for v, _, _ in ok.trials}


def test_bisection_commands_name_the_campaigns_engine(tmp_path):
    """A trial runs on the campaign's engine whatever its settings say: so does its command."""
    b = search("ok", 1.0, 2.0, resolution=0.5)
    StandIn(tmp_path, engine="mujoco").bisect([b])
    assert b.commands and all("--engine mujoco" in c for c in b.commands.values())


def test_settings_key_ignores_display_only():
    a = RunSettings(scenario="walk", steps=4, progress=True)
    assert settings_key(a) == settings_key(RunSettings(scenario="walk", steps=4, progress=False))
    assert settings_key(a) != settings_key(RunSettings(scenario="walk", steps=5))
    assert settings_key(a) != settings_key(RunSettings(scenario="walk", steps=4, mass_scale=1.1))


def test_bisection_checks_its_start_settings():
    """starts >= 1 and 1 <= needed <= starts, said at construction rather than in a campaign."""
    with pytest.raises(ValueError, match="needed"):
        Bisection("b", lambda v, k: Job("", None), 0.0, 1.0, 0.1, starts=5, needed=6)
    with pytest.raises(ValueError, match="starts"):
        Bisection("b", lambda v, k: Job("", None), 0.0, 1.0, 0.1, starts=0)
