"""The MuJoCo HRP-4C plant: the same robot as `pybullet_host.plant.Plant`, on another engine.

Built from the same model file and plant description (`model.py` translates the PyBullet
plant's multibody into MJCF), with the same public interface
(`pybullet_host.plant_interface.PlantInterface`), the same terrains (`terrain.py`), pushes
(`pybullet_host.disturbances`), sensor model (`pybullet_host.sensors`), ground truth
(`pybullet_host.ground_truth.GroundTruth`) and standing placement (`pybullet_host.placement`,
which runs on this plant's forward kinematics). Engine-specific parts: the servos
(`servos.py`), the bush (`foot_bush.py`), the contacts and the solver (`contact.py`), the
sensors (`sensors.py`), the truth (`ground_truth.py`), snapshots (`snapshot.py`). The physics
steps of a period and the truth row run in C where `native.py` finds its library built
(`step_loop.c`, `truth_row.c`: the same computations as `_run_python` and
`ground_truth.measure_row`, which remain the reference and the fallback).

Physics: MuJoCo's defaults except where `contact.py` says (the discrete integrator, Newton,
elliptic cones, 1 ms step), gravity -9.81, self-collision off, no joint damping or friction on
the servo joints (as the PyBullet plant: no link damping).
"""
from __future__ import annotations

import math
from time import perf_counter

import mujoco
import numpy as np

from pybullet_host import placement
from pybullet_host.disturbances import Disturbances, Push
from pybullet_host.plant import _overridden
from pybullet_host.plant_description import PlantDescription, plant_description
from pybullet_host.plant_interface import SENSOR_SLICES, PlantInterface
from pybullet_host.rotations import matrix_from_rpy, quaternion_of_matrix, rotation_vector
from pybullet_host.sensors import SensorModel
from pybullet_host.terrain import Flat, Terrain
from robot_model import URDF_PATH

from . import contact, native, step_loop
from .foot_bush import FootBush
from .ground_truth import TruthRow, measure, measure_row, update_kinematics
from .model import BASE_LINK, build_mjcf
from .sensors import ForceTorque, base_state
from .servos import BAND_FACTOR, LIMIT_ITERATIONS, VelocityServos

GRAVITY = 9.81
CONTROL_DT = 0.005
CHEST_LINK = "CHEST_Y_LINK"
# What a repeated physics step starts from (the torque limit, servos.py): the state that
# mj_step integrates, its warm start and the applied forces (pushes).
STATE = (mujoco.mjtState.mjSTATE_INTEGRATION)


def _wxyz(R) -> np.ndarray:
    x, y, z, w = quaternion_of_matrix(R)
    return np.array([w, x, y, z])


