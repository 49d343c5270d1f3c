"""Command line (python -m walking_pattern)."""
import json
import subprocess
import sys

import pytest

from walking_pattern.cli import build_parser, main
from walking_pattern.trace_file import read_trace

OPTIONS = ("--scenario", "--steps", "--step-length", "--period", "--ds-ratio", "--stand-start",
           "--stand-end", "--shift-time", "--turn-deg", "--zc", "--lift", "--zmp-interp",
           "--preview-time", "--dt", "--out")


def test_help_explains_every_option():
    result = subprocess.run([sys.executable, "-m", "walking_pattern", "--help"],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0
    for option in OPTIONS:
        assert option in result.stdout
    for action in build_parser()._actions:
        assert action.help, action.option_strings              # no option without a text
    for scenario in ("paper_walk", "outdoor_walk", "turn90", "stand", "step_in_place"):
        assert scenario in result.stdout


def test_writes_a_pattern_with_the_given_options(tmp_path, capsys):
    out = tmp_path / "walk.csv"
    code = main(["--scenario", "outdoor_walk", "--steps", "3", "--step-length", "0.15",
                 "--period", "1.0", "--ds-ratio", "0.25", "--zc", "0.78", "--lift", "0.03",
                 "--out", str(out)])
    assert code == 0
    pattern = read_trace(out)
    params = pattern.plan.params
    assert (params.n_steps, params.step_length, params.period, params.ds_ratio) == (3, 0.15, 1.0, 0.25)
    assert pattern.z_c == 0.78 and pattern.metadata["lift"] == 0.03
    assert max(pattern.soles[:, :, 2].max(axis=0)) == pytest.approx(0.03, rel=1e-3)
    sidecar = json.loads(out.with_suffix(".json").read_text())
    assert sidecar["metadata"]["scenario"] == "outdoor_walk"
    assert "wrote" in capsys.readouterr().out


def test_invalid_parameters_fail_with_a_message(tmp_path, capsys):
    assert main(["--ds-ratio", "1.5", "--out", str(tmp_path / "x.csv")]) == 2
    assert "ds_ratio" in capsys.readouterr().err
    assert not (tmp_path / "x.csv").exists()
