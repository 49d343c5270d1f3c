"""The master's vector paths (issue 11, item 4) against the object paths they replace, on both
engines: `Plant.ground_truth_row` against `GroundTruth.to_trace()`, `Plant.read_sensor_vector`
against `read_sensors()`, and a short closed loop's whole trace through the engines' fast
paths against the same run through the plant interface's defaults (the per-tick objects),
bit for bit."""
import numpy as np
import pytest

from pybullet_host.disturbances import Push
from pybullet_host.ground_truth import TRUTH_COLUMNS
from pybullet_host.master import RunSettings, run
from pybullet_host.placement import bent_knee_pose
from pybullet_host.plant_interface import (SENSOR_SIZE, SENSOR_SLICES, PlantInterface,
                                           plant_class)
from pybullet_host.sensors import SensorModel

ENGINES = ("pybullet", "mujoco")


def same_bits(a, b):
    """Equal values, NaN where the other is NaN, and the same bits (so 0.0 is not -0.0)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    nan = np.isnan(a)
    return (a.shape == b.shape and np.array_equal(nan, np.isnan(b))
            and np.array_equal(np.where(nan, 0.0, a).view(np.uint64),
                               np.where(nan, 0.0, b).view(np.uint64)))


def dict_row(plant, zmp_height=None):
    plant._truth_cache = None
    truth = plant.ground_truth(zmp_height).to_trace()
    assert tuple(truth) == TRUTH_COLUMNS == tuple(plant.truth_columns)
    return np.array(list(truth.values()))


def vector_row(plant, zmp_height=None):
    plant._truth_cache = None
    out = np.full(len(TRUTH_COLUMNS), -1.0)
    assert plant.ground_truth_row(out, zmp_height) is out
    return out


def states(plant):
    """Standing, stepping in place with a push (contacts coming and going), airborne."""
    q0 = plant.q_ref
    yield "standing"
    plant.add_push(Push(force=80.0, direction=(0.3, 1.0, 0.0), start=plant.time + 0.01,
                        duration=0.05))
    lift = q0.copy()
    names = list(plant.joint_names)
    lift[names.index("R_KNEE_P")] += 0.3
    lift[names.index("R_HIP_P")] -= 0.15
    for k in range(30):
        plant.step(q0 + (lift - q0) * min(1.0, k / 10))
        if k % 6 == 5:
            yield f"stepping {k}"
    plant.reset_base_pose([0.0, 0.0, 3.0], (0.1, -0.2, 0.3), bent_knee_pose(plant.joint_names))
    plant.step(plant.q_ref)
    yield "airborne"


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("profile", ["compliant", "rigid"])
def test_truth_row_is_the_trace_dict(engine, profile):
    plant = plant_class(engine)(description=profile)
    try:
        plant.stand(settle=0.3)
        for label in states(plant):
            for h in (None, 0.0):
                assert same_bits(vector_row(plant, h), dict_row(plant, h)), (label, h)
            # a cached GroundTruth of this step is taken as it is
            plant.ground_truth()
            out = np.empty(len(TRUTH_COLUMNS))
            assert same_bits(plant.ground_truth_row(out), dict_row(plant)), label
        if profile == "rigid":
            assert np.isnan(vector_row(plant)[TRUTH_COLUMNS.index("truth.bush.R.z")])
        assert np.isnan(vector_row(plant)[TRUTH_COLUMNS.index("truth.zmp.x")])  # airborne
    finally:
        plant.close()


def reading_vector(r):
    return np.concatenate([getattr(r, g) for g in SENSOR_SLICES])


@pytest.mark.parametrize("engine", ENGINES)
def test_sensor_vector_is_the_reading(engine):
    plant = plant_class(engine)()
    noisy = plant_class(engine)(sensor_model=SensorModel(noise=0.01, delay={"q": 1}, seed=4))
    try:
        for pl in (plant, noisy):
            pl.stand(settle=0.2)
        for _ in range(5):
            for pl in (plant, noisy):
                pl.step(pl.q_ref)
            out = np.empty(SENSOR_SIZE)
            assert same_bits(plant.read_sensor_vector(out), reading_vector(plant.ideal_sensors()))
            assert same_bits(out, reading_vector(plant.read_sensors()))
            assert same_bits(out, plant.sensor_vector_of_reading(np.empty(SENSOR_SIZE)))
            # with a sensor model: one sample per step, whichever way it is read
            v = noisy.read_sensor_vector(np.empty(SENSOR_SIZE))
            assert same_bits(v, reading_vector(noisy.read_sensors()))
            assert same_bits(v, noisy.read_sensor_vector(np.empty(SENSOR_SIZE)))
    finally:
        plant.close()
        noisy.close()


@pytest.mark.parametrize("engine", ENGINES)
def test_closed_loop_trace_is_the_object_paths_trace(engine, fmu_path, monkeypatch):
    """One short walk with a push and sensor noise, through the engine's vector paths and
    through the interface's object paths: the same trace, every column, bit for bit."""
    def settings():
        return RunSettings(scenario="walk", steps=1, stand_start=0.3, stand_end=0.2,
                           engine=engine, progress=False,
                           pushes=[Push(force=40.0, direction=(0, 1, 0), start=0.6,
                                        duration=0.1)],
                           sensor_model=SensorModel(noise={"acc": 0.05}, seed=2))
    fast = run(settings(), fmu_path)
    Plant = plant_class(engine)
    monkeypatch.setattr(Plant, "ground_truth_row", PlantInterface.truth_row_of_dict)
    monkeypatch.setattr(Plant, "read_sensor_vector", PlantInterface.sensor_vector_of_reading)
    slow = run(settings(), fmu_path)
    assert fast.trace.columns == slow.trace.columns
    assert fast.trace.columns[-len(TRUTH_COLUMNS):] == list(TRUTH_COLUMNS)
    assert fast.trace.n == slow.trace.n > 100
    assert same_bits(fast.trace.data, slow.trace.data)
    no_truth = run(RunSettings(scenario="walk", steps=1, stand_start=0.3, stand_end=0.2,
                               engine=engine, progress=False, record_truth=False), fmu_path)
    assert not any(c.startswith("truth.") for c in no_truth.trace.columns)
