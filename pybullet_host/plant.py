"""The PyBullet HRP-4C plant: what the stabilizer FMU is co-simulated against.

One `Plant` is one robot on one terrain in its own PyBullet client: joint position servos fed
every control period, the sensors a real HRP-4C has (`read_sensors()`), and simulator ground
truth for traces and validation only (`ground_truth()`), never for the controller.

Choices, and why (figures measured on this 2-core machine):

- Physics: fixed step 1 ms (configurable), gravity -9.81, `URDF_USE_INERTIA_FROM_FILE` (the
  file's tensors are made positive definite), no link damping (PyBullet's default 0.04 would
  be a fake air drag), lateral friction 0.9 on the soles and on the ground (Bullet multiplies
  them: 0.81), no `URDF_MERGE_FIXED_LINKS` (it would delete the sole/IMU links and with them
  the F/T sensor joints), self-collision off (PyBullet's default without
  `URDF_USE_SELF_COLLISION`).
- Servos: PyBullet POSITION_CONTROL on all 42 joints, the model file's effort as torque
  limit. It is a velocity-level constraint, not a PD: each tick's joint velocity is
  kp (q_target - q) / dt + v_target (kd = 1), so with kp = 0.1 an error decays with a time
  constant dt / kp (10 ms at 1 kHz) and the robot is otherwise rigid. Each 5 ms reference is
  interpolated linearly at the physics rate, as a real servo layer does (holding each target
  for 5 ticks gives about 12 mm of ZMP jitter: MEASURED_FACTS), with the slope fed forward as v_target: a
  ramp is then followed without lag (without, the lag is v dt (1/kp - 1), 5.4 mrad at
  0.6 rad/s).
- Contact: a rubber sole, a spring-damper per contact point (Bullet's contactStiffness /
  contactDamping, solved implicitly as ERP/CFM): k = 5e5 N/m, d = 9e3 N.s/m per point. A
  sole box on the ground box touches at its four corners, so a foot is 2e6 N/m vertically: a
  10 mm rubber sole of about 1.6 MPa (Shore A 50) over the 0.16 m x 0.076 m polygon. Standing
  (M g = 420 N on 8 points) the sink is M g / 8k + 0.01 mm of PyBullet contact slop = 0.12 mm;
  the vertical mode sqrt(8 k / M) = 306 rad/s (49 Hz) is overdamped (damping ratio 2.8, so
  that the accelerometer of a robot standing still reads gravity within 0.01 m/s^2). The
  rotational stiffness of a sole is about 1.3e4 N.m/rad in pitch and 2.9e3 N.m/rad in roll
  (corners at +-0.08 m and +-0.038 m from the polygon's centre). Softer soles (1e5 per point,
  0.5 mm sink) roll a standing foot by 2 degrees under the 20 N.m of a walk's lateral ZMP
  shift, which the stabilizer cannot take out; rigid servos on rigid double support would be
  statically indeterminate (the load split drifts); the finite stiffness makes the split
  follow the CoM.
- Solver: 15 PGS iterations by default (`solver_iterations`). Against 200 iterations, a
  +-2 cm CoM sway inside the support polygon differs by 1.2 mm of ZMP and 0.1 mm of CoM with
  15 (4 mm / 0.4 mm with 10, 53 mm / 4 mm with 5; 20-50 are no better than 15 until 100);
  feet creep in double support with fewer iterations (8 s of +-4 cm lateral sway: yaw drift
  2.9 mrad with 10, 1.3 with 15, 0.01 with 50). Each iteration costs about 8-15 us; the 42
  servo constraint rows cost about 0.15 ms per tick whatever the count (Bullet sets up a
  multibody constraint row in O(dof)), contacts and floating base 0.1 ms more.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
import pybullet as p

from robot_model import URDF_PATH

from .disturbances import Disturbances, Push
from .sensors import SensorModel, SensorReading
from .terrain import Flat, Terrain

GRAVITY = 9.81
CONTROL_DT = 0.005
SOLE_LINKS = {"R": "R_SOLE_LINK", "L": "L_SOLE_LINK"}
FT_JOINTS = {"R": "R_ANKLE_FT", "L": "L_ANKLE_FT"}
IMU_LINK = "IMU_LINK"
CHEST_LINK = "CHEST_Y_LINK"
BASE_LINK = "BODY"


# --- rotations (docs/controller.md section 1: R = Rz(yaw) Ry(pitch) Rx(roll)) -------------

def rpy_from_matrix(R: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return np.array([math.atan2(R[2, 1], R[2, 2]),
                     math.atan2(-R[2, 0], math.hypot(R[2, 1], R[2, 2])),
                     math.atan2(R[1, 0], R[0, 0])])


def matrix_from_rpy(rpy) -> np.ndarray:
    cr, sr = math.cos(rpy[0]), math.sin(rpy[0])
    cp, sp = math.cos(rpy[1]), math.sin(rpy[1])
    cy, sy = math.cos(rpy[2]), math.sin(rpy[2])
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _cross(a, b) -> np.ndarray:
    """Cross product of two 3-vectors (np.cross costs 10 us a call)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """Axis times angle of the rotation R (the matrix logarithm), accurate near 0 and pi."""
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s = 0.5 * np.linalg.norm(w)                   # sin(angle)
    c = 0.5 * (np.trace(R) - 1.0)                 # cos(angle)
    angle = math.atan2(s, c)
    if s < 1e-9:
        if c > 0.0:
            return 0.5 * w                        # small angle: log(R) = (R - R^T) / 2
        # angle pi: the axis from the symmetric part
        axis = np.sqrt(np.maximum((np.diag(R) + 1.0) / 2.0, 0.0))
        k = int(np.argmax(axis))
        axis = (R[:, k] + np.eye(3)[:, k]) / (2.0 * axis[k])
        return angle * axis / np.linalg.norm(axis)
    return angle / (2.0 * s) * w


