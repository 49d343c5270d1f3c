"""Simulator truth of the plant, for traces and validation only (never an FMU input)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import chain

import numpy as np
import pybullet as p

from .contact import loaded_contacts
from .rotations import cross, matrix_of_quaternion, rpy_from_matrix


@dataclass
class GroundTruth:
    """World frame, SI.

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
    foot_points         : per sole, the number of loaded contact points
    sole_pos, sole_R    : per sole, the pose of the link that touches the ground (the sole
                          plate below the bush; the F/T sensor frame on the rigid plant)
    bush                : per sole, the bush deflection (z m, roll, pitch rad; nan without bush)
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
    foot_points: dict
    sole_pos: dict
    sole_R: dict
    bush: dict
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
            out[f"truth.points.{s}"] = float(self.foot_points[s])
            for a, v in zip("xyz", self.foot_cop[s]):
                out[f"truth.cop.{s}.{a}"] = float(v)
            for a, v in zip("xyz", self.sole_pos[s]):
                out[f"truth.sole.{s}.{a}"] = float(v)
            for a, v in zip(("roll", "pitch", "yaw"), rpy_from_matrix(self.sole_R[s])):
                out[f"truth.sole.{s}.{a}"] = float(v)
            for a, v in zip(("z", "roll", "pitch"), self.bush[s]):
                out[f"truth.bush.{s}.{a}"] = float(v)
        out["truth.other_contact"] = float(self.other_contact)
        return out


def _truth_columns() -> tuple:
    """The names of `GroundTruth.to_trace`, in its order."""
    names = ["truth.t"]
    for name in ("com", "com_vel", "body", "body_vel", "body_omega", "zmp", "force"):
        names += [f"truth.{name}.{a}" for a in "xyz"]
    names += [f"truth.body.{a}" for a in ("roll", "pitch", "yaw")]
    names += [f"truth.chest.{a}" for a in ("roll", "pitch", "yaw")]
    names.append("truth.pelvis_tilt")
    for s in "RL":
        names += [f"truth.contact.{s}", f"truth.load.{s}", f"truth.points.{s}"]
        names += [f"truth.cop.{s}.{a}" for a in "xyz"]
        names += [f"truth.sole.{s}.{a}" for a in "xyz"]
        names += [f"truth.sole.{s}.{a}" for a in ("roll", "pitch", "yaw")]
        names += [f"truth.bush.{s}.{a}" for a in ("z", "roll", "pitch")]
    names.append("truth.other_contact")
    return tuple(names)


# The trace's truth columns (the keys of GroundTruth.to_trace, in order), and the layout of the
# row that `fill_row` writes: the first 28 values after truth.t are 3-vectors, then per sole 15.
TRUTH_COLUMNS = _truth_columns()
_SIDE = 15
_SIDE0 = {"R": 29, "L": 29 + _SIDE}


def fill_row(out: np.ndarray, t: float, com, com_vel, body_pos, body_vel, omega, zmp, force,
             body_R, chest_R, pelvis_tilt: float, load: dict, points: dict, cop: dict,
             sole_pos: dict, sole_R: dict, bush: dict, other: bool) -> None:
    """Write the truth row (`TRUTH_COLUMNS` order, the values of `GroundTruth.to_trace`) into
    `out`: the vector path of the master's trace, without the per-tick dict."""
    out[0] = t
    out[1:4] = com
    out[4:7] = com_vel
    out[7:10] = body_pos
    out[10:13] = body_vel
    out[13:16] = omega
    out[16:19] = zmp
    out[19:22] = force
    out[22:25] = rpy_from_matrix(body_R)
    out[25:28] = rpy_from_matrix(chest_R)
    out[28] = pelvis_tilt
    for s, i in _SIDE0.items():
        out[i] = load[s] > 0
        out[i + 1] = load[s]
        out[i + 2] = points[s]
        out[i + 3:i + 6] = cop[s]
        out[i + 6:i + 9] = sole_pos[s]
        out[i + 9:i + 12] = rpy_from_matrix(sole_R[s])
        out[i + 12:i + 15] = bush[s]
    out[59] = other


def tilt_of(R) -> float:
    """rad, the angle between the z axis of R and the world vertical."""
    return float(math.acos(max(-1.0, min(1.0, R[2, 2]))))


