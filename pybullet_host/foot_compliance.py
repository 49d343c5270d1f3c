"""The foot bush in the physics loop: a spring-damper torque (force) on each bush joint, every
physics step.

PyBullet has no joint springs: its motors are velocity-level constraints that hold a load
rigidly. The bush is therefore explicit, tau = -K q - C dq/dt per joint from the state at the
start of the step, with the plate's armature (`plant_description.Bush.armature`) making the
explicit integration stable at the 1 ms step. Each bush joint's default velocity motor is
switched off (a motor of force 0), or PyBullet would hold it rigid.
"""
from __future__ import annotations

import numpy as np
import pybullet as p

from .plant_description import Bush, PlantDescription
from .plant_model import HINGE_LINK_MASS


def moved_mass(bush: Bush) -> float:
    """kg below the bush's vertical joint: the sole plate and the two hinge links."""
    return bush.plate_mass + 2 * HINGE_LINK_MASS


def stable_physics_dt(description: PlantDescription, dt: float = 1e-3) -> float:
    """The physics step for this plant: dt, or dt / n where its bush's explicit vertical spring
    needs a shorter one (Bush.stable_dt; FootBush refuses a longer one)."""
    bush = description.bush
    return dt if bush is None else bush.stable_dt(moved_mass(bush), dt)


class FootBush:
    """The bushes of both feet. `joints`: PyBullet joint indices, per side (z, roll, pitch)."""

    def __init__(self, cid: int, robot: int, joints: dict, bush: Bush, dt: float):
        # The explicit vertical spring on the plate (moved_mass kg below the bush's vertical
        # joint) diverges past a stability bound (Bush.explicit_decay): a foot in the air then
        # flies apart within a few steps. Refuse such a plant rather than simulate it.
        m = moved_mass(bush)
        safe = bush.stable_dt(m, dt)
        if safe < dt:
            raise ValueError(
                f"the foot bush's vertical spring ({bush.vertical_stiffness:g} N/m, "
                f"{bush.vertical_damping:g} N.s/m on the {m:g} kg below it) does not "
                f"integrate stably at a physics step of {dt:g} s (a disturbance of the plate "
                f"grows or decays by x {bush.explicit_decay(dt, m):.2f} a step): use a "
                f"physics step of at most {safe:g} s (physics_dt, --physics-dt)")
        self.cid, self.robot = cid, robot
        self.sides = tuple(joints)
        self.index = [j for side in self.sides for j in joints[side]]
        per_side_K = [bush.vertical_stiffness, bush.roll_stiffness, bush.pitch_stiffness]
        per_side_C = [bush.vertical_damping, bush.roll_damping, bush.pitch_damping]
        self.K = np.array(per_side_K * len(self.sides))
        self.C = np.array(per_side_C * len(self.sides))
        self._zero = [0.0] * len(self.index)
        self.release_motors()

    def release_motors(self) -> None:
        p.setJointMotorControlArray(self.robot, self.index, p.VELOCITY_CONTROL,
                                    forces=self._zero, physicsClientId=self.cid)

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """(deflection, rate) of every bush joint: per side z (m, + compressed), roll, pitch
        (rad): the sole plate relative to the F/T sensor frame."""
        st = p.getJointStates(self.robot, self.index, physicsClientId=self.cid)
        return (np.fromiter((s[0] for s in st), float, len(st)),
                np.fromiter((s[1] for s in st), float, len(st)))

    def apply(self) -> None:
        """The bush's torques for the coming physics step."""
        q, v = self.state()
        tau = -self.K * q - self.C * v
        p.setJointMotorControlArray(self.robot, self.index, p.TORQUE_CONTROL,
                                    forces=tau.tolist(), physicsClientId=self.cid)

    def reset(self) -> None:
        """At rest, undeflected."""
        for j in self.index:
            p.resetJointState(self.robot, j, 0.0, 0.0, physicsClientId=self.cid)
