"""What the co-simulation master, the trace and the validation code ask of a plant, whichever
physics engine simulates it (`pybullet_host.plant.Plant`, `mujoco_host.plant.Plant`).

A plant is one HRP-4C on one terrain, built from the model file and one
`plant_description.PlantDescription`; its clock is `time` (s), it takes joint references every
control period (`step`), gives the robot's sensors (`read_sensors`, a `sensors.SensorReading`
through the plant's sensor model) and the simulator's truth (`ground_truth`, a
`ground_truth.GroundTruth`: traces and validation only, never the controller).

The master's 5 ms loop takes both as vectors, written into its own buffers:
`read_sensor_vector` (the reading's groups concatenated, `SENSOR_VECTOR` order) and
`ground_truth_row` (the values of `ground_truth().to_trace()`, `TRUTH_COLUMNS` order). An
engine's plant computes both into a vector (`_ideal_into`, `_measure_row`), and the objects
are built from those vectors (`ideal_sensors`, `read_sensors` here; `GroundTruth.from_row`);
`sensor_vector_of_reading` and `truth_row_of_dict` are the same vectors through the objects,
the reference paths of the tests. A plant keeps `_step_count` (physics steps), and the caches
`_sensor_cache` (the reading of a step, so the sensor model advances once per step) and
`_truth_cache` (the GroundTruth of a step).
"""
from __future__ import annotations

import abc

import numpy as np

from .ground_truth import TRUTH_COLUMNS
from .sensors import GROUPS, SensorReading

ENGINES = ("pybullet", "mujoco")
# The sensor vector of `read_sensor_vector`: the SensorReading groups in this order
# (q 42, gyro 3, acc 3, ft_R 6, ft_L 6), 60 values.
SENSOR_VECTOR = tuple(GROUPS)
_ENDS = np.cumsum([GROUPS[g] for g in SENSOR_VECTOR])
SENSOR_SLICES = {g: slice(int(e - GROUPS[g]), int(e)) for g, e in zip(SENSOR_VECTOR, _ENDS)}
SENSOR_SIZE = int(_ENDS[-1])


def reading_of_vector(t: float, v: np.ndarray):
    """A `sensors.SensorReading` whose groups are views of the sensor vector `v`."""
    return SensorReading(t=t, **{g: v[sl] for g, sl in SENSOR_SLICES.items()})