def _mat(quat) -> np.ndarray:
    return np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)


def _quat(R: np.ndarray):
    """Quaternion (x, y, z, w) of a rotation matrix (Shepperd's method)."""
    t = np.trace(R)
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        return ((R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4)
    i = int(np.argmax(np.diag(R)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = math.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k]) * 2
    q = [0.0, 0.0, 0.0, 0.0]
    q[i] = s / 4
    q[j] = (R[j, i] + R[i, j]) / s
    q[k] = (R[k, i] + R[i, k]) / s
    q[3] = (R[k, j] - R[j, k]) / s
    return tuple(q)


def _tilt_to(normal) -> np.ndarray:
    """Smallest rotation taking +z to the unit vector `normal`."""
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    v = np.cross([0.0, 0.0, 1.0], n)
    c = n[2]
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3)
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx / (1 + c)


def _log_rotation(R: np.ndarray) -> np.ndarray:
    """Rotation vector (axis * angle) of R."""
    c = max(-1.0, min(1.0, (np.trace(R) - 1) / 2))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2
    angle = math.acos(c)
    s = math.sin(angle)
    if s < 1e-9:
        if c > 0:
            return w  # small angle: sin(angle) ~ angle
        # angle ~ pi: axis from the diagonal
        axis = np.sqrt(np.maximum((np.diag(R) + 1) / 2, 0))
        return angle * axis
    return w * angle / s


