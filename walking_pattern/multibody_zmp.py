"""The ZMP of the whole multibody model moving along a pattern, and the second stage of the
preview control that corrects the pattern's CoM for it (Kajita et al., ICRA 2003, IV-B).

Why: the preview control plans the CoM of a cart-table (all mass at one point at height z_c).
The robot's real ZMP for the same CoM motion differs: the swing leg's acceleration, the vertical
motion of the links and the rate of change of every link's own angular momentum. Measured on
this model (outdoor walk, 0.2 m / 1.2 s): the multibody ZMP of the generated pattern differs
from its reference by about 20 mm RMS sagittally, as much as the stabilizer's whole ZMP
tracking budget. A robot that followed such a pattern exactly would miss its ZMP reference by
that much, and the stabilizer, which sees the difference as a CoM error, corrects it all the
time.

Multibody ZMP on flat ground (z = 0), links i with mass m_i, CoM c_i = (x_i, y_i, z_i) and
angular momentum about their own CoM L_i = R_i I_i R_i^T w_i (Kajita's "Humanoid Robots",
eq. 3.55):

    p_x = (sum m_i (z_i'' + g) x_i - sum m_i x_i'' z_i - sum L_i,y') / sum m_i (z_i'' + g)
    p_y = (sum m_i (z_i'' + g) y_i - sum m_i y_i'' z_i + sum L_i,x') / sum m_i (z_i'' + g)

derivatives by central differences of the sampled pattern (w_i from R_i' R_i^T).

Second stage (ICRA 2003, Fig. 8): the ZMP error e = p_ref - p_multibody is run through the same
preview controller; its CoM answer is added to the planned CoM and the pelvis placed again. The
correction is small against the step (millimetres), so the error of the corrected pattern is
the second-order remainder; `correct_com` repeats the stage `passes` times.
"""
from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from robot_model import load_model
from robot_model.kinematics import link_frames
from robot_model.numpy_call import evaluate
from robot_model.rotations import rpy_to_matrix

from .preview_control import GRAVITY


@functools.lru_cache(maxsize=None)
def link_state_function(model=None) -> ca.Function:
    """(base_p, base_rpy, q) -> (link CoMs 3 x L, link rotations 9 x L, column-major), in
    the model file's link order."""
    model = model or load_model()
    base_p = ca.SX.sym("base_p", 3)
    base_rpy = ca.SX.sym("base_rpy", 3)
    q = ca.SX.sym("q", model.nj)
    frames = link_frames(model, base_p, rpy_to_matrix(base_rpy), q)
    coms, rotations = [], []
    for name, link in model.links.items():
        p, R = frames[name]
        coms.append(p + ca.mtimes(R, ca.DM(link.com)))
        rotations.append(ca.reshape(R, 9, 1))
    return ca.Function("hrp4c_link_states", [base_p, base_rpy, q],
                       [ca.horzcat(*coms), ca.horzcat(*rotations)],
                       ["base_p", "base_rpy", "q"], ["com", "R"])


def _central_difference(a: np.ndarray, dt: float) -> np.ndarray:
    """First derivative along axis 0; one-sided at the ends (the patterns start and end at
    rest, where it is zero anyway)."""
    return np.gradient(a, dt, axis=0)


def multibody_zmp(base: np.ndarray, q: np.ndarray, dt: float, gravity: float = GRAVITY,
                  model=None) -> np.ndarray:
    """(N, 2) ZMP on the plane z = 0 of the whole model moving through the poses
    (base (N, 6): x, y, z, roll, pitch, yaw; q (N, 42)), sampled every dt."""
    model = model or load_model()
    com, rot = evaluate(link_state_function(model), base[:, :3], base[:, 3:], q)
    n, n_links = len(base), len(model.links)
    com = com.reshape(n, 3, n_links).transpose(0, 2, 1)                 # (N, L, 3)
    R = rot.reshape(n, 9, n_links).transpose(0, 2, 1).reshape(n, n_links, 3, 3)
    R = R.transpose(0, 1, 3, 2)                                         # column-major -> R
    mass = np.array([link.mass for link in model.links.values()])
    inertia = np.stack([link.inertia for link in model.links.values()])  # (L, 3, 3), link axes

    acc = _central_difference(_central_difference(com, dt), dt)
    # w^ = R' R^T, the world-frame angular velocity of each link (matmul, not einsum: 5x faster)
    Rt = R.swapaxes(-1, -2)
    W = _central_difference(R, dt) @ Rt
    omega = 0.5 * np.stack([W[..., 2, 1] - W[..., 1, 2], W[..., 0, 2] - W[..., 2, 0],
                            W[..., 1, 0] - W[..., 0, 1]], axis=-1)
    angular_momentum = (R @ inertia @ Rt @ omega[..., None])[..., 0]       # (N, L, 3)
    L_dot = _central_difference(angular_momentum.sum(axis=1), dt)

    weight = mass * (acc[..., 2] + gravity)                                # (N, L)
    fz = weight.sum(axis=1)
    mx = (weight * com[..., 0]).sum(axis=1) - (mass * acc[..., 0] * com[..., 2]).sum(axis=1)
    my = (weight * com[..., 1]).sum(axis=1) - (mass * acc[..., 1] * com[..., 2]).sum(axis=1)
    return np.column_stack([(mx - L_dot[:, 1]) / fz, (my + L_dot[:, 0]) / fz])
