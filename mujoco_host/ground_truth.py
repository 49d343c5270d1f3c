"""Simulator truth of the MuJoCo plant (the same `GroundTruth` as the PyBullet plant's, so
traces have the same `truth.*` columns)."""
from __future__ import annotations

import mujoco
import numpy as np

from pybullet_host.ground_truth import GroundTruth, row_of, tilt_of
from pybullet_host.rotations import rpy_from_matrix

from .sensors import base_state

_YZX, _ZXY = np.array([1, 2, 0]), np.array([2, 0, 1])


def update_kinematics(plant) -> None:
    """Poses, centres of mass and velocities of every body at the current state (after
    mj_step the data's positions are those of the step's start). Contacts and constraint
    forces are left as the last step computed them."""
    m, d = plant.model, plant.data
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    mujoco.mj_comVel(m, d)


def _measure(plant, zmp_height: float | None) -> dict:
    """The fields of GroundTruth that the trace holds (what `measure` and `measure_row`
    share)."""
    m, d = plant.model, plant.data
    update_kinematics(plant)
    mujoco.mj_subtreeVel(m, d)
    b = plant._base_body
    com = d.subtree_com[b].copy()
    com_vel = d.subtree_linvel[b].copy()
    body_pos, R_B, body_vel, omega = base_state(d)

    ct = plant.contacts()
    P, Fc, fn, link = ct["point"], ct["force"], ct["normal"], ct["link"]
    F = Fc.sum(axis=0)
    # sum of p x f, and the per-sole sums, in few numpy calls (12 points: calls are the cost)
    M = (P[:, _YZX] * Fc[:, _ZXY] - P[:, _ZXY] * Fc[:, _YZX]).sum(axis=0)
    if len(fn) and F[2] > 0:
        h = float(fn @ P[:, 2] / fn.sum()) if zmp_height is None else float(zmp_height)
        zmp = np.array([(h * F[0] - M[1]) / F[2], (M[0] + h * F[1]) / F[2], h])
    else:
        zmp = np.full(3, np.nan)
    load, cop, points = {}, {}, {}
    bodies = plant._contact_body
    on = link[:, None] == plant._contact_body_array[None, :]      # (n, 2): R, L
    loads = fn @ on
    counts = on.sum(axis=0)
    moments = (fn[:, None] * P).T @ on                              # (3, 2)
    for k, side in enumerate(bodies):
        load[side] = float(loads[k])
        points[side] = int(counts[k])
        cop[side] = moments[:, k] / loads[k] if loads[k] > 0 else np.full(3, np.nan)
    other = bool(counts.sum() < len(link))
    xpos, xmat = d.xpos, d.xmat
    sole_pos = {s: xpos[bd].copy() for s, bd in bodies.items()}
    sole_R = {s: xmat[bd].reshape(3, 3).copy() for s, bd in bodies.items()}
    return dict(t=plant.time, com=com, com_vel=com_vel, body_pos=body_pos, body_R=R_B,
                body_vel=body_vel, body_omega=omega, pelvis_tilt=tilt_of(R_B), zmp=zmp,
                contact_force=F, foot_load=load, foot_cop=cop, foot_points=points,
                sole_pos=sole_pos, sole_R=sole_R, bush=plant.bush_deflection(),
                other_contact=other)


def measure(plant, zmp_height: float | None) -> GroundTruth:
    """The truth of `plant` (a `mujoco_host.plant.Plant`) now; `zmp_height` as in
    Plant.ground_truth."""
    f = _measure(plant, zmp_height)
    d = plant.data
    return GroundTruth(
        body_rpy=rpy_from_matrix(f["body_R"]),
        foot_contact={side: f["foot_load"][side] > 0 for side in "RL"},
        chest_rpy=rpy_from_matrix(d.xmat[plant._chest_body].reshape(3, 3)),
        q=d.qpos[plant._qadr].copy(), dq=d.qvel[plant._dadr].copy(), tau=plant.servos.force(),
        **f)


def measure_row(plant, zmp_height: float | None, out: np.ndarray) -> None:
    """The trace row of `measure(plant, zmp_height).to_trace()` written into `out`
    (`TRUTH_COLUMNS` order)."""
    f = _measure(plant, zmp_height)
    row_of(f, plant.data.xmat[plant._chest_body].reshape(3, 3), out)
