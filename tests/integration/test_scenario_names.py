"""The run command line takes the pattern generator's scenario names as well as its own."""
import numpy as np
import pytest

from pybullet_host.master import RunSettings, make_pattern


@pytest.mark.parametrize("short, long", [("walk", "paper_walk"), ("outdoor", "outdoor_walk")])
def test_both_names_give_the_same_pattern(short, long):
    a = make_pattern(RunSettings(scenario=short, steps=2))
    b = make_pattern(RunSettings(scenario=long, steps=2))
    assert np.array_equal(a.com, b.com)


def test_unknown_scenario_is_named():
    with pytest.raises(ValueError, match="'jog'"):
        make_pattern(RunSettings(scenario="jog"))
