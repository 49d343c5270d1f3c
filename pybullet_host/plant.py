"""The PyBullet HRP-4C plant: what the stabilizer FMU is co-simulated against.

One `Plant` is one robot on one terrain in its own PyBullet client: joint position servos fed
every control period, the sensors a real HRP-4C has (`read_sensors()`), and simulator ground
truth for traces and validation only (`ground_truth()`), never for the controller.

What is simulated is the model file plus one plant description (`plant_description.py`, every
figure with its source; profiles `compliant`, the default, and `rigid`):
- the multibody (`plant_model.py`): the model file's links and joints, the foot bush between
  each ankle F/T sensor and its sole plate, the sole's contact shape, payloads, and the joints
  a run locks (`locked_joints`: those the pattern holds still, fixed at their reference);
- the servos (`servos.py`), the bush's spring-dampers (`foot_compliance.py`), the sole contact
  (`contact.py`), the terrain (`terrain.py`), pushes (`disturbances.py`), sensor imperfections
  (`sensors.py`), ground truth (`ground_truth.py`), the standing placement (`placement.py`).

Physics choices (figures measured on this 2-core machine): gravity -9.81,
`URDF_USE_INERTIA_FROM_FILE` (the file's tensors are positive definite), no link damping
(PyBullet's default 0.04 would be a fake air drag), no `URDF_MERGE_FIXED_LINKS` (it would
delete the sensor links and with them the F/T sensor joints), self-collision off.
"""
from __future__ import annotations

import dataclasses
import math
import os
from time import perf_counter

import numpy as np
import pybullet as p

from robot_model import URDF_PATH, load_model

from . import placement
from .contact import configure_sole, loaded_contacts
from .disturbances import Disturbances, Push
from .foot_compliance import FootBush
from .ground_truth import GroundTruth, measure, measure_row
from .plant_description import PlantDescription, plant_description
from .plant_interface import SENSOR_SLICES, PlantInterface
from .plant_model import FT_JOINT, Payload, build_plant_model
from .rotations import (cross, matrix_from_rpy, matrix_of_quaternion, quaternion_of_matrix,
                        rotation_vector, rpy_from_matrix)
from .sensors import SensorModel
from .servos import PositionServos
from .terrain import Flat, Terrain

GRAVITY = 9.81
CONTROL_DT = 0.005
IMU_LINK = "IMU_LINK"
CHEST_LINK = "CHEST_Y_LINK"
BASE_LINK = "BODY"

bent_knee_pose = placement.bent_knee_pose
__all__ = ["Plant", "GroundTruth", "Payload", "bent_knee_pose", "matrix_from_rpy",
           "rpy_from_matrix", "rotation_vector"]


def _overridden(d: PlantDescription, physics_dt, solver_iterations, contact_stiffness,
                contact_damping, friction, position_gain, velocity_gain,
                velocity_feedforward) -> PlantDescription:
    """The description with single figures replaced (keyword arguments of Plant)."""
    def pick(new, old):
        return old if new is None else type(old)(new)
    physics = dataclasses.replace(d.physics, dt=pick(physics_dt, d.physics.dt),
                                  solver_iterations=pick(solver_iterations,
                                                         d.physics.solver_iterations))
    sole = dataclasses.replace(d.sole, stiffness=pick(contact_stiffness, d.sole.stiffness),
                               damping=pick(contact_damping, d.sole.damping),
                               lateral_friction=pick(friction, d.sole.lateral_friction))
    servos = dataclasses.replace(
        d.servos, position_gain=pick(position_gain, d.servos.position_gain),
        velocity_gain=pick(velocity_gain, d.servos.velocity_gain),
        velocity_feedforward=pick(velocity_feedforward, d.servos.velocity_feedforward))
    return dataclasses.replace(d, physics=physics, sole=sole, servos=servos)