class Plant(PlantInterface):
    """HRP-4C in MuJoCo. The parameters are those of `pybullet_host.plant.Plant`, except
    `gui` (no viewer here: use snapshots) and `contact_stiffness`/`contact_damping`, which are
    PyBullet's physical-unit contact figures that MuJoCo's soft contacts do not take (see
    `contact.py`): they are recorded in the description but do not change the contact."""

    engine = "mujoco"

    def __init__(self, terrain: Terrain | None = None, *,
                 description: PlantDescription | str = "compliant", gui: bool = False,
                 physics_dt: float | None = None, solver_iterations: int | None = None,
                 contact_stiffness: float | None = None, contact_damping: float | None = None,
                 friction: float | None = None, position_gain: float | None = None,
                 velocity_gain: float | None = None, velocity_feedforward: bool | None = None,
                 sensor_model: SensorModel | None = None,
                 disturbances: Disturbances | None = None, payloads=(),
                 ground_region=None, control_dt: float = CONTROL_DT, urdf_path=None,
                 gravity: float = GRAVITY):
        if gui:
            raise ValueError("the MuJoCo plant has no GUI; use --snapshot for pictures")
        d = plant_description(description) if isinstance(description, str) else description
        self.description = _overridden(d, physics_dt, None, contact_stiffness,
                                       contact_damping, friction, position_gain, velocity_gain,
                                       velocity_feedforward)
        self.model_path = str(urdf_path or URDF_PATH)
        self.gui = False
        self.physics_dt = float(self.description.physics.dt)
        self.control_dt = float(control_dt)
        self.gravity = float(gravity)
        self._gravity_vector = np.array([0.0, 0.0, -self.gravity])
        self.solver_iterations = solver_iterations
        self.sensor_model = sensor_model
        self.disturbances = disturbances if disturbances is not None else Disturbances()
        self.terrain = terrain if terrain is not None else Flat()
        self.payloads = tuple(payloads)

        self.mjcf = build_mjcf(self.description, self.payloads, self.model_path, self.terrain,
                               ground_region, physics_dt=self.physics_dt, gravity=self.gravity,
                               solver_iterations=solver_iterations)
        self.plant_model = self.mjcf.plant_model
        self.model = mujoco.MjModel.from_xml_string(self.mjcf.xml)
        self.data = mujoco.MjData(self.model)
        self._index_model()
        self._state_buffer = np.empty(mujoco.mj_stateSize(self.model, STATE))

        self._step_count = 0
        self._pushed = False      # xfrc_applied may hold a push (the Python loop set it)
        self._sensor_cache = None
        self._truth_cache = None
        try:
            self.stand(settle=0.0)
        except ValueError:
            self.stand(settle=0.0, conform="none")

    # --- model indexing ---------------------------------------------------------------------

    def _index_model(self) -> None:
        m, d, mj = self.model, self.data, self.mjcf
        body = lambda name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)  # noqa: E731
        joint = lambda name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)  # noqa: E731
        geom = lambda name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name)  # noqa: E731
        self.joint_names = tuple(mj.servo_joints)
        self.n_joints = len(self.joint_names)
        jids = [joint(n) for n in self.joint_names]
        self._qadr = np.array([m.jnt_qposadr[j] for j in jids])
        self._dadr = np.array([m.jnt_dofadr[j] for j in jids])
        self.joint_lower = np.array([m.jnt_range[j][0] for j in jids])
        self.joint_upper = np.array([m.jnt_range[j][1] for j in jids])
        self.joint_effort = np.array(m.actuator_user[:, 0])
        self._base_body = body(BASE_LINK)
        self._chest_body = body(CHEST_LINK)
        self.link_index = {m.body(i).name: i for i in range(1, m.nbody)}
        pm = self.plant_model
        self._ft_body = {s: body(n) for s, n in pm.ft_link.items()}
        self._contact_body = {s: body(n) for s, n in pm.contact_link.items()}
        self._contact_idx = self._contact_body
        self._contact_body_array = np.array(list(self._contact_body.values()))
        self._sole_box = placement.sole_boxes(self.model_path)
        # Leg joints (model positions) of each sole: the servo joints on its chain to BODY.
        joint_of_body = {int(m.jnt_bodyid[j]): k for k, j in enumerate(jids)}
        self._leg_joints = {}
        for side, b in self._ft_body.items():
            chain = []
            while b > 0:
                if b in joint_of_body:
                    chain.append(joint_of_body[b])
                b = int(m.body_parentid[b])
            self._leg_joints[side] = np.array(sorted(chain))
        robot_bodies = np.arange(1, m.nbody)
        self._robot_bodies = robot_bodies
        self._geom_body = np.array(m.geom_bodyid)
        self._robot_geom = self._geom_body > 0
        self.terrain_ids = [geom(n) for n in mj.terrain_geoms]
        self._sole_geom_ids = np.array([geom(n) for s in mj.sole_geoms for n in mj.sole_geoms[s]])
        self._sole_geom = np.zeros(m.ngeom, bool)
        self._sole_geom[self._sole_geom_ids] = True
        self._robot_sign = np.where(self._robot_geom, 1.0, -1.0)
        self._other_geom = self._robot_geom & ~self._sole_geom   # a fall if it touches
        self._solref_nominal = m.geom_solref[self._sole_geom_ids].copy()
        self._update_masses()
        self.servos = VelocityServos(d, self._qadr, self._dadr, self.description.servos,
                                     self.physics_dt, kv=m.actuator_gainprm[:, 0].copy(),
                                     effort=self.joint_effort,
                                     madr=(m.M_rowadr + m.M_rownnz - 1)[self._dadr].copy())
        self.bush = None
        if self.description.bush is not None:
            qadr = {s: [m.jnt_qposadr[joint(n)] for n in names]
                    for s, names in mj.bush_joints.items()}
            dadr = {s: [m.jnt_dofadr[joint(n)] for n in names]
                    for s, names in mj.bush_joints.items()}
            self.bush = FootBush(d, qadr, dadr)
        self._bind_native()
        sens = {s: m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, f"{s}_force")]
                for s in pm.ft_link}
        self.ft = ForceTorque(d, sens)

    def _bind_native(self) -> None:
        """The C parts (native.py: the physics steps' loop, the truth row) where they are
        built for this MuJoCo, else their Python twins: `native` says which ("c", "python"),
        `native_why` why not C."""
        lib, why = native.load()
        self._step_loop = self._truth_row = None
        self.native, self.native_why = "python", why
        if lib is not None:
            self._step_loop = step_loop.StepLoop(lib, self.model, self.data, self.servos,
                                                 BAND_FACTOR)
            self._truth_row = TruthRow(lib, self)
            self.native, self.native_why = "c", None

    def use_python(self) -> None:
        """Run the Python twins from now on (the reference of the C parts, tests)."""
        self._step_loop = self._truth_row = None
        self.native, self.native_why = "python", "chosen (use_python)"

    def _update_masses(self) -> None:
        m = self.model
        self._mass = np.array(m.body_mass[self._robot_bodies])
        self.mass = float(self._mass.sum())
        self.mass_below_ft = {s: float(m.body_subtreemass[b]) for s, b in self._ft_body.items()}

    @property
    def contact_stiffness(self) -> float:
        return self.description.sole.stiffness

    def _set_sole_damping(self, damping: float) -> None:
        scale = damping / self.description.sole.damping
        ref = self._solref_nominal.copy()
        ref[:, 1] *= scale
        self.model.geom_solref[self._sole_geom_ids] = ref

    # --- placement --------------------------------------------------------------------------

    def _check_q(self, q) -> np.ndarray:
        q = np.asarray(q, float).reshape(-1)
        if q.shape != (self.n_joints,) or not np.all(np.isfinite(q)):
            raise ValueError(f"need {self.n_joints} finite joint angles")
        return q

    def _set_state(self, pos, R, q, vel=(0, 0, 0), omega=(0, 0, 0), dq=None) -> None:
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        R = np.asarray(R, float)
        d.qpos[0:3] = pos
        d.qpos[3:7] = _wxyz(R)
        d.qpos[self._qadr] = q
        d.qvel[0:3] = vel
        d.qvel[3:6] = R.T @ np.asarray(omega, float)
        d.qvel[self._dadr] = 0.0 if dq is None else np.asarray(dq, float)
        if self.bush is not None:
            self.bush.reset()

    def _reset_state(self, pos, R, q, vel=(0, 0, 0), omega=(0, 0, 0), dq=None) -> None:
        self._truth_cache = None
        self._sensor_cache = None
        self._set_state(pos, R, q, vel, omega, dq)
        mujoco.mj_forward(self.model, self.data)

    def _place(self, pos, R, q, vel=(0, 0, 0), omega=(0, 0, 0), dq=None, t0: float = 0.0) -> None:
        self._reset_state(pos, R, q, vel, omega, dq)
        self.servos.hold(np.clip(q, self.joint_lower, self.joint_upper))
        self._step_count = int(round(t0 / self.physics_dt))
        _, R_B, v, omega_w = base_state(self.data)
        self._imu_R, self._imu_v = R_B, v
        self._imu_acc = np.zeros(3)
        self._imu_gyro = R_B.T @ omega_w
        self._sensor_cache = None
        self._truth_cache = None
        if self.sensor_model is not None:
            self.sensor_model.reset()

    def _sole_fk(self, side: str, q: np.ndarray):
        """Sole (F/T sensor) frame in the BODY frame at joint angles q, the bush undeflected
        (resets the robot's state)."""
        self._truth_cache = None
        self._sensor_cache = None
        self._set_state(np.zeros(3), np.eye(3), q)
        mujoco.mj_kinematics(self.model, self.data)
        b = self._ft_body[side]
        return self.data.xpos[b].copy(), self.data.xmat[b].reshape(3, 3).copy()

    def stand(self, q=None, xy=(0.0, 0.0), yaw: float = 0.0, settle: float = 1.0,
              conform: str = "legs") -> np.ndarray:
        """Put the robot standing on the terrain (see `placement.stand`)."""
        return placement.stand(self, q, xy, yaw, settle, conform)

    def reset_base_pose(self, position, rpy, q, velocity=(0, 0, 0), angular_velocity=(0, 0, 0),
                        joint_velocities=None, t0: float = 0.0) -> None:
        q = self._check_q(q)
        self._place(np.asarray(position, float), matrix_from_rpy(rpy), q, velocity,
                    angular_velocity, joint_velocities, t0=t0)

    # --- stepping ---------------------------------------------------------------------------

    @property
    def time(self) -> float:
        return self._step_count * self.physics_dt

    def _run(self, q_cmd: np.ndarray, n: int) -> None:
        d = self.data
        if self._step_loop is not None and not self._pushes_near(n):
            self._run_c(q_cmd, n)
        else:
            self._run_python(q_cmd, n)
        self._truth_cache = None
        _, R_imu, v_imu, _ = base_state(d)
        self._imu_acc = (v_imu - self._imu_v) / (n * self.physics_dt)
        # The mean body rate over the period (see pybullet_host.plant: a sampled rate aliases
        # the soles' vibration into an attitude drift).
        self._imu_gyro = rotation_vector(self._imu_R.T @ R_imu) / (n * self.physics_dt)
        self._imu_v, self._imu_R = v_imu, R_imu
        self._sensor_cache = None

    def _pushes_near(self, n: int) -> bool:
        """A push acts within a step of this period's n steps (the Python loop applies it)."""
        if not len(self.disturbances):
            return False
        t0 = self._step_count * self.physics_dt
        return bool(self.disturbances.active(t0 - self.physics_dt,
                                             t0 + (n + 1) * self.physics_dt))

    def _run_python(self, q_cmd: np.ndarray, n: int) -> None:
        """The period's steps in Python (the reference of step_loop.c, and the loop with
        pushes)."""
        m, d = self.model, self.data
        pushes = len(self.disturbances) > 0
        servos = self.servos
        state = self._state_buffer
        for _ in servos.interpolate(q_cmd, n):
            servos.command()
            if pushes:
                t0 = self._step_count * self.physics_dt
                self._apply_pushes(t0, t0 + self.physics_dt)
                self._pushed = True
            mujoco.mj_getState(m, d, state, STATE)
            t_engine = perf_counter()
            mujoco.mj_step(m, d)
            self.engine_seconds += perf_counter() - t_engine
            self._limit_repeats(servos.over_limit())
            self._step_count += 1

    def _run_c(self, q_cmd: np.ndarray, n: int) -> None:
        """The period's steps in C (step_loop.c: the same operations as `_run_python`);
        a step whose torque passed the limit comes back here for its repeats."""
        servos, loop = self.servos, self._step_loop
        q0, dq, ff = servos.plan(q_cmd, n)
        loop.begin(q0, dq, q_cmd, servos._vel, n, ff, self._state_buffer)
        if self._pushed:
            self.data.xfrc_applied[:] = 0.0   # as the Python loop leaves it after a push
            self._pushed = False
        first = 1
        while first <= n:
            k, engine = loop.run(first)
            self.engine_seconds += engine
            if k == 0:
                break
            self._limit_repeats(servos.over_limit())
            first = k + 1
        self._step_count += n
        servos.finish(q_cmd, loop.target.copy())

    def _limit_repeats(self, over) -> None:
        """The torque limit (servos.py): the step just made is repeated from the saved state
        with the targets of the joints `over` corrected, until none passes its limit."""
        m, d, servos = self.model, self.data, self.servos
        history = {}
        for _ in range(LIMIT_ITERATIONS):
            if over is None:
                break
            ctrl = servos.saturate(over, history)
            mujoco.mj_setState(m, d, self._state_buffer, STATE)
            d.ctrl[:] = ctrl
            t_engine = perf_counter()
            mujoco.mj_step(m, d)
            self.engine_seconds += perf_counter() - t_engine
            over = servos.over_limit()

    def _apply_pushes(self, t0: float, t1: float) -> None:
        """Each push as a world force at its point, i.e. xfrc_applied (force and torque about
        the body's centre of mass). The link pose is that of the last step's start (MuJoCo
        leaves the step's kinematics in the data): one 1 ms step behind, a rotation of
        omega dt, negligible for a point on the link."""
        d = self.data
        d.xfrc_applied[:] = 0.0
        for push, w in self.disturbances.active(t0, t1):
            b = self.link_index[push.link]
            pos, R = d.xpos[b], d.xmat[b].reshape(3, 3)
            f = push.force_vector * w
            if push.frame == "link":
                f = R @ f
            point = pos + R @ np.asarray(push.point, float)
            d.xfrc_applied[b, :3] += f
            d.xfrc_applied[b, 3:] += np.cross(point - d.xipos[b], f)

    def add_push(self, push: Push) -> Push:
        return self.disturbances.add(push)

    # --- sensors ----------------------------------------------------------------------------

    def _ideal_into(self, out: np.ndarray) -> None:
        """The ideal sensor vector (`plant_interface.SENSOR_VECTOR` order) into `out`."""
        out[SENSOR_SLICES["q"]] = self.data.qpos[self._qadr]
        out[SENSOR_SLICES["gyro"]] = self._imu_gyro
        out[SENSOR_SLICES["acc"]] = self._imu_R.T @ (self._imu_acc - self._gravity_vector)
        self.ft.read_into(out, SENSOR_SLICES["ft_R"].start, SENSOR_SLICES["ft_L"].start)

    # --- ground truth -----------------------------------------------------------------------

    def body_pose(self):
        p_, R, _, _ = base_state(self.data)
        return p_, R

    def contacts(self) -> dict:
        """Loaded contact points of the robot with the terrain (link: MuJoCo body id)."""
        return contact.loaded_contacts(self.data, self._robot_sign, self._geom_body)

    def bush_deflection(self) -> dict:
        if self.bush is None:
            return {s: np.full(3, np.nan) for s in "RL"}
        q, _ = self.bush.state()
        return {s: q[3 * i:3 * i + 3] for i, s in enumerate(self.bush.sides)}

    def ground_truth(self, zmp_height: float | None = None):
        key = (self._step_count, zmp_height)
        if self._truth_cache is not None and self._truth_cache[0] == key:
            return self._truth_cache[1]
        gt = measure(self, zmp_height)
        self._truth_cache = (key, gt)
        return gt

    def _measure_row(self, zmp_height: float | None, out: np.ndarray) -> None:
        if self._truth_row is not None:
            self._truth_row.into(self, zmp_height, out)
        else:
            measure_row(self, zmp_height, out)

    def link_frame(self, name: str):
        """World pose (p, R) of a link's URDF frame at the current state."""
        update_kinematics(self)
        b = self.link_index[name]
        return self.data.xpos[b].copy(), self.data.xmat[b].reshape(3, 3).copy()

    def fallen(self, min_height: float = 0.45, max_tilt: float = 0.5, truth=None) -> bool:
        if truth is not None:
            pos, tilt, other = truth.body_pos, truth.pelvis_tilt, truth.other_contact
        else:
            d = self.data
            pos = d.qpos[0:3]
            w, x, y, z = d.qpos[3:7].tolist()
            tilt = math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (x * x + y * y))))   # R[2, 2]
            other = False
            if d.ncon:
                # Every contact is robot-terrain (the collision filter): one of a non-sole link?
                g = d.contact.geom[:d.ncon]
                hit = self._other_geom[g].any(axis=1)
                if hit.any():
                    adr = d.contact.efc_address[:d.ncon][hit]
                    adr = adr[adr >= 0]
                    other = bool((d.efc_force[adr] > 0.0).any())
        ground = float(self.terrain.height(pos[0], pos[1]))
        return bool(pos[2] - ground < min_height or tilt > max_tilt or other)

    def scale_masses(self, factor: float) -> None:
        if not factor > 0:
            raise ValueError("factor must be positive")
        m = self.model
        m.body_mass[self._robot_bodies] *= factor
        m.body_inertia[self._robot_bodies] *= factor
        mujoco.mj_setConst(m, self.data)
        self._update_masses()
        self._truth_cache = None

    # --- lifetime ---------------------------------------------------------------------------

    def close(self) -> None:
        self.model = None
        self.data = None
