"""Smoke test of `make bench`'s group 6 (bench/engines.py): both engines are measured, the
MuJoCo walk runs through the same master, and the report renders every figure. No timing is
asserted (figures, printed by `make bench`): only that they exist and are positive."""
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench import engines, report  # noqa: E402
from pybullet_host.master import RunSettings, run  # noqa: E402


def mj_ticks(en):
    return en["closed_loop"]["mujoco"]["ticks"]


def test_engines_group_measures_both_and_renders(fmu_path):
    # the PyBullet row is group 3's recording run: any closed-loop summary stands in for it
    pyb = run(RunSettings(scenario="stand", stand_start=0.1, stand_end=0.2, progress=False),
              fmu_path).summary
    en = engines.measure(fmu_path, 1, pyb, 0.005, physics_steps=20)
    for e in engines.ENGINES:
        ph = en["physics"][e]
        assert ph["engine_step_us"] > 0 and ph["plant_step_us"] > 0
        b = en["closed_loop"][e]
        assert b["ticks"] > 0 and math.isfinite(b["real_time_factor_loop"])
        assert 0 < b["host_fmu_share_of_loop"] < 1
        # the engine's own step is timed inside the physics phase, so it is part of it and
        # the loop cannot beat the limit the engine alone sets
        assert 0 < b["engine_us_per_period"] < b["per_period_us"]["physics"]
        assert b["host_fmu_share_of_loop"] < b["not_engine_share_of_loop"] < 1
        assert b["real_time_factor_loop"] < b["physics_bound_real_time_factor"]
    assert en["walked"]["pybullet"] and en["walked"]["mujoco"]
    # the MuJoCo walk ran on the plant's C parts, and again on their Python twins
    assert en["mujoco_native"] == "c"
    twin = en["closed_loop"][engines.PYTHON_TWIN]
    assert en["walked"][engines.PYTHON_TWIN] and twin["ticks"] == mj_ticks(en)
    text = report.render_text([report.engines_section(en)])
    assert engines.PYTHON_TWIN in text and "ran in C" in text
    assert "mujoco" in text and "pybullet" in text and "host + FMU" in text
    assert "physics-bound limit" in text
    # issue 11's closed-loop targets are evaluated from these figures, met or not
    keys = {t["key"]: t for t in report.evaluate_targets({"engines": en})}
    assert {"mujoco_rtf", "mujoco_share", "pybullet_rtf"} <= set(keys)
    mj = en["closed_loop"]["mujoco"]
    assert keys["mujoco_rtf"]["met"] == (mj["real_time_factor_loop"] >= 8.0)
    # a missed loop target gets a note naming the bound the engine's step sets
    notes = report.closing_notes({"engines": en}, list(keys.values()))
    for key, e in (("mujoco_rtf", "mujoco"), ("pybullet_rtf", "pybullet")):
        assert (not keys[key]["met"]) == any(n.startswith(f"- {e} loop: the engine's own step")
                                             for n in notes)