class Plant(PlantInterface):
    """HRP-4C in PyBullet.

    Parameters (SI units):
      terrain            : a `terrain.Terrain` (default `Flat()`)
      description        : a `PlantDescription` or a profile name (default "compliant")
      gui                : open the PyBullet GUI instead of DIRECT
      physics_dt, solver_iterations, contact_stiffness, contact_damping (per contact point),
      friction (lateral), position_gain, velocity_gain, velocity_feedforward :
                           single figures of the description replaced
      sensor_model       : a `sensors.SensorModel` applied by `read_sensors()` (default none)
      disturbances       : a `disturbances.Disturbances` schedule (default empty)
      payloads           : `plant_model.Payload`s fixed to links (loads the FMU is not told of)
      ground_region      : (x_min, x_max, y_min, y_max) m that the terrain must cover (default:
                           the terrain's own extent)
      control_dt         : s, default duration of `step()`
      urdf_path          : the model file (default robot_model/hrp4c.urdf)
      locked_joints      : {joint name: angle} of servo joints simulated as fixed at that angle
                           (`plant_description.locked_joints_of`: lockable joints the pattern
                           holds still); their encoders read that angle, their commands are
                           not followed (`locked_command_deviation` says by how much they
                           differed)
    """

    engine = "pybullet"

    def __init__(self, terrain: Terrain | None = None, *,
                 description: PlantDescription | str = "compliant", gui: bool = False,
                 physics_dt: float | None = None, solver_iterations: int | None = None,
                 contact_stiffness: float | None = None, contact_damping: float | None = None,
                 friction: float | None = None, position_gain: float | None = None,
                 velocity_gain: float | None = None, velocity_feedforward: bool | None = None,
                 sensor_model: SensorModel | None = None,
                 disturbances: Disturbances | None = None, payloads=(),
                 ground_region=None, control_dt: float = CONTROL_DT, urdf_path=None,
                 gravity: float = GRAVITY, locked_joints: dict | None = None):
        d = plant_description(description) if isinstance(description, str) else description
        self.description = _overridden(d, physics_dt, solver_iterations, contact_stiffness,
                                       contact_damping, friction, position_gain, velocity_gain,
                                       velocity_feedforward)
        self.model_path = str(urdf_path or URDF_PATH)
        self.gui = gui
        self.physics_dt = float(self.description.physics.dt)
        self.control_dt = float(control_dt)
        self.gravity = float(gravity)
        self._gravity_vector = np.array([0.0, 0.0, -self.gravity])
        self.solver_iterations = int(self.description.physics.solver_iterations)
        self.sensor_model = sensor_model
        self.disturbances = disturbances if disturbances is not None else Disturbances()
        self.terrain = terrain if terrain is not None else Flat()
        self.payloads = tuple(payloads)

        self.cid = p.connect(p.GUI if gui else p.DIRECT)
        if self.cid < 0:
            raise RuntimeError("cannot connect to PyBullet")
        cid = self.cid
        if gui:
            p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0, physicsClientId=cid)
        p.resetSimulation(physicsClientId=cid)
        p.setGravity(0, 0, -self.gravity, physicsClientId=cid)
        p.setPhysicsEngineParameter(fixedTimeStep=self.physics_dt, numSubSteps=0,
                                    numSolverIterations=self.solver_iterations,
                                    jointFeedbackMode=p.JOINT_FEEDBACK_IN_JOINT_FRAME,
                                    physicsClientId=cid)
        self.terrain_ids = list(self.terrain.build(cid, region=ground_region))

        self.plant_model = build_plant_model(self.description, self.payloads, self.model_path,
                                             physics_dt=self.physics_dt, locked=locked_joints)
        path = self.plant_model.write()
        try:
            self.robot = p.loadURDF(path, [0, 0, 1], flags=p.URDF_USE_INERTIA_FROM_FILE,
                                    physicsClientId=cid)
        finally:
            os.unlink(path)
        self._index_model()

        self._step_count = 0
        self._sensor_cache = None
        self._truth_cache = None
        # A usable state from the start: standing at the bent-knee pose, not yet settled.
        try:
            self.stand(settle=0.0)
        except ValueError:  # the legs cannot reach this terrain: stand as built
            self.stand(settle=0.0, conform="none")

    # --- model indexing ---------------------------------------------------------------------

    def _index_model(self) -> None:
        cid, rob, pm = self.cid, self.robot, self.plant_model
        model = load_model(self.model_path)
        by_name = {}
        link_index = {p.getBodyInfo(rob, physicsClientId=cid)[0].decode(): -1}
        infos = [p.getJointInfo(rob, j, physicsClientId=cid)
                 for j in range(p.getNumJoints(rob, physicsClientId=cid))]
        for info in infos:
            by_name[info[1].decode()] = info
            link_index[info[12].decode()] = info[0]
        self.link_index = link_index
        self.joint_names = tuple(pm.joint_names)
        self.n_joints = len(self.joint_names)
        self._joint_idx = [by_name[n][0] for n in self.joint_names]
        # Limits from the model file (a locked joint's PyBullet joint is fixed: it has none).
        self.joint_lower = np.array(model.lower, float)
        self.joint_upper = np.array(model.upper, float)
        self.joint_effort = np.array([model.joints[n].effort for n in self.joint_names], float)
        # Servoed joints (model positions, PyBullet indices) and the locked ones' angles.
        locked = pm.locked
        self.locked_joints = dict(locked)
        self._servo_pos = np.array([k for k, n in enumerate(self.joint_names) if n not in locked],
                                   dtype=int)
        self._servo_idx = [self._joint_idx[k] for k in self._servo_pos]
        self._locked_pos = np.array([k for k, n in enumerate(self.joint_names) if n in locked],
                                    dtype=int)
        self._locked_q = np.array([locked.get(n, 0.0) for n in self.joint_names])
        self._locked_angles = self._locked_q[self._locked_pos]
        self.locked_command_deviation = 0.0
        self._ft_idx = {s: by_name[j][0] for s, j in pm.ft_joint.items()}
        self._ft_link_idx = {s: link_index[n] for s, n in pm.ft_link.items()}
        self._contact_idx = {s: link_index[n] for s, n in pm.contact_link.items()}
        # The IMU's mounting on the BODY (its fixed joint), in the BODY URDF frame, from the
        # model file (PyBullet's joint frames are relative to the parent's inertial frame).
        mount = [j for j in model.joints.values() if j.child == IMU_LINK]
        if len(mount) != 1 or mount[0].type != "fixed" or mount[0].parent != BASE_LINK:
            raise ValueError(f"{IMU_LINK} must be fixed to {BASE_LINK} in {self.model_path}")
        self._imu_mount_p = np.array(mount[0].origin_xyz, float)
        self._imu_mount_R = matrix_from_rpy(mount[0].origin_rpy)
        self._chest_idx = link_index[CHEST_LINK]
        # One getJointStates call reads encoders and both F/T sensors.
        self._state_idx = self._servo_idx + [self._ft_idx["R"], self._ft_idx["L"]]
        self._sole_box = placement.sole_boxes(self.model_path)
        # Leg joints (model positions) of each sole: the servo joints on its chain to BODY.
        parent = {info[0]: info[16] for info in infos}
        self._leg_joints = {}
        for side, l in self._ft_link_idx.items():
            chain = []
            j = l
            while j != -1:
                if j in self._joint_idx:
                    chain.append(self._joint_idx.index(j))
                j = parent[j]
            self._leg_joints[side] = np.array(sorted(chain))

        all_links = list(range(-1, len(infos)))
        self._links = all_links[1:]
        self._mass = np.array([p.getDynamicsInfo(rob, l, physicsClientId=cid)[0] for l in all_links])
        self.mass = float(self._mass.sum())
        sole = self.description.sole
        for l in all_links:
            p.changeDynamics(rob, l, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                             lateralFriction=sole.lateral_friction, physicsClientId=cid)
        for s, l in self._contact_idx.items():
            configure_sole(cid, rob, l, sole)
        for s in self._ft_idx:
            p.enableJointForceTorqueSensor(rob, self._ft_idx[s], True, physicsClientId=cid)
        # Mass hanging below each F/T sensor (its reading includes their weight and inertia).
        below = {}
        for s, l in self._ft_link_idx.items():
            sub, stack = [], [l]
            while stack:
                k = stack.pop()
                sub.append(k)
                stack += [info[0] for info in infos if info[16] == k]
            below[s] = float(sum(self._mass[k + 1] for k in sub))
        self.mass_below_ft = below

        dyn = p.getDynamicsInfo(rob, -1, physicsClientId=cid)
        # PyBullet's base pose is the base's principal inertial frame: keep the offset to
        # convert to and from the BODY URDF frame.
        self._base_c = np.array(dyn[3])
        self._base_Ri = matrix_of_quaternion(dyn[4])
        # The F/T reading is expressed in the child link's inertial-frame axes (measured: a
        # rotated sole inertia rotates the reading) about the joint origin = sole origin.
        self._ft_rot = {}
        for s, l in self._ft_link_idx.items():
            ls = p.getLinkState(rob, l, physicsClientId=cid)
            self._ft_rot[s] = matrix_of_quaternion(ls[3])

        self.servos = PositionServos(cid, rob, self._servo_idx, self._servo_pos,
                                     self.joint_effort[self._servo_pos],
                                     self.description.servos, self.physics_dt, self.n_joints)
        self.bush = None
        if self.description.bush is not None:
            joints = {s: [by_name[n][0] for n in names]
                      for s, names in pm.bush_joints.items()}
            self.bush = FootBush(cid, rob, joints, self.description.bush, self.physics_dt)

    @property
    def contact_stiffness(self) -> float:
        """N/m per sole contact point."""
        return self.description.sole.stiffness

    def _set_sole_damping(self, damping: float) -> None:
        sole = dataclasses.replace(self.description.sole, damping=damping)
        for l in self._contact_idx.values():
            configure_sole(self.cid, self.robot, l, sole)

    # --- placement --------------------------------------------------------------------------

    def _check_q(self, q) -> np.ndarray:
        q = np.asarray(q, float).reshape(-1)
        if q.shape != (self.n_joints,) or not np.all(np.isfinite(q)):
            raise ValueError(f"need {self.n_joints} finite joint angles")
        return q

    def _reset_state(self, pos, R, q, vel=(0, 0, 0), omega=(0, 0, 0), dq=None) -> None:
        cid, rob = self.cid, self.robot
        self._truth_cache = None
        self._sensor_cache = None
        pos, R = np.asarray(pos, float), np.asarray(R, float)
        c_world = pos + R @ self._base_c
        p.resetBasePositionAndOrientation(rob, c_world.tolist(),
                                          quaternion_of_matrix(R @ self._base_Ri),
                                          physicsClientId=cid)
        omega = np.asarray(omega, float)
        v_com = np.asarray(vel, float) + cross(omega, R @ self._base_c)
        p.resetBaseVelocity(rob, v_com.tolist(), omega.tolist(), physicsClientId=cid)
        dq = np.zeros(self.n_joints) if dq is None else np.asarray(dq, float)
        q, dq = np.asarray(q, float)[self._servo_pos], dq[self._servo_pos]
        p.resetJointStatesMultiDof(rob, self._servo_idx, [[v] for v in q], [[v] for v in dq],
                                   physicsClientId=cid)
        if self.bush is not None:
            self.bush.reset()

    def _place(self, pos, R, q, vel=(0, 0, 0), omega=(0, 0, 0), dq=None, t0: float = 0.0) -> None:
        self._reset_state(pos, R, q, vel, omega, dq)
        self.servos.hold(np.clip(q, self.joint_lower, self.joint_upper))
        if self.bush is not None:
            self.bush.release_motors()
        self._step_count = int(round(t0 / self.physics_dt))
        # The accelerometer differentiates the IMU velocity over each step: start from now.
        # The acceleration before the first step is unknown: 0 (at rest, or a uniform motion).
        self._imu_R, _, self._imu_v, omega = self._imu_state()
        self._imu_acc = np.zeros(3)
        self._imu_gyro = self._imu_R.T @ omega
        self._sensor_cache = None
        self._truth_cache = None
        if self.sensor_model is not None:
            self.sensor_model.reset()

    def _sole_fk(self, side: str, q: np.ndarray):
        """Sole (F/T sensor) frame in the BODY frame at joint angles q, the bush undeflected
        (resets the robot's state)."""
        self._reset_state(np.zeros(3), np.eye(3), q)
        ls = p.getLinkState(self.robot, self._ft_link_idx[side], computeForwardKinematics=1,
                            physicsClientId=self.cid)
        return np.array(ls[4]), matrix_of_quaternion(ls[5])

    def stand(self, q=None, xy=(0.0, 0.0), yaw: float = 0.0, settle: float = 1.0,
              conform: str = "legs") -> np.ndarray:
        """Put the robot standing on the terrain (see `placement.stand`); returns the joint
        angles it stands with (the servos hold them). The clock ends at t = 0."""
        return placement.stand(self, q, xy, yaw, settle, conform)

    def reset_base_pose(self, position, rpy, q, velocity=(0, 0, 0), angular_velocity=(0, 0, 0),
                        joint_velocities=None, t0: float = 0.0) -> None:
        """Start from a given state: BODY URDF frame at `position` (world, m) with
        orientation `rpy` (rad, R = Rz Ry Rx), BODY origin velocity and angular velocity
        (world), joint angles `q` and velocities, the bush undeflected. The servos hold `q`;
        the clock is `t0`."""
        q = self._check_q(q)
        self._place(np.asarray(position, float), matrix_from_rpy(rpy), q, velocity,
                    angular_velocity, joint_velocities, t0=t0)

    # --- stepping ---------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """s, plant time."""
        return self._step_count * self.physics_dt

    def _run(self, q_cmd: np.ndarray, n: int) -> None:
        cid = self.cid
        if len(self._locked_pos):
            # A locked joint does not follow its command: say by how much the commands asked
            # it to (0 when the FMU passes the pattern's held reference through).
            dev = float(np.max(np.abs(q_cmd[self._locked_pos] - self._locked_angles)))
            self.locked_command_deviation = max(self.locked_command_deviation, dev)
        pushes = len(self.disturbances) > 0
        bush = self.bush
        for _ in self.servos.interpolate(q_cmd, n):
            if bush is not None:
                bush.apply()
            if pushes:
                t0 = self._step_count * self.physics_dt
                self._apply_pushes(t0, t0 + self.physics_dt)
            t_engine = perf_counter()
            p.stepSimulation(physicsClientId=cid)
            self.engine_seconds += perf_counter() - t_engine
            self._step_count += 1
        self._truth_cache = None
        # Accelerometer: the mean acceleration of the IMU over this period.
        R_imu, _, v_imu, omega = self._imu_state()
        self._imu_acc = (v_imu - self._imu_v) / (n * self.physics_dt)
        # Gyro: the mean body rate over the period, the rotation from the last sample to this
        # one over the period. A real gyro low-pass filters before sampling; sampling the
        # instantaneous rate would alias the soles' 50 Hz vibration into a rate bias that
        # integrates into an attitude drift (measured: 0.6 mrad/s in pitch while walking).
        self._imu_gyro = rotation_vector(self._imu_R.T @ R_imu) / (n * self.physics_dt)
        self._imu_v, self._imu_R = v_imu, R_imu
        self._sensor_cache = None

    def _link_frame(self, link: int):
        """World pose (p, R) of a link's URDF frame."""
        if link == -1:
            c, qc = p.getBasePositionAndOrientation(self.robot, physicsClientId=self.cid)
            R = matrix_of_quaternion(qc) @ self._base_Ri.T
            return np.array(c) - R @ self._base_c, R
        ls = p.getLinkState(self.robot, link, computeForwardKinematics=1, physicsClientId=self.cid)
        return np.array(ls[4]), matrix_of_quaternion(ls[5])

    def _apply_pushes(self, t0: float, t1: float) -> None:
        for push, w in self.disturbances.active(t0, t1):
            link = self.link_index[push.link]
            pos, R = self._link_frame(link)
            f = push.force_vector * w
            if push.frame == "link":
                f = R @ f
            point = pos + R @ np.asarray(push.point, float)
            p.applyExternalForce(self.robot, link, f.tolist(), point.tolist(), p.WORLD_FRAME,
                                 physicsClientId=self.cid)

    def add_push(self, push: Push) -> Push:
        """Schedule a push (plant time)."""
        return self.disturbances.add(push)

    # --- sensors ----------------------------------------------------------------------------

    def _imu_state(self):
        """(R, position, velocity of the origin, angular velocity) of the IMU frame, world.
        From the base state, which PyBullet keeps in double precision (getLinkState's URDF
        frame is rounded to single precision: 1e-7 rad, i.e. 2e-5 rad/s once differentiated),
        and the IMU's fixed mounting on the BODY."""
        cid, rob = self.cid, self.robot
        c, qc = p.getBasePositionAndOrientation(rob, physicsClientId=cid)
        vc, wc = p.getBaseVelocity(rob, physicsClientId=cid)
        R_B = matrix_of_quaternion(qc) @ self._base_Ri.T
        omega = np.array(wc)
        r = R_B @ (self._imu_mount_p - self._base_c)     # from the base CoM to the IMU origin
        p_imu = np.array(c) + r
        v_imu = np.array(vc) + cross(omega, r)
        return R_B @ self._imu_mount_R, p_imu, v_imu, omega

    def joint_states(self):
        """(q, dq, tau) of the 42 servo joints, model order; a locked joint at its angle, at
        rest, without servo torque."""
        states = p.getJointStates(self.robot, self._servo_idx, physicsClientId=self.cid)
        q, dq, tau = self._locked_q.copy(), np.zeros(self.n_joints), np.zeros(self.n_joints)
        q[self._servo_pos] = [s[0] for s in states]
        dq[self._servo_pos] = [s[1] for s in states]
        tau[self._servo_pos] = [s[3] for s in states]
        return q, dq, tau

    def _ideal_into(self, out: np.ndarray) -> None:
        """The ideal sensor vector (`plant_interface.SENSOR_VECTOR` order) into `out`."""
        states = p.getJointStates(self.robot, self._state_idx, physicsClientId=self.cid)
        n, m = self.n_joints, len(self._servo_pos)
        out[:n] = self._locked_q
        out[self._servo_pos] = np.fromiter((s[0] for s in states[:m]), float, m)
        for side, st in (("R", states[m]), ("L", states[m + 1])):
            r = np.asarray(st[2], float)
            Rf = self._ft_rot[side]
            # PyBullet's reading on the fixed sensor joint is minus the wrench the foot below
            # it transmits (checked against getContactPoints): the ground's wrench less the
            # weight and inertia of what hangs below the sensor (`mass_below_ft`).
            sl = SENSOR_SLICES["ft_" + side]
            out[sl.start:sl.start + 3] = -(Rf @ r[:3])
            out[sl.start + 3:sl.stop] = -(Rf @ r[3:])
        out[SENSOR_SLICES["gyro"]] = self._imu_gyro
        out[SENSOR_SLICES["acc"]] = self._imu_R.T @ (self._imu_acc - self._gravity_vector)

    # --- ground truth -----------------------------------------------------------------------

    def body_pose(self):
        """(position, R) of the BODY URDF frame in the world."""
        return self._link_frame(-1)

    def contacts(self) -> dict:
        """Loaded contact points of the robot with the terrain (see contact.loaded_contacts)."""
        return loaded_contacts(self.cid, self.robot, self.terrain_ids)

    def bush_deflection(self) -> dict:
        """Per sole, (z m, roll rad, pitch rad) of the sole plate relative to the F/T sensor
        frame (z > 0: compressed); nan on a plant without bush."""
        if self.bush is None:
            return {s: np.full(3, np.nan) for s in "RL"}
        q, _ = self.bush.state()
        return {s: q[3 * i:3 * i + 3] for i, s in enumerate(self.bush.sides)}

    def ground_truth(self, zmp_height: float | None = None) -> GroundTruth:
        """Simulator truth now. `zmp_height`: height h of the ZMP plane (default: the
        normal-force-weighted mean height of the loaded contact points). Cached until the
        next step: a second call in the same period is free (do not modify the result)."""
        key = (self._step_count, zmp_height)
        if self._truth_cache is not None and self._truth_cache[0] == key:
            return self._truth_cache[1]
        gt = measure(self, zmp_height)
        self._truth_cache = (key, gt)
        return gt

    def _measure_row(self, zmp_height: float | None, out: np.ndarray) -> None:
        measure_row(self, zmp_height, out)

    def com(self) -> np.ndarray:
        """Whole-body centre of mass (world, m)."""
        return self.ground_truth().com

    def fallen(self, min_height: float = 0.45, max_tilt: float = 0.5,
               truth: GroundTruth | None = None) -> bool:
        """Fall detector: the pelvis is less than `min_height` (m) above the terrain under it,
        or tilted more than `max_tilt` (rad) from the vertical, or a link other than the soles
        touches the ground. Cheap (about 20 us) without `truth`: called every tick."""
        if truth is not None:
            pos, tilt, other = truth.body_pos, truth.pelvis_tilt, truth.other_contact
        else:
            pos, R = self._link_frame(-1)
            tilt = math.acos(max(-1.0, min(1.0, R[2, 2])))
            soles = set(self._contact_idx.values())
            terrain = set(self.terrain_ids)
            other = any(cp[2] in terrain and cp[3] not in soles and cp[9] > 0.0
                        for cp in p.getContactPoints(bodyA=self.robot, physicsClientId=self.cid))
        ground = float(self.terrain.height(pos[0], pos[1]))
        return bool(pos[2] - ground < min_height or tilt > max_tilt or other)

    def scale_masses(self, factor: float) -> None:
        """Multiply every link's mass and inertia by `factor` (a model error the controller
        does not know of: it keeps the model file's mass). Call before `stand()`."""
        if not factor > 0:
            raise ValueError("factor must be positive")
        for l in range(-1, len(self._links)):
            dyn = p.getDynamicsInfo(self.robot, l, physicsClientId=self.cid)
            p.changeDynamics(self.robot, l, mass=dyn[0] * factor,
                             localInertiaDiagonal=[v * factor for v in dyn[2]],
                             physicsClientId=self.cid)
        self._mass = self._mass * factor
        self.mass = float(self._mass.sum())
        self.mass_below_ft = {s: m * factor for s, m in self.mass_below_ft.items()}
        self._truth_cache = None

    # --- lifetime ---------------------------------------------------------------------------

    def close(self) -> None:
        if self.cid is not None and p.isConnected(self.cid):
            p.disconnect(self.cid)
        self.cid = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
