"""Fixtures of the robot_model tests: the parsed model and PyBullet's own kinematics of the same
model file, used as an independent oracle (its own URDF parser, its own multibody kinematics).

PyBullet precision pitfalls, measured with pybullet 3.2.7 (the reason for the detours below):

- With URDF_USE_INERTIA_FROM_FILE the base pose PyBullet reads and resets is the base link's
  principal inertia frame, so the BODY frame is composed with getDynamicsInfo(-1)'s local
  inertial pose before resetBasePositionAndOrientation.
- ``pybullet.multiplyTransforms`` and ``getLinkState()[4:6]`` (the URDF link frame) come back
  rounded to single precision (every coordinate is a float32 value; errors of 1e-7 m), whereas
  the base pose, the joint states, ``getLinkState()[0:4]`` (the CoM frame and the local inertial
  frame) and the quaternion/matrix helpers are double. So the oracle composes poses in NumPy and
  recovers the URDF link frame as ``T_com * T_local_inertial^-1`` from ``[0:4]``; then PyBullet
  and the CasADi FK agree to about 1e-15.
"""
import numpy as np
import pybullet
import pytest

from robot_model import URDF_PATH, load_model


def quaternion_product(a, b):
    """Hamilton product of (x, y, z, w) quaternions, in double precision."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz]


class PyBulletKinematics:
    """The model file loaded in PyBullet (DIRECT), posed from (base_p, base_rpy, q)."""

    def __init__(self, client: int):
        self.client = client
        self.body = pybullet.loadURDF(str(URDF_PATH), flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
                                      physicsClientId=client)
        n = pybullet.getNumJoints(self.body, physicsClientId=client)
        self.info = [pybullet.getJointInfo(self.body, j, physicsClientId=client) for j in range(n)]
        self.link_index = {info[12].decode(): j for j, info in enumerate(self.info)}
        self.revolute = [(info[1].decode(), j) for j, info in enumerate(self.info)
                         if info[2] == pybullet.JOINT_REVOLUTE]
        self.base_dynamics = pybullet.getDynamicsInfo(self.body, -1, physicsClientId=client)
        self.masses = [self.base_dynamics[0]] + [
            pybullet.getDynamicsInfo(self.body, j, physicsClientId=client)[0] for j in range(n)]

    def rotation(self, quaternion) -> np.ndarray:
        return np.array(pybullet.getMatrixFromQuaternion(quaternion)).reshape(3, 3)

    def pose(self, base_p, base_rpy, q, joint_index) -> None:
        base_quat = pybullet.getQuaternionFromEuler(list(base_rpy))
        local_p, local_quat = self.base_dynamics[3], self.base_dynamics[4]
        com_p = np.asarray(base_p) + self.rotation(base_quat) @ np.asarray(local_p)
        pybullet.resetBasePositionAndOrientation(self.body, com_p.tolist(),
                                                 quaternion_product(base_quat, local_quat),
                                                 physicsClientId=self.client)
        for name, j in self.revolute:
            pybullet.resetJointState(self.body, j, float(q[joint_index(name)]),
                                     physicsClientId=self.client)

    def link_frame(self, link: str):
        """URDF frame (p, R) of a link, from the double-precision CoM frame."""
        state = pybullet.getLinkState(self.body, self.link_index[link],
                                      computeForwardKinematics=True, physicsClientId=self.client)
        com_R, inertial_R = self.rotation(state[1]), self.rotation(state[3])
        R = com_R @ inertial_R.T
        return np.array(state[0]) - R @ np.array(state[2]), R

    def base_frame(self):
        com_p, com_quat = pybullet.getBasePositionAndOrientation(self.body,
                                                                 physicsClientId=self.client)
        R = self.rotation(com_quat) @ self.rotation(self.base_dynamics[4]).T
        return np.array(com_p) - R @ np.array(self.base_dynamics[3]), R

    def centre_of_mass(self) -> np.ndarray:
        com_p, _ = pybullet.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        states = pybullet.getLinkStates(self.body, list(range(len(self.info))),
                                        computeForwardKinematics=True, physicsClientId=self.client)
        positions = np.array([com_p] + [state[0] for state in states])
        masses = np.array(self.masses)
        return masses @ positions / masses.sum()


@pytest.fixture(scope="session")
def model():
    return load_model()


@pytest.fixture(scope="module")
def pybullet_kinematics():
    client = pybullet.connect(pybullet.DIRECT)
    try:
        yield PyBulletKinematics(client)
    finally:
        pybullet.disconnect(client)


@pytest.fixture
def rng():
    return np.random.default_rng(20100)
