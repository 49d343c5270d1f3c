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

    @classmethod
    def from_row(cls, row: np.ndarray, body_R, sole_R: dict, q, dq, tau) -> "GroundTruth":
        """The GroundTruth of a truth row (`TRUTH_COLUMNS` order) and the fields the row does
        not hold; its `to_trace()` gives the row's values."""
        sides = {s: row[i:i + SIDE] for s, i in SIDE0.items()}
        return cls(
            t=float(row[0]), com=row[1:4].copy(), com_vel=row[4:7].copy(),
            body_pos=row[7:10].copy(), body_R=body_R, body_rpy=row[22:25].copy(),
            body_vel=row[10:13].copy(), body_omega=row[13:16].copy(),
            pelvis_tilt=float(row[28]), zmp=row[16:19].copy(), contact_force=row[19:22].copy(),
            foot_contact={s: bool(v[0]) for s, v in sides.items()},
            foot_load={s: float(v[1]) for s, v in sides.items()},
            foot_cop={s: v[3:6].copy() for s, v in sides.items()},
            foot_points={s: int(v[2]) for s, v in sides.items()},
            sole_pos={s: v[6:9].copy() for s, v in sides.items()}, sole_R=sole_R,
            bush={s: v[12:15].copy() for s, v in sides.items()}, chest_rpy=row[25:28].copy(),
            other_contact=bool(row[59]), q=q, dq=dq, tau=tau)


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
# row: after truth.t, 3-vectors up to the pelvis tilt (28), then 15 values per sole from SIDE0.
TRUTH_COLUMNS = _truth_columns()
SIDE = 15
SIDE0 = {"R": 29, "L": 29 + SIDE}


def rpy_into(out: np.ndarray, i: int, R) -> None:
    """`rpy_from_matrix(R)` written into out[i:i + 3]."""
    r = R.ravel().tolist()
    out[i] = math.atan2(r[7], r[8])
    out[i + 1] = math.atan2(-r[6], math.hypot(r[7], r[8]))
    out[i + 2] = math.atan2(r[3], r[0])


def tilt_of(R) -> float:
    """rad, the angle between the z axis of R and the world vertical."""
    return float(math.acos(max(-1.0, min(1.0, R[2, 2]))))


def measure_row(plant, zmp_height: float | None, out: np.ndarray) -> tuple:
    """The trace row of `measure(plant, zmp_height).to_trace()` computed into `out`
    (`TRUTH_COLUMNS` order); returns the frames the row holds as angles, (R of the BODY,
    {side: R of the sole})."""
    cid, rob = plant.cid, plant.robot
    c, qc = p.getBasePositionAndOrientation(rob, physicsClientId=cid)
    vc, wc = p.getBaseVelocity(rob, physicsClientId=cid)
    lss = p.getLinkStates(rob, plant._links, computeLinkVelocity=1, computeForwardKinematics=1,
                          physicsClientId=cid)
    n = len(lss) + 1
    coms = np.fromiter(chain(c, *(ls[0] for ls in lss)), float, 3 * n).reshape(n, 3)
    vels = np.fromiter(chain(vc, *(ls[6] for ls in lss)), float, 3 * n).reshape(n, 3)
    out[0] = plant.time
    out[1:4] = plant._mass @ coms / plant.mass
    out[4:7] = plant._mass @ vels / plant.mass
    R_B = matrix_of_quaternion(qc) @ plant._base_Ri.T
    omega = np.array(wc)
    r = R_B @ plant._base_c
    out[7:10] = np.array(c) - r
    out[10:13] = np.array(vc) - cross(omega, r)
    out[13:16] = omega

    ct = loaded_contacts(cid, rob, plant.terrain_ids)
    P, Fc, fn, link = ct["point"], ct["force"], ct["normal"], ct["link"]
    F = Fc.sum(axis=0)
    M = np.array([P[:, 1] @ Fc[:, 2] - P[:, 2] @ Fc[:, 1], P[:, 2] @ Fc[:, 0] - P[:, 0] @ Fc[:, 2],
                  P[:, 0] @ Fc[:, 1] - P[:, 1] @ Fc[:, 0]])  # sum of p x f
    if len(fn) and F[2] > 0:
        h = float(fn @ P[:, 2] / fn.sum()) if zmp_height is None else float(zmp_height)
        out[16] = (h * F[0] - M[1]) / F[2]
        out[17] = (M[0] + h * F[1]) / F[2]
        out[18] = h
    else:
        out[16:19] = np.nan
    out[19:22] = F
    rpy_into(out, 22, R_B)
    rpy_into(out, 25, matrix_of_quaternion(lss[plant._chest_idx][5]))
    out[28] = tilt_of(R_B)
    bush = plant.bush_deflection()
    sole_R = {}
    for side, l in plant._contact_idx.items():
        i = SIDE0[side]
        mask = link == l
        load = float(fn[mask].sum())
        out[i] = load > 0
        out[i + 1] = load
        out[i + 2] = int(mask.sum())
        if load > 0:
            out[i + 3:i + 6] = fn[mask] @ P[mask] / load
        else:
            out[i + 3:i + 6] = np.nan
        ls = lss[l]  # plant._links == range(n): link l is at position l
        out[i + 6:i + 9] = ls[4]
        sole_R[side] = R = matrix_of_quaternion(ls[5])
        rpy_into(out, i + 9, R)
        out[i + 12:i + 15] = bush[side]
    soles = set(plant._contact_idx.values())
    out[59] = any(k not in soles for k in link.tolist())
    return R_B, sole_R


def measure(plant, zmp_height: float | None) -> GroundTruth:
    """The truth of `plant` (a `plant.Plant`) now; `zmp_height` as in Plant.ground_truth."""
    row = np.empty(len(TRUTH_COLUMNS))
    R_B, sole_R = measure_row(plant, zmp_height, row)
    q, dq, tau = plant.joint_states()
    return GroundTruth.from_row(row, R_B, sole_R, q=q, dq=dq, tau=tau)
