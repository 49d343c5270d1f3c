"""The MuJoCo plant's C parts (mujoco_host/native.py: step_loop.c, truth_row.c) against their
Python twins, which are the reference.

- The step loop does the Python loop's operations in the same order, without fused
  multiply-adds (native.build_command), so the two give the same state bit for bit, also
  when the torque limit repeats steps and when a push hands periods to the Python loop.
- The truth row sums the contacts in another order than NumPy: its values agree with
  measure_row to a few ulps of the largest term summed (a sole's load, up to ~600 N in the
  settling here, over up to 12 contacts: 12 x 2.2e-16 x 600 N ~ 1.6e-12 N), and it has NaN
  where measure_row has.
"""
import os
import subprocess

import numpy as np
import pytest

from pybullet_host.disturbances import Push
from pybullet_host.ground_truth import TRUTH_COLUMNS

TRUTH_ATOL = 1e-11       # N, m, rad: about 6x the rounding bound of the docstring


@pytest.fixture(scope="module")
def native_lib():
    from mujoco_host import native
    lib, why = native.load()
    assert lib is not None, f"the MuJoCo plant's C library is not usable: {why} (make builds it)"
    return lib


def _pair():
    from mujoco_host.plant import Plant
    c, py = Plant(), Plant()
    py.use_python()
    assert (c.native, py.native) == ("c", "python")
    for pl in (c, py):
        pl.stand(settle=0.2)
    return c, py


def _count_repeats(monkeypatch):
    """Counts the steps the torque limit made the plant repeat (either loop)."""
    import mujoco_host.plant as mp
    seen = {"n": 0}
    original = mp.Plant._limit_repeats

    def counting(self, over):
        if over is not None:
            seen["n"] += 1
        return original(self, over)
    monkeypatch.setattr(mp.Plant, "_limit_repeats", counting)
    return seen


def test_the_c_step_loop_is_the_python_loop_bit_for_bit(native_lib, monkeypatch):
    c, py = _pair()
    repeats = _count_repeats(monkeypatch)
    q0 = c.q_ref
    chest = [k for k, n in enumerate(c.joint_names) if "CHEST" in n]
    for pl in (c, py):
        pl.add_push(Push(force=60.0, direction=(0.0, 1.0, 0.0), start=pl.time + 0.3,
                         duration=0.1))
    truth_c, truth_py = np.empty(len(TRUTH_COLUMNS)), np.empty(len(TRUTH_COLUMNS))
    for i in range(160):
        q = q0 + 0.02 * np.sin(0.05 * i + np.arange(c.n_joints))
        if i > 100:
            q[chest] += 0.3      # a step the servos' torque limit cuts (servos.py)
        for pl in (c, py):
            pl.step(q)
        # The truth reads the kinematics afresh (as the master does every period), which
        # changes what the next push sees: both plants do the same.
        c.ground_truth_row(truth_c)
        py.ground_truth_row(truth_py)
        assert np.array_equal(c.data.qpos, py.data.qpos), f"period {i}"
        assert np.array_equal(c.data.qvel, py.data.qvel), f"period {i}"
    assert repeats["n"] > 0, "the torque limit never engaged: the test misses its repeat path"
    assert c.engine_seconds > 0.0
    assert np.array_equal(c.servos.q_ref, py.servos.q_ref)
    assert np.array_equal(c.servos._target, py.servos._target)
    sc, sp = np.empty(60), np.empty(60)
    assert np.array_equal(c.read_sensor_vector(sc), py.read_sensor_vector(sp))
    c.close()
    py.close()


def test_the_c_truth_row_is_measure_row(native_lib):
    from mujoco_host.ground_truth import measure_row
    c, _ = _pair()
    q0 = c.q_ref
    cases = 0
    for i in range(60):
        c.step(q0 + 0.03 * np.sin(0.1 * i + np.arange(c.n_joints)))
        for h in (None, 0.0, 0.01):
            a, b = np.empty(len(TRUTH_COLUMNS)), np.empty(len(TRUTH_COLUMNS))
            c.ground_truth_row(a, h)
            measure_row(c, h, b)
            assert np.array_equal(np.isnan(a), np.isnan(b)), (i, h)
            ok = ~np.isnan(a)
            np.testing.assert_allclose(a[ok], b[ok], rtol=0, atol=TRUTH_ATOL,
                                       err_msg=f"period {i}, zmp height {h}")
            cases += 1
    # In the air: no contact, so no ZMP and no CoP (NaN in both rows).
    c.reset_base_pose((0.0, 0.0, 1.5), (0.0, 0.0, 0.0), q0)
    c.step(q0)
    a, b = np.empty(len(TRUTH_COLUMNS)), np.empty(len(TRUTH_COLUMNS))
    c.ground_truth_row(a)
    measure_row(c, None, b)
    assert np.isnan(a[16:19]).all() and np.array_equal(np.isnan(a), np.isnan(b))
    ok = ~np.isnan(a)
    np.testing.assert_allclose(a[ok], b[ok], rtol=0, atol=TRUTH_ATOL)
    assert cases == 180
    c.close()


def test_the_master_says_which_code_stepped_the_plant(native_lib, fmu_path):
    from pybullet_host.master import RunSettings, run
    s = RunSettings(scenario="stand", engine="mujoco", progress=False, stand_start=0.1,
                    stand_end=0.1)
    assert run(s, fmu_path).summary["plant_native"] == "c"


def test_load_says_why_it_cannot_use_the_library(tmp_path, monkeypatch):
    from mujoco_host import native
    monkeypatch.setenv("HRP4C_MUJOCO_NATIVE", "off")
    assert native.load() == (None, "switched off (HRP4C_MUJOCO_NATIVE=off)")
    missing = tmp_path / "none.so"
    monkeypatch.setenv("HRP4C_MUJOCO_NATIVE", str(missing))
    lib, why = native.load()
    assert lib is None and str(missing) in why and "make" in why
    # A library of another MuJoCo's headers is refused (its struct layouts would be wrong).
    src, other = tmp_path / "other.c", tmp_path / "other.so"
    src.write_text("int native_header_version(void) { return 1; }\n")
    subprocess.run([os.environ.get("CC", "gcc"), "-shared", "-fPIC", "-o", str(other),
                    str(src)], check=True)
    monkeypatch.setenv("HRP4C_MUJOCO_NATIVE", str(other))
    lib, why = native.load()
    assert lib is None and "built for MuJoCo 1" in why and "rebuild" in why
    monkeypatch.setenv("HRP4C_MUJOCO_NATIVE", "off")
    from mujoco_host.plant import Plant
    pl = Plant()
    assert pl.native == "python" and "off" in pl.native_why
    pl.close()