def _rz(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


# --- contact forces -------------------------------------------------------------------------

def friction_sign(normal_on_robot: np.ndarray, dir1: np.ndarray) -> np.ndarray:
    """+1 where PyBullet's reported friction forces act on the robot, -1 where on the ground
    (row-wise for (k, 3) normals and first friction directions).

    getContactPoints swaps positions and negates the normal when the queried body A is the
    manifold's second body, but leaves the friction forces and directions as Bullet stored
    them: along them Bullet pushes the manifold's first body. Which body is first depends on
    creation order and on the collision algorithm (box-box: the older body; a height field:
    the robot). Bullet's first friction direction is btPlaneSpace1 of its own normal (which
    points towards the first body) and flips with it, so it tells the order: it points like
    btPlaneSpace1(normal on the robot) exactly when the robot is the first body.
    """
    n, d = normal_on_robot, dir1
    # btPlaneSpace1's first tangent, unnormalised: (0, -n_z, n_y) if |n_z| > sqrt(1/2),
    # else (-n_y, n_x, 0); only the sign of its dot product with dir1 matters.
    steep = -n[:, 2] * d[:, 1] + n[:, 1] * d[:, 2]
    flat = -n[:, 1] * d[:, 0] + n[:, 0] * d[:, 1]
    dot = np.where(np.abs(n[:, 2]) > math.sqrt(0.5), steep, flat)
    return np.where(dot >= 0, 1.0, -1.0)


# --- model file -----------------------------------------------------------------------------

def _urdf_facts(path):
    """Revolute joint names in file order and the sole collision boxes (link frame)."""
    root = ET.parse(path).getroot()
    revolute = [j.get("name") for j in root.findall("joint") if j.get("type") == "revolute"]
    soles = {}
    for side, link_name in SOLE_LINKS.items():
        link = root.find(f"link[@name='{link_name}']")
        col = link.find("collision")
        origin = col.find("origin")
        xyz = np.array([float(v) for v in origin.get("xyz", "0 0 0").split()])
        size = np.array([float(v) for v in col.find("geometry/box").get("size").split()])
        soles[side] = (xyz, size)
    return revolute, soles


def bent_knee_pose(joint_names, hip_pitch=-0.3, knee=0.6, ankle_pitch=-0.3) -> np.ndarray:
    """42 joint angles (rad): both legs bent, everything else 0 (soles parallel to the pelvis
    when hip + knee + ankle pitch = 0)."""
    q = np.zeros(len(joint_names))
    for side in "RL":
        for name, v in (("HIP_P", hip_pitch), ("KNEE_P", knee), ("ANKLE_P", ankle_pitch)):
            q[list(joint_names).index(f"{side}_{name}")] = v
    return q


# --- ground truth ---------------------------------------------------------------------------

@dataclass
class GroundTruth:
    """Simulator truth, for traces and validation only (never an FMU input). World frame, SI.

    com, com_vel        : whole-body centre of mass (mass-weighted link CoMs) and its velocity
    body_pos, body_R    : pose of the BODY (pelvis) URDF frame (not PyBullet's inertial frame)
    body_rpy            : (roll, pitch, yaw) of body_R, R = Rz Ry Rx
    body_vel, body_omega: linear velocity of the BODY origin, angular velocity (world)
    pelvis_tilt         : rad, angle between the BODY z axis and the world vertical
    zmp                 : (x, y, h) on the horizontal plane z = h from the contact forces
                          (normal + friction) of the loaded contact points; nan when airborne
    contact_force       : total ground force on the robot
    foot_contact, foot_load, foot_cop : per sole 'R'/'L': touching (any loaded point), the sum
                          of the normal forces (N), the centre of pressure (world, nan if none)
    sole_pos, sole_R    : per sole, the sole frame (F/T sensor frame) pose
    chest_rpy           : (roll, pitch, yaw) of the chest link (CHEST_Y_LINK), world
    other_contact       : a link other than the soles touches the terrain
    q, dq, tau          : joint angles, velocities and servo torques (42, model order)
    """

    t: float
    com: np.ndarray
    com_vel: np.ndarray
    body_pos: np.ndarray
    body_R: np.ndarray
    body_rpy: np.ndarray
    body_vel: np.ndarray
    body_omega: np.ndarray
    pelvis_tilt: float
    zmp: np.ndarray
    contact_force: np.ndarray
    foot_contact: dict
    foot_load: dict
    foot_cop: dict
    sole_pos: dict
    sole_R: dict
    chest_rpy: np.ndarray
    other_contact: bool
    q: np.ndarray
    dq: np.ndarray
    tau: np.ndarray

    def to_trace(self) -> dict[str, float]:
        """Flat {name: value} of the scalar quantities, names prefixed `truth.`."""
        out = {"truth.t": self.t}
        for name, vec in (("com", self.com), ("com_vel", self.com_vel), ("body", self.body_pos),
                          ("body_vel", self.body_vel), ("body_omega", self.body_omega),
                          ("zmp", self.zmp), ("force", self.contact_force)):
            for a, v in zip("xyz", vec):
                out[f"truth.{name}.{a}"] = float(v)
        for a, v in zip(("roll", "pitch", "yaw"), self.body_rpy):
            out[f"truth.body.{a}"] = float(v)
        for a, v in zip(("roll", "pitch", "yaw"), self.chest_rpy):
            out[f"truth.chest.{a}"] = float(v)
        out["truth.pelvis_tilt"] = self.pelvis_tilt
        for s in "RL":
            out[f"truth.contact.{s}"] = float(self.foot_contact[s])
            out[f"truth.load.{s}"] = self.foot_load[s]
            for a, v in zip("xyz", self.foot_cop[s]):
                out[f"truth.cop.{s}.{a}"] = float(v)
            for a, v in zip("xyz", self.sole_pos[s]):
                out[f"truth.sole.{s}.{a}"] = float(v)
        out["truth.other_contact"] = float(self.other_contact)
        return out


# --- the plant ------------------------------------------------------------------------------

class Plant:
    """HRP-4C in PyBullet.

    Parameters (SI units):
      terrain            : a `terrain.Terrain` (default `Flat()`)
      gui                : open the PyBullet GUI instead of DIRECT
      physics_dt         : s, physics step (default 1e-3; the control period must be a
                           whole number of physics steps)
      solver_iterations  : PGS iterations per physics step (default 15, see module doc)
      contact_stiffness, contact_damping : N/m and N.s/m per sole contact point
      friction           : lateral friction coefficient of the soles (the terrain has its own)
      position_gain, velocity_gain : PyBullet POSITION_CONTROL gains (see module doc)
      velocity_feedforward : feed the slope of the interpolated reference to the servos
      sensor_model       : a `sensors.SensorModel` applied by `read_sensors()` (default none)
      disturbances       : a `disturbances.Disturbances` schedule (default empty)
      control_dt         : s, default duration of `step()`
    """

    def __init__(self, terrain: Terrain | None = None, *, gui: bool = False,
                 physics_dt: float = 1e-3, solver_iterations: int = 15,
                 contact_stiffness: float = 5e5, contact_damping: float = 9e3,
                 friction: float = 0.9, position_gain: float = 0.1, velocity_gain: float = 1.0,
                 velocity_feedforward: bool = True, sensor_model: SensorModel | None = None,
                 disturbances: Disturbances | None = None, control_dt: float = CONTROL_DT,
                 urdf_path=None, gravity: float = GRAVITY):
        self.urdf_path = str(urdf_path or URDF_PATH)
        self.gui = gui
        self.physics_dt = float(physics_dt)
        self.control_dt = float(control_dt)
        self.gravity = float(gravity)
        self.solver_iterations = int(solver_iterations)
        self.contact_stiffness = float(contact_stiffness)
        self.contact_damping = float(contact_damping)
        self.velocity_feedforward = velocity_feedforward
        self.sensor_model = sensor_model
        self.disturbances = disturbances if disturbances is not None else Disturbances()
        self.terrain = terrain if terrain is not None else Flat()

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
        self.terrain_ids = list(self.terrain.build(cid))

        self.robot = p.loadURDF(self.urdf_path, [0, 0, 1], flags=p.URDF_USE_INERTIA_FROM_FILE,
                                physicsClientId=cid)
        self._index_model(friction)

        self._kp = [float(position_gain)] * self.n_joints
        self._kd = [float(velocity_gain)] * self.n_joints
        self._step_count = 0
        self._q_ref = np.zeros(self.n_joints)
        self._zero_vel = [0.0] * self.n_joints
        self._sensor_cache = None
        self._truth_cache = None
        # A usable state from the start: standing at the bent-knee pose, not yet settled.
        try:
            self.stand(settle=0.0)
        except ValueError:  # the legs cannot reach this terrain: stand as built
            self.stand(settle=0.0, conform="none")

    # --- model indexing ---------------------------------------------------------------------

    def _index_model(self, friction: float) -> None:
        cid, rob = self.cid, self.robot
        revolute, soles = _urdf_facts(self.urdf_path)
        by_name = {}
        link_index = {p.getBodyInfo(rob, physicsClientId=cid)[0].decode(): -1}
        infos = [p.getJointInfo(rob, j, physicsClientId=cid) for j in range(p.getNumJoints(rob, physicsClientId=cid))]
        for info in infos:
            by_name[info[1].decode()] = info
            link_index[info[12].decode()] = info[0]
        self.link_index = link_index
        self.joint_names = tuple(revolute)
        self.n_joints = len(revolute)
        self._joint_idx = [by_name[n][0] for n in revolute]
        self.joint_lower = np.array([by_name[n][8] for n in revolute])
        self.joint_upper = np.array([by_name[n][9] for n in revolute])
        self.joint_effort = np.array([by_name[n][10] for n in revolute])
        self._forces = self.joint_effort.tolist()
        self._ft_idx = {s: by_name[j][0] for s, j in FT_JOINTS.items()}
        self._sole_idx = {s: link_index[n] for s, n in SOLE_LINKS.items()}
        self._imu_idx = link_index[IMU_LINK]
        # The IMU's mounting on the BODY (its fixed joint), in the BODY URDF frame, from the
        # model file (PyBullet's joint frames are relative to the parent's inertial frame).
        from robot_model import load_model
        mount = [j for j in load_model(self.urdf_path).joints.values() if j.child == IMU_LINK]
        if len(mount) != 1 or mount[0].type != "fixed" or mount[0].parent != BASE_LINK:
            raise ValueError(f"{IMU_LINK} must be fixed to {BASE_LINK} in {self.urdf_path}")
        self._imu_mount_p = np.array(mount[0].origin_xyz, float)
        self._imu_mount_R = matrix_from_rpy(mount[0].origin_rpy)
        self._chest_idx = link_index[CHEST_LINK]
        # One getJointStates call reads encoders and both F/T sensors.
        self._state_idx = self._joint_idx + [self._ft_idx["R"], self._ft_idx["L"]]
        self._sole_box = soles
        # Leg joints (model positions) of each sole: the revolute joints on its chain to BODY.
        parent = {info[0]: info[16] for info in infos}
        self._leg_joints = {}
        for side, l in self._sole_idx.items():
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
        for l in all_links:
            p.changeDynamics(rob, l, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                             lateralFriction=friction, physicsClientId=cid)
        for s, l in self._sole_idx.items():
            p.changeDynamics(rob, l, lateralFriction=friction, restitution=0.0, physicsClientId=cid)
            p.enableJointForceTorqueSensor(rob, self._ft_idx[s], True, physicsClientId=cid)
        self._set_contact(self.contact_stiffness, self.contact_damping)

        dyn = p.getDynamicsInfo(rob, -1, physicsClientId=cid)
        # PyBullet's base pose is the base's principal inertial frame: keep the offset to
        # convert to and from the BODY URDF frame.
        self._base_c = np.array(dyn[3])
        self._base_Ri = _mat(dyn[4])
        # The F/T reading is expressed in the child link's inertial-frame axes (measured: a
        # rotated sole inertia rotates the reading) about the joint origin = sole origin.
        self._ft_rot = {}
        for s, l in self._sole_idx.items():
            ls = p.getLinkState(rob, l, physicsClientId=cid)
            self._ft_rot[s] = _mat(ls[3])

    def _set_contact(self, stiffness: float, damping: float) -> None:
        for l in self._sole_idx.values():
            p.changeDynamics(self.robot, l, contactStiffness=stiffness, contactDamping=damping,
                             physicsClientId=self.cid)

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
        p.resetBasePositionAndOrientation(rob, c_world.tolist(), _quat(R @ self._base_Ri),
                                          physicsClientId=cid)
        omega = np.asarray(omega, float)
        v_com = np.asarray(vel, float) + _cross(omega, R @ self._base_c)
        p.resetBaseVelocity(rob, v_com.tolist(), omega.tolist(), physicsClientId=cid)
        dq = np.zeros(self.n_joints) if dq is None else np.asarray(dq, float)
        p.resetJointStatesMultiDof(rob, self._joint_idx, [[v] for v in q], [[v] for v in dq],
                                   physicsClientId=cid)

    def _place(self, pos, R, q, vel=(0, 0, 0), omega=(0, 0, 0), dq=None, t0: float = 0.0) -> None:
        self._reset_state(pos, R, q, vel, omega, dq)
        self._q_ref = np.clip(q, self.joint_lower, self.joint_upper)
        self._step_count = int(round(t0 / self.physics_dt))
        p.setJointMotorControlArray(self.robot, self._joint_idx, p.POSITION_CONTROL,
                                    targetPositions=self._q_ref.tolist(),
                                    targetVelocities=self._zero_vel, forces=self._forces,
                                    positionGains=self._kp, velocityGains=self._kd,
                                    physicsClientId=self.cid)
        # The accelerometer differentiates the IMU velocity over each step: start from now.
        # The acceleration before the first step is unknown: 0 (at rest, or a uniform motion).
        self._imu_R, _, self._imu_v, omega = self._imu_state()
        self._imu_acc = np.zeros(3)
        self._imu_gyro = self._imu_R.T @ omega
        self._sensor_cache = None
        self._truth_cache = None
        if self.sensor_model is not None:
            self.sensor_model.reset()

    def _sole_poses_in_base(self, q) -> dict:
        """Sole frames relative to the BODY frame at joint angles q: {'R'|'L': (p, R)}.
        Resets the robot's state (placement only)."""
        q = self._check_q(q)
        self._reset_state(np.zeros(3), np.eye(3), q)
        out = {}
        for s, l in self._sole_idx.items():
            ls = p.getLinkState(self.robot, l, computeForwardKinematics=1, physicsClientId=self.cid)
            out[s] = (np.array(ls[4]), _mat(ls[5]))
        return out

    def _sole_samples(self, side: str, nx: int = 9, ny: int = 5) -> np.ndarray:
        """Points of the bottom face of a sole box, in the sole frame (n, 3)."""
        xyz, size = self._sole_box[side]
        u = np.linspace(-0.5, 0.5, nx) * size[0] + xyz[0]
        v = np.linspace(-0.5, 0.5, ny) * size[1] + xyz[1]
        uu, vv = np.meshgrid(u, v, indexing="ij")
        return np.stack([uu.ravel(), vv.ravel(), np.full(uu.size, xyz[2] - size[2] / 2)], axis=1)

    def _sole_fk(self, side: str, q: np.ndarray):
        """Sole frame in the BODY frame at joint angles q (resets the robot's state)."""
        self._reset_state(np.zeros(3), np.eye(3), q)
        ls = p.getLinkState(self.robot, self._sole_idx[side], computeForwardKinematics=1,
                            physicsClientId=self.cid)
        return np.array(ls[4]), _mat(ls[5])

    def _leg_ik(self, side: str, q, p_target, R_target, iterations: int = 30) -> np.ndarray:
        """Joint angles with the leg `side` ('R'|'L') changed so that its sole frame is at
        (p_target, R_target) in the BODY frame; the other joints as in q. Newton's method on
        the 6 leg joints with a finite-difference Jacobian of PyBullet's forward kinematics
        (for placement only: the FMU has its own kinematics). Raises ValueError if the target
        is out of reach or needs a joint beyond its limits. Resets the robot's state."""
        q = self._check_q(q).copy()
        legs = self._leg_joints[side]
        p_target, R_target = np.asarray(p_target, float), np.asarray(R_target, float)
        for _ in range(iterations):
            p_c, R_c = self._sole_fk(side, q)
            e = np.concatenate([p_target - p_c, _log_rotation(R_target @ R_c.T)])
            if np.linalg.norm(e) < 1e-6:  # 1 um, 1 urad: PyBullet link poses round at ~1e-7
                break
            J = np.empty((6, len(legs)))
            for k, j in enumerate(legs):
                qe = q.copy()
                qe[j] += 1e-6
                p_e, R_e = self._sole_fk(side, qe)
                J[:3, k] = (p_e - p_c) / 1e-6
                J[3:, k] = _log_rotation(R_e @ R_c.T) / 1e-6
            dq = np.linalg.lstsq(J, e, rcond=None)[0]
            dq *= min(1.0, 0.2 / max(np.abs(dq).max(), 1e-300))  # step cap: stay in one branch
            q[legs] += dq
        else:
            raise ValueError(f"leg IK ({side}) did not converge: target out of reach")
        if np.any(q < self.joint_lower - 1e-9) or np.any(q > self.joint_upper + 1e-9):
            raise ValueError(f"leg IK ({side}) needs a joint beyond its limits")
        return q

    def stand(self, q=None, xy=(0.0, 0.0), yaw: float = 0.0, settle: float = 1.0,
              conform: str = "legs") -> np.ndarray:
        """Put the robot standing on the terrain at joint angles `q` (default: bent knees);
        returns the joint angles it stands with (the servos hold them).

        The soles' midpoint is put over `xy` (world, m) and their mean heading turned to `yaw`
        (rad). How the robot meets a terrain that is not flat, `conform`:
          "legs" : the BODY keeps the pose's attitude (upright, as on flat ground); each leg
                   is re-solved so its sole origin lies on the terrain under it with the sole
                   parallel to the local surface, the pelvis height keeping the legs' mean
                   length (an operator setting the robot down on a slope or a board);
          "body" : the joint angles stay; the whole robot turns so the soles are parallel to
                   the terrain normal under `xy` (on a slope it leans with the slope);
          "none" : the joint angles and the pose's attitude stay.
        Then the robot is lowered until the highest terrain point under either sole touches
        it, pre-loaded by the static sink of flat double support. The servos hold the joints
        for `settle` s and the clock ends at t = 0: it runs from -settle to 0 while settling,
        so pushes scheduled at t >= 0 do not act. On flat ground the three modes coincide.
        """
        if conform not in ("legs", "body", "none"):
            raise ValueError("conform must be 'legs', 'body' or 'none'")
        q = self._check_q(bent_knee_pose(self.joint_names) if q is None else q)
        soles = self._sole_poses_in_base(q)
        # Mean sole orientation in the base frame (projection of the mean onto SO(3)).
        U, _, Vt = np.linalg.svd(soles["R"][1] + soles["L"][1])
        R_s = U @ np.diag([1, 1, np.linalg.det(U @ Vt)]) @ Vt
        x, y = float(xy[0]), float(xy[1])
        tilt = _tilt_to(self.terrain.normal(x, y)) if conform == "body" else np.eye(3)
        R_B = tilt @ _rz(yaw) @ R_s.T
        mid = 0.5 * (soles["R"][0] + soles["L"][0])
        pos = np.array([x, y, 0.0]) - R_B @ mid
        pos[2] = 0.0
        if conform == "legs":
            targets = {}
            for side in "RL":
                p_w = pos + R_B @ soles[side][0]
                R_w = R_B @ soles[side][1]
                h = float(self.terrain.height(p_w[0], p_w[1]))
                n = self.terrain.normal(p_w[0], p_w[1])
                targets[side] = (np.array([p_w[0], p_w[1], h]), _tilt_to(n) @ R_w)
            # Pelvis height: the legs keep their mean length.
            pos[2] = np.mean([targets[s][0][2] - (R_B @ soles[s][0])[2] for s in "RL"])
            for side in "RL":
                p_t, R_t = targets[side]
                p_b, R_b = R_B.T @ (p_t - pos), R_B.T @ R_t
                if (np.linalg.norm(p_b - soles[side][0]) > 1e-9
                        or np.linalg.norm(R_b - soles[side][1]) > 1e-9):
                    q = self._leg_ik(side, q, p_b, R_b)
            soles = self._sole_poses_in_base(q)
        lowest = math.inf
        for side in "RL":
            p_s, R_sb = soles[side]
            pts = pos + (R_B @ (p_s[:, None] + R_sb @ self._sole_samples(side).T)).T
            lowest = min(lowest, float(np.min(pts[:, 2] - self.terrain.height(pts[:, 0], pts[:, 1]))))
        sink = self.mass * self.gravity / (8 * self.contact_stiffness)
        pos[2] -= lowest + sink
        self._place(pos, R_B, q, t0=-settle)
        if settle > 0:
            # The robot starts at a uniform sink and creeps to its tilted equilibrium (about
            # 1.6 mrad of pitch, 0.7 s time constant with the nominal damping). Five times the
            # contact damping for the first 60 % of the settling removes most of it quickly.
            n_steps = self._substeps(settle)
            n1 = int(round(0.6 * n_steps))
            self._set_contact(self.contact_stiffness, 5 * self.contact_damping)
            try:
                self._hold_steps(n1)
            finally:
                self._set_contact(self.contact_stiffness, self.contact_damping)
            self._hold_steps(n_steps - n1)
        self._step_count = 0
        return self._q_ref.copy()

    def reset_base_pose(self, position, rpy, q, velocity=(0, 0, 0), angular_velocity=(0, 0, 0),
                        joint_velocities=None, t0: float = 0.0) -> None:
        """Start from a given state: BODY URDF frame at `position` (world, m) with
        orientation `rpy` (rad, R = Rz Ry Rx), BODY origin velocity and angular velocity
        (world), joint angles `q` and velocities. The servos hold `q`; the clock is `t0`."""
        q = self._check_q(q)
        self._place(np.asarray(position, float), matrix_from_rpy(rpy), q, velocity,
                    angular_velocity, joint_velocities, t0=t0)

    # --- stepping ---------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """s, plant time."""
        return self._step_count * self.physics_dt

    @property
    def q_ref(self) -> np.ndarray:
        """The servos' current reference: the last command, clipped to the joint limits (rad,
        model order)."""
        return self._q_ref.copy()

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
            self._run(self._q_ref, k)
            n -= k

    def _run(self, q_cmd: np.ndarray, n: int) -> None:
        cid, rob, idx = self.cid, self.robot, self._joint_idx
        dq = (q_cmd - self._q_ref) / n
        vel = (dq / self.physics_dt).tolist() if self.velocity_feedforward else self._zero_vel
        forces, kp, kd = self._forces, self._kp, self._kd
        pushes = len(self.disturbances) > 0
        q0 = self._q_ref
        # PyBullet's motor sets the tick's joint velocity to kp (target - q) / dt + v_target.
        # With the slope fed forward, the target is the reference at the start of the tick:
        # the joint then ends each tick on the reference (a target at the end of the tick
        # would lead by one tick; without feed-forward it lags by v dt (1 / kp - 1)).
        ff = 0 if self.velocity_feedforward else 1
        for i in range(1, n + 1):
            k = i - 1 + ff
            target = q_cmd if k == n else q0 + dq * k
            p.setJointMotorControlArray(rob, idx, p.POSITION_CONTROL, targetPositions=target.tolist(),
                                        targetVelocities=vel, forces=forces, positionGains=kp,
                                        velocityGains=kd, physicsClientId=cid)
            if pushes:
                t0 = self._step_count * self.physics_dt
                self._apply_pushes(t0, t0 + self.physics_dt)
            p.stepSimulation(physicsClientId=cid)
            self._step_count += 1
        self._q_ref = q_cmd.copy()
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
            R = _mat(qc) @ self._base_Ri.T
            return np.array(c) - R @ self._base_c, R
        ls = p.getLinkState(self.robot, link, computeForwardKinematics=1, physicsClientId=self.cid)
        return np.array(ls[4]), _mat(ls[5])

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
        R_B = _mat(qc) @ self._base_Ri.T
        omega = np.array(wc)
        r = R_B @ (self._imu_mount_p - self._base_c)     # from the base CoM to the IMU origin
        p_imu = np.array(c) + r
        v_imu = np.array(vc) + _cross(omega, r)
        return R_B @ self._imu_mount_R, p_imu, v_imu, omega

    def ideal_sensors(self) -> SensorReading:
        """The sensors without imperfections (the sensor model is not applied)."""
        states = p.getJointStates(self.robot, self._state_idx, physicsClientId=self.cid)
        n = self.n_joints
        q = np.fromiter((s[0] for s in states[:n]), float, n)
        ft = {}
        for side, st in (("R", states[n]), ("L", states[n + 1])):
            r = np.asarray(st[2], float)
            Rf = self._ft_rot[side]
            # PyBullet's reading on the fixed sole joint is minus the ground-on-foot wrench
            # (checked against getContactPoints); the 10 g sole link's weight is inside it.
            ft[side] = -np.concatenate([Rf @ r[:3], Rf @ r[3:]])
        R_imu = self._imu_R
        gyro = self._imu_gyro
        acc = R_imu.T @ (self._imu_acc - np.array([0.0, 0.0, -self.gravity]))
        return SensorReading(t=self.time, q=q, gyro=gyro, acc=acc, ft_R=ft["R"], ft_L=ft["L"])

    def read_sensors(self) -> SensorReading:
        """What the robot's sensors give now (see sensors.SensorReading for frames and units),
        through the sensor model if one is set. The model advances once per plant step: reading
        twice without stepping returns the same sample."""
        if self._sensor_cache is None or self._sensor_cache[0] != self._step_count:
            ideal = self.ideal_sensors()
            reading = self.sensor_model(ideal) if self.sensor_model is not None else ideal
            self._sensor_cache = (self._step_count, reading)
        return self._sensor_cache[1].copy()

    # --- ground truth -----------------------------------------------------------------------

    def body_pose(self):
        """(position, R) of the BODY URDF frame in the world."""
        return self._link_frame(-1)

    def contacts(self) -> dict:
        """Loaded contact points of the robot with the terrain, world frame, as arrays:
        link (n,) robot link index, point (n, 3) on the ground, force (n, 3) on the robot
        (normal + both friction directions), normal (n,) normal force (N)."""
        terrain = self.terrain_ids
        # Points inside the contact margin carry no force: keep the loaded ones.
        rows = [cp for cp in p.getContactPoints(bodyA=self.robot, physicsClientId=self.cid)
                if cp[9] > 0.0 and cp[2] in terrain]
        if not rows:
            return {"link": np.zeros(0, int), "point": np.zeros((0, 3)),
                    "force": np.zeros((0, 3)), "normal": np.zeros(0)}
        # One array per call: link, point on B (3), normal (3), fn, f1, dir1 (3), f2, dir2 (3).
        a = np.array([(cp[3], *cp[6], *cp[7], cp[9], cp[10], *cp[11], cp[12], *cp[13]) for cp in rows])
        link = a[:, 0].astype(int)
        point, normal, fn = a[:, 1:4], a[:, 4:7], a[:, 7]
        friction = a[:, 8:9] * a[:, 9:12] + a[:, 12:13] * a[:, 13:16]
        force = fn[:, None] * normal + friction_sign(normal, a[:, 9:12])[:, None] * friction
        return {"link": link, "point": point, "force": force, "normal": fn}

    def ground_truth(self, zmp_height: float | None = None) -> GroundTruth:
        """Simulator truth now. `zmp_height`: height h of the ZMP plane (default: the
        normal-force-weighted mean height of the loaded contact points). Cached until the
        next step: a second call in the same period is free (do not modify the result)."""
        key = (self._step_count, zmp_height)
        if self._truth_cache is not None and self._truth_cache[0] == key:
            return self._truth_cache[1]
        gt = self._ground_truth(zmp_height)
        self._truth_cache = (key, gt)
        return gt

    def _ground_truth(self, zmp_height: float | None) -> GroundTruth:
        cid, rob = self.cid, self.robot
        c, qc = p.getBasePositionAndOrientation(rob, physicsClientId=cid)
        vc, wc = p.getBaseVelocity(rob, physicsClientId=cid)
        lss = p.getLinkStates(rob, self._links, computeLinkVelocity=1, computeForwardKinematics=1,
                              physicsClientId=cid)
        coms = np.array([c] + [ls[0] for ls in lss])
        vels = np.array([vc] + [ls[6] for ls in lss])
        com = self._mass @ coms / self.mass
        com_vel = self._mass @ vels / self.mass
        R_B = _mat(qc) @ self._base_Ri.T
        omega = np.array(wc)
        r = R_B @ self._base_c
        body_pos = np.array(c) - r
        body_vel = np.array(vc) - _cross(omega, r)

        ct = self.contacts()
        F = ct["force"].sum(axis=0)
        P, Fc = ct["point"], ct["force"]
        M = np.array([P[:, 1] @ Fc[:, 2] - P[:, 2] @ Fc[:, 1], P[:, 2] @ Fc[:, 0] - P[:, 0] @ Fc[:, 2],
                      P[:, 0] @ Fc[:, 1] - P[:, 1] @ Fc[:, 0]])  # sum of p x f
        fn = ct["normal"]
        if len(fn) and F[2] > 0:
            h = float(fn @ ct["point"][:, 2] / fn.sum()) if zmp_height is None else float(zmp_height)
            zmp = np.array([(h * F[0] - M[1]) / F[2], (M[0] + h * F[1]) / F[2], h])
        else:
            zmp = np.full(3, np.nan)
        load, cop = {}, {}
        for side, l in self._sole_idx.items():
            mask = ct["link"] == l
            load[side] = float(fn[mask].sum())
            cop[side] = (fn[mask] @ ct["point"][mask] / load[side]) if load[side] > 0 \
                else np.full(3, np.nan)
        other = bool(np.any((ct["link"] != self._sole_idx["R"]) & (ct["link"] != self._sole_idx["L"])))

        sole_pos, sole_R = {}, {}
        for s, l in self._sole_idx.items():
            ls = lss[l]  # self._links == range(n): link l is at position l
            sole_pos[s] = np.array(ls[4])
            sole_R[s] = _mat(ls[5])
        states = p.getJointStates(rob, self._joint_idx, physicsClientId=cid)
        return GroundTruth(
            t=self.time, com=com, com_vel=com_vel, body_pos=body_pos, body_R=R_B,
            body_rpy=rpy_from_matrix(R_B), body_vel=body_vel, body_omega=omega,
            pelvis_tilt=float(math.acos(max(-1.0, min(1.0, R_B[2, 2])))), zmp=zmp,
            contact_force=F, foot_contact={side: load[side] > 0 for side in "RL"}, foot_load=load,
            foot_cop=cop, sole_pos=sole_pos, sole_R=sole_R,
            chest_rpy=rpy_from_matrix(_mat(lss[self._chest_idx][5])), other_contact=other,
            q=np.array([s[0] for s in states]), dq=np.array([s[1] for s in states]),
            tau=np.array([s[3] for s in states]))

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
            soles = set(self._sole_idx.values())
            other = any(cp[2] in self.terrain_ids and cp[3] not in soles and cp[9] > 0.0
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
