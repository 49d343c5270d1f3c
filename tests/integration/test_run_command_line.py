"""The command that validation prints for a run (campaign.command_line) reads back, through the
run command line, as the same settings: timed parameter changes and standing times included."""
import argparse
import shlex

import pytest

from pybullet_host import cli
from pybullet_host.master import RunSettings
from validation.campaign import command_line, settings_key


def parse(command: str) -> RunSettings:
    words = shlex.split(command)
    assert words[:4] == ["python", "-m", "pybullet_host", "run"]
    p = argparse.ArgumentParser()
    cli._run_arguments(p)
    return cli.settings_from(p.parse_args(words[4:]))


def test_step_response_run_reads_back():
    s = RunSettings(scenario="stand", stand_start=2.0, stand_end=3.1,
                    fmu_parameters={"lipm.mode": 1, "lipm.k_p": -2.67},
                    parameter_schedule=((2.0, {"lipm.p_aux.x": 0.02}),))
    back = parse(command_line(s, "x"))
    assert back.parameter_schedule == ((2.0, {"lipm.p_aux.x": 0.02}),)
    assert (back.stand_start, back.stand_end) == (2.0, 3.1)
    assert settings_key(back) == settings_key(s)


def test_a_stiff_plant_run_reads_back_with_its_physics_step():
    """The plant-sensitivity runs of a stiff bush run at a shorter physics step: the printed
    command carries it (and the default 1 ms is left out)."""
    s = RunSettings(scenario="outdoor", steps=10, bush_scale=5.0, physics_dt=5e-4)
    text = command_line(s, "x")
    assert "--bush-scale 5 --physics-dt 0.0005" in text
    assert settings_key(parse(text)) == settings_key(s)
    assert "--physics-dt" not in command_line(RunSettings(), "x")


def test_a_run_with_every_joint_servoed_reads_back():
    """PyBullet's locked joints are the default; a run with a motor on every joint says so."""
    s = RunSettings(scenario="walk", steps=4, lock_still_joints=False)
    text = command_line(s, "x")
    assert "--servo-every-joint" in text
    assert settings_key(parse(text)) == settings_key(s)
    assert "--servo-every-joint" not in command_line(RunSettings(), "x")
    assert parse(command_line(RunSettings(), "x")).lock_still_joints


@pytest.mark.parametrize("text", ["lipm.p_aux.x=0.02", "x:lipm.p_aux.x=0.02", "2:lipm.p_aux.x"])
def test_param_at_needs_a_time_and_an_assignment(text):
    with pytest.raises(argparse.ArgumentTypeError, match="--param"):
        cli.parse_param_at(text)


def test_unknown_scheduled_parameter_is_named(fmu_path):
    from pybullet_host.master import run
    s = RunSettings(scenario="stand", stand_start=0.1, stand_end=0.1,
                    parameter_schedule=((0.05, {"lipm.no_such": 1.0}),), progress=False)
    with pytest.raises(KeyError, match="lipm.no_such"):
        run(s, fmu_path)