class PlantInterface(abc.ABC):
    engine: str
    joint_names: tuple
    n_joints: int
    mass: float
    gravity: float
    physics_dt: float
    control_dt: float
    # Wall time (s) spent inside the engine's own step (stepSimulation, mj_step) since the
    # plant was made: the master's split of its physics phase into the engine and the plant's
    # own work around it (servos, bush, pushes, torque-limit repeats), where `make bench`
    # tells what a faster host could still gain.
    engine_seconds: float = 0.0

    @property
    @abc.abstractmethod
    def time(self) -> float:
        """s, plant time."""

    @abc.abstractmethod
    def stand(self, q=None, xy=(0.0, 0.0), yaw: float = 0.0, settle: float = 1.0,
              conform: str = "legs"):
        """Stand on the terrain (see `placement.stand`); returns the joint angles held."""

    @abc.abstractmethod
    def reset_base_pose(self, position, rpy, q, velocity=(0, 0, 0), angular_velocity=(0, 0, 0),
                        joint_velocities=None, t0: float = 0.0) -> None:
        """Start from a given state (BODY frame pose and velocity, joint angles)."""

    @property
    def q_ref(self) -> np.ndarray:
        """The servos' current reference: the last command, clipped to the joint limits (rad,
        model order)."""
        return self.servos.q_ref.copy()

    def _substeps(self, duration: float) -> int:
        n = int(round(duration / self.physics_dt))
        if n < 1 or abs(n * self.physics_dt - duration) > 1e-9 * max(1.0, duration):
            raise ValueError(f"duration {duration} is not a whole number of physics steps "
                             f"of {self.physics_dt} s")
        return n

    def step(self, q_cmd, duration: float | None = None) -> None:
        """Advance the physics by `duration` (s, default control_dt) while the servo references
        go linearly from the previous command to `q_cmd` (rad, 42, model order), reaching it
        at the end. References are clipped to the joint limits, as a servo layer does."""
        n = self._substeps(self.control_dt if duration is None else duration)
        q_cmd = np.asarray(q_cmd, float).reshape(-1)
        if q_cmd.shape != (self.n_joints,) or not np.all(np.isfinite(q_cmd)):
            raise ValueError(f"q_cmd must be {self.n_joints} finite joint angles")
        q_cmd = np.clip(q_cmd, self.joint_lower, self.joint_upper)
        self._run(q_cmd, n)

    def hold(self, duration: float) -> None:
        """Advance by `duration` (s) holding the current reference."""
        self._hold_steps(self._substeps(duration))

    def _hold_steps(self, n: int) -> None:
        c = self._substeps(self.control_dt)
        while n > 0:
            k = min(n, c)
            self._run(self.servos.q_ref, k)
            n -= k

    @abc.abstractmethod
    def _run(self, q_cmd: np.ndarray, n: int) -> None:
        """n physics steps with the servos interpolating to q_cmd (clipped, finite)."""

    sensor_model = None

    @abc.abstractmethod
    def _ideal_into(self, out: np.ndarray) -> None:
        """The ideal sensors now as one vector (SENSOR_VECTOR order) written into `out`."""

    def ideal_sensors(self):
        """The sensors without imperfections (the sensor model is not applied)."""
        v = np.empty(SENSOR_SIZE)
        self._ideal_into(v)
        return reading_of_vector(self.time, v)

    def read_sensors(self):
        """What the robot's sensors give now (see sensors.SensorReading for frames and units),
        through the sensor model if one is set. The model advances once per plant step: reading
        twice without stepping returns the same sample."""
        if self._sensor_cache is None or self._sensor_cache[0] != self._step_count:
            ideal = self.ideal_sensors()
            reading = self.sensor_model(ideal) if self.sensor_model is not None else ideal
            self._sensor_cache = (self._step_count, reading)
        return self._sensor_cache[1].copy()

    def read_sensor_vector(self, out: np.ndarray) -> np.ndarray:
        """`read_sensors()` as one vector written into `out` (SENSOR_SIZE values, the groups
        in SENSOR_VECTOR order); returns `out`. The same values and the same advance of the
        sensor model as `read_sensors()`; without a sensor model, no reading object."""
        if self.sensor_model is None:
            self._ideal_into(out)
            return out
        return self.sensor_vector_of_reading(out)

    def sensor_vector_of_reading(self, out: np.ndarray) -> np.ndarray:
        """`read_sensor_vector` through the `read_sensors()` object (the reference path)."""
        r = self.read_sensors()
        for g, sl in SENSOR_SLICES.items():
            out[sl] = getattr(r, g)
        return out

    @abc.abstractmethod
    def ground_truth(self, zmp_height: float | None = None):
        """Simulator truth now (a `ground_truth.GroundTruth`)."""

    @abc.abstractmethod
    def _measure_row(self, zmp_height: float | None, out: np.ndarray) -> None:
        """The truth row (`truth_columns` order) now, computed into `out`."""

    truth_columns = TRUTH_COLUMNS

    def ground_truth_row(self, out: np.ndarray, zmp_height: float | None = None) -> np.ndarray:
        """The values of `ground_truth(zmp_height).to_trace()` written into `out` (in
        `truth_columns` order), without a GroundTruth and its dict unless this step's
        GroundTruth is at hand; returns `out`."""
        cache = self._truth_cache
        if cache is not None and cache[0] == (self._step_count, zmp_height):
            return self.truth_row_of_dict(out, zmp_height)
        self._measure_row(zmp_height, out)
        return out

    def truth_row_of_dict(self, out: np.ndarray, zmp_height: float | None = None) -> np.ndarray:
        """`ground_truth_row` through `ground_truth().to_trace()` (the reference path)."""
        out[:] = list(self.ground_truth(zmp_height).to_trace().values())
        return out

    @abc.abstractmethod
    def fallen(self, min_height: float = 0.45, max_tilt: float = 0.5, truth=None) -> bool:
        """The robot fell (pelvis low or tilted, or a link other than the soles on the ground)."""

    @abc.abstractmethod
    def contacts(self) -> dict:
        """Loaded contact points with the terrain: link, point, force (on the robot), normal."""

    @abc.abstractmethod
    def bush_deflection(self) -> dict:
        """Per sole (z m, roll rad, pitch rad) of the bush; nan without bush."""

    @abc.abstractmethod
    def body_pose(self):
        """(position, R) of the BODY frame in the world."""

    @abc.abstractmethod
    def add_push(self, push):
        """Schedule a `disturbances.Push` (plant time)."""

    @abc.abstractmethod
    def scale_masses(self, factor: float) -> None:
        """Every link's mass and inertia x factor (before `stand()`)."""

    @abc.abstractmethod
    def close(self) -> None:
        """Release the engine."""

    def com(self):
        """Whole-body centre of mass (world, m)."""
        return self.ground_truth().com

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def plant_class(engine: str):
    """The Plant class of `engine` ("pybullet" or "mujoco")."""
    if engine == "pybullet":
        from .plant import Plant
        return Plant
    if engine == "mujoco":
        from mujoco_host.plant import Plant
        return Plant
    raise ValueError(f"unknown engine {engine!r}; one of {', '.join(ENGINES)}")
