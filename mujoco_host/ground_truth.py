"""Simulator truth of the MuJoCo plant (the same `GroundTruth` as the PyBullet plant's, so
traces have the same `truth.*` columns). `measure_row` is the reference; the master's loop
takes the row from truth_row.c (`TruthRow`) where the native library is built."""
from __future__ import annotations

import ctypes
import math

import mujoco
import numpy as np

from pybullet_host.ground_truth import SIDE0, TRUTH_COLUMNS, GroundTruth, rpy_into, tilt_of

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


def measure_row(plant, zmp_height: float | None, out: np.ndarray) -> tuple:
    """The trace row of `measure(plant, zmp_height).to_trace()` computed into `out`
    (`TRUTH_COLUMNS` order); returns the frames the row holds as angles, (R of the BODY,
    {side: R of the sole}), views of the data."""
    m, d = plant.model, plant.data
    update_kinematics(plant)
    mujoco.mj_subtreeVel(m, d)
    b = plant._base_body
    out[0] = plant.time
    out[1:4] = d.subtree_com[b]
    out[4:7] = d.subtree_linvel[b]
    body_pos, R_B, body_vel, omega = base_state(d)
    out[7:10] = body_pos
    out[10:13] = body_vel
    out[13:16] = omega

    ct = plant.contacts()
    P, Fc, fn, link = ct["point"], ct["force"], ct["normal"], ct["link"]
    F = Fc.sum(axis=0)
    # sum of p x f, and the per-sole sums, in few numpy calls (12 points: calls are the cost)
    M = (P[:, _YZX] * Fc[:, _ZXY] - P[:, _ZXY] * Fc[:, _YZX]).sum(axis=0)
    if len(fn) and F[2] > 0:
        h = float(fn @ P[:, 2] / fn.sum()) if zmp_height is None else float(zmp_height)
        out[16] = (h * F[0] - M[1]) / F[2]
        out[17] = (M[0] + h * F[1]) / F[2]
        out[18] = h
    else:
        out[16:19] = np.nan
    out[19:22] = F
    rpy_into(out, 22, R_B)
    xpos, xmat = d.xpos, d.xmat
    rpy_into(out, 25, xmat[plant._chest_body])
    out[28] = tilt_of(R_B)
    on = link[:, None] == plant._contact_body_array[None, :]      # (n, 2): R, L
    loads = (fn @ on).tolist()
    counts = on.sum(axis=0)
    moments = (fn[:, None] * P).T @ on                              # (3, 2)
    bush = plant.bush_deflection()
    sole_R = {}
    for k, (side, bd) in enumerate(plant._contact_body.items()):
        i = SIDE0[side]
        out[i] = loads[k] > 0
        out[i + 1] = loads[k]
        out[i + 2] = counts[k]
        if loads[k] > 0:
            out[i + 3:i + 6] = moments[:, k] / loads[k]
        else:
            out[i + 3:i + 6] = np.nan
        out[i + 6:i + 9] = xpos[bd]
        sole_R[side] = R = xmat[bd].reshape(3, 3)
        rpy_into(out, i + 9, R)
        out[i + 12:i + 15] = bush[side]
    out[59] = counts.sum() < len(link)
    return R_B, sole_R


def measure(plant, zmp_height: float | None) -> GroundTruth:
    """The truth of `plant` (a `mujoco_host.plant.Plant`) now; `zmp_height` as in
    Plant.ground_truth. Its row is the plant's (`Plant._measure_row`: truth_row.c where it is
    built), so the GroundTruth's trace values are the master's row bit for bit."""
    row = np.empty(len(TRUTH_COLUMNS))
    d = plant.data
    if plant._truth_row is not None:
        plant._truth_row.into(plant, zmp_height, row)
        _, R_B, _, _ = base_state(d)
        sole_R = {s: d.xmat[b].reshape(3, 3) for s, b in plant._contact_body.items()}
    else:
        R_B, sole_R = measure_row(plant, zmp_height, row)
    return GroundTruth.from_row(row, R_B, {s: R.copy() for s, R in sole_R.items()},
                                q=d.qpos[plant._qadr].copy(), dq=d.qvel[plant._dadr].copy(),
                                tau=plant.servos.force())


class _Layout(ctypes.Structure):
    _fields_ = [("base_body", ctypes.c_int), ("chest_body", ctypes.c_int),
                ("sole_body", ctypes.c_int * 2), ("has_bush", ctypes.c_int),
                ("bush_qadr", (ctypes.c_int * 3) * 2)]


def declare(lib) -> None:
    lib.truth_row.restype = None
    lib.truth_row.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.POINTER(_Layout),
                              ctypes.c_double, ctypes.c_double,
                              ctypes.POINTER(ctypes.c_double)]
    lib.truth_row_columns.restype = ctypes.c_int
    if lib.truth_row_columns() != len(TRUTH_COLUMNS):
        raise RuntimeError(f"truth_row.c writes {lib.truth_row_columns()} columns, "
                           f"TRUTH_COLUMNS has {len(TRUTH_COLUMNS)}")


class TruthRow:
    """truth_row.c bound to one plant: `into(plant, zmp_height, out)` writes the row of
    `measure_row(plant, zmp_height, out)` (the same values up to the order of the sums)."""

    def __init__(self, lib, plant):
        self.lib = lib
        sole = [plant._contact_body[s] for s in ("R", "L")]
        bush = [[0, 0, 0], [0, 0, 0]]
        if plant.bush is not None:
            for k, s in enumerate(("R", "L")):
                i = plant.bush.sides.index(s)
                bush[k] = [int(a) for a in plant.bush.qadr[3 * i:3 * i + 3]]
        self.layout = _Layout(plant._base_body, plant._chest_body, (ctypes.c_int * 2)(*sole),
                              int(plant.bush is not None),
                              ((ctypes.c_int * 3) * 2)(*[(ctypes.c_int * 3)(*b) for b in bush]))
        self._layout_ref = ctypes.byref(self.layout)
        self._m, self._d = plant.model._address, plant.data._address
        self._out = None

    def into(self, plant, zmp_height: float | None, out: np.ndarray) -> None:
        if self._out is None or self._out[0] is not out:
            if (out.dtype != np.float64 or not out.flags.c_contiguous
                    or out.size < len(TRUTH_COLUMNS)):
                raise ValueError("the truth row must be a contiguous float64 vector of "
                                 f"{len(TRUTH_COLUMNS)}")
            self._out = (out, out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
        self.lib.truth_row(self._m, self._d, self._layout_ref, plant.time,
                           math.nan if zmp_height is None else float(zmp_height), self._out[1])