def _measure(plant, zmp_height: float | None) -> tuple:
    """What both `measure` and `measure_row` read: (fields of GroundTruth shared by the trace,
    the link states)."""
    cid, rob = plant.cid, plant.robot
    c, qc = p.getBasePositionAndOrientation(rob, physicsClientId=cid)
    vc, wc = p.getBaseVelocity(rob, physicsClientId=cid)
    lss = p.getLinkStates(rob, plant._links, computeLinkVelocity=1, computeForwardKinematics=1,
                          physicsClientId=cid)
    n = len(lss) + 1
    coms = np.fromiter(chain(c, *(ls[0] for ls in lss)), float, 3 * n).reshape(n, 3)
    vels = np.fromiter(chain(vc, *(ls[6] for ls in lss)), float, 3 * n).reshape(n, 3)
    com = plant._mass @ coms / plant.mass
    com_vel = plant._mass @ vels / plant.mass
    R_B = matrix_of_quaternion(qc) @ plant._base_Ri.T
    omega = np.array(wc)
    r = R_B @ plant._base_c
    body_pos = np.array(c) - r
    body_vel = np.array(vc) - cross(omega, r)

    ct = loaded_contacts(cid, rob, plant.terrain_ids)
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
    load, cop, points = {}, {}, {}
    for side, l in plant._contact_idx.items():
        mask = ct["link"] == l
        load[side] = float(fn[mask].sum())
        points[side] = int(mask.sum())
        cop[side] = (fn[mask] @ ct["point"][mask] / load[side]) if load[side] > 0 \
            else np.full(3, np.nan)
    soles = set(plant._contact_idx.values())
    other = any(l not in soles for l in ct["link"].tolist())

    sole_pos, sole_R = {}, {}
    for s, l in plant._contact_idx.items():
        ls = lss[l]  # plant._links == range(n): link l is at position l
        sole_pos[s] = np.array(ls[4])
        sole_R[s] = matrix_of_quaternion(ls[5])
    fields = dict(t=plant.time, com=com, com_vel=com_vel, body_pos=body_pos, body_R=R_B,
                  body_vel=body_vel, body_omega=omega, pelvis_tilt=tilt_of(R_B), zmp=zmp,
                  contact_force=F, foot_load=load, foot_cop=cop, foot_points=points,
                  sole_pos=sole_pos, sole_R=sole_R, bush=plant.bush_deflection(),
                  other_contact=other)
    return fields, lss


def measure(plant, zmp_height: float | None) -> GroundTruth:
    """The truth of `plant` (a `plant.Plant`) now; `zmp_height` as in Plant.ground_truth."""
    f, lss = _measure(plant, zmp_height)
    states = p.getJointStates(plant.robot, plant._joint_idx, physicsClientId=plant.cid)
    return GroundTruth(
        body_rpy=rpy_from_matrix(f["body_R"]),
        foot_contact={side: f["foot_load"][side] > 0 for side in "RL"},
        chest_rpy=rpy_from_matrix(matrix_of_quaternion(lss[plant._chest_idx][5])),
        q=np.array([s[0] for s in states]), dq=np.array([s[1] for s in states]),
        tau=np.array([s[3] for s in states]), **f)


def row_of(f: dict, chest_R, out: np.ndarray) -> None:
    """`fill_row` from the shared fields of GroundTruth (`_measure`'s dict)."""
    fill_row(out, f["t"], f["com"], f["com_vel"], f["body_pos"], f["body_vel"],
             f["body_omega"], f["zmp"], f["contact_force"], f["body_R"], chest_R,
             f["pelvis_tilt"], f["foot_load"], f["foot_points"], f["foot_cop"], f["sole_pos"],
             f["sole_R"], f["bush"], f["other_contact"])


def measure_row(plant, zmp_height: float | None, out: np.ndarray) -> None:
    """The trace row of `measure(plant, zmp_height).to_trace()` written into `out`
    (`TRUTH_COLUMNS` order), without the joint states and the dicts the trace does not hold."""
    f, lss = _measure(plant, zmp_height)
    row_of(f, matrix_of_quaternion(lss[plant._chest_idx][5]), out)
