"""CoM trajectory from a ZMP reference by preview control of the cart-table model.

Kajita et al., "Biped walking pattern generation by using preview control of zero-moment
point", ICRA 2003 (eq. 2-9), with the integral action of the standard augmented system of
Katayama et al. (1985).

Cart-table model, per horizontal axis, sampled with period dt, input the CoM jerk u held over
each period (exact discretisation of the triple integrator):

    x_{k+1} = A x_k + B u_k,   x = (c, c', c'')
    A = [[1, dt, dt^2/2], [0, 1, dt], [0, 0, 1]],   B = [dt^3/6, dt^2/2, dt]^T
    p_k = C x_k,   C = [1, 0, -z_c/g]            (the ZMP of the cart-table: p = c - z_c/g c'')

Augmented system (error e_k = p_k - r_k, increments Dx_k = x_k - x_{k-1}, Du_k = u_k - u_{k-1}):

    X_k = [e_k; Dx_k],  X_{k+1} = At X_k + Bt Du_k - It Dr_{k+1}
    At = [[1, C A], [0, A]],  Bt = [C B; B],  It = [1; 0; 0; 0]

Cost sum(Q_e e_k^2 + R Du_k^2); P from the discrete algebraic Riccati equation
(scipy.linalg.solve_discrete_are); with G = R + Bt^T P Bt and Ac = At - Bt K:

    K = G^-1 Bt^T P At                               (state feedback, incl. the integral gain)
    f_j = G^-1 Bt^T (Ac^T)^(j-1) P It,  j = 1..N     (preview gains on the future increments)
    Du_k = -K X_k + sum_j f_j Dr_{k+j}

the optimal control with the reference known N samples ahead (the LQ solution with a known
disturbance sequence -It Dr, truncated to the horizon). Summed from 0 to k it is the integral
form of Kajita 2003 eq. 5, u_k = -K_e sum_i e_i - K_x (x_k - x_{-1}) + sum_j f_j (r_{k+j} -
r_{j-1}); running the increments directly (from rest: x_{-1} = x_0, u_{-1} = 0) needs no
assumption about the reference before k = 0.

Kajita 2003 uses dt = 5 ms, Q_e = 1, R = 1e-6 and a preview of 1.6 s; those are the defaults.
Past the end of the reference it is held at its last value (the patterns end standing).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_discrete_are

GRAVITY = 9.81


@dataclass(frozen=True)
class CoMTrajectory:
    """Per sample (arrays (n, d), d the number of axes): CoM position, velocity,
    acceleration, the jerk applied over [t_k, t_k + dt), and the ZMP of the cart-table model
    p = c - z_c/g c''."""
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    zmp: np.ndarray


class PreviewController:
    """Preview-control gains of the cart-table model for a CoM height z_c (m), period dt (s),
    preview horizon preview_time (s), weights q_e (on the ZMP error) and r (on the jerk
    increment)."""

    def __init__(self, z_c: float, dt: float = 0.005, preview_time: float = 1.6,
                 q_e: float = 1.0, r: float = 1e-6, gravity: float = GRAVITY):
        if z_c <= 0 or dt <= 0 or preview_time <= 0:
            raise ValueError("z_c, dt and preview_time must be > 0")
        self.z_c, self.dt, self.gravity = float(z_c), float(dt), float(gravity)
        self.q_e, self.r = float(q_e), float(r)
        self.n_preview = int(round(preview_time / dt))

        self.A = np.array([[1.0, dt, dt * dt / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
        self.B = np.array([[dt ** 3 / 6.0], [dt * dt / 2.0], [dt]])
        self.C = np.array([[1.0, 0.0, -self.z_c / self.gravity]])

        At = np.zeros((4, 4))
        At[0, 0] = 1.0
        At[0, 1:] = (self.C @ self.A)[0]
        At[1:, 1:] = self.A
        Bt = np.vstack([self.C @ self.B, self.B])
        It = np.array([[1.0], [0.0], [0.0], [0.0]])
        Qt = self.q_e * (It @ It.T)
        Rt = np.array([[self.r]])

        P = solve_discrete_are(At, Bt, Qt, Rt)
        G = Rt + Bt.T @ P @ Bt
        self.K = np.linalg.solve(G, Bt.T @ P @ At)             # (1, 4): [K_e, K_x]
        self.closed_loop = At - Bt @ self.K                     # Ac
        # f_j = G^-1 Bt^T (Ac^T)^(j-1) P It, by the recursion X_j = Ac^T X_{j-1}.
        gains = np.empty(self.n_preview)
        X = P @ It
        for j in range(self.n_preview):
            gains[j] = np.linalg.solve(G, Bt.T @ X)[0, 0]
            X = self.closed_loop.T @ X
        self.preview_gains = gains
        self.P, self.At, self.Bt = P, At, Bt

    def track(self, zmp_ref, initial_state=None) -> CoMTrajectory:
        """CoM trajectory for the reference `zmp_ref` ((n,) or (n, d), m, one row per
        sample). initial_state (3, d): CoM (position, velocity, acceleration) at sample 0;
        default at rest on the first reference point (so e_0 = 0)."""
        ref = np.asarray(zmp_ref, dtype=float)
        one_axis = ref.ndim == 1
        ref = ref[:, None] if one_axis else ref
        n, d = ref.shape
        if initial_state is None:
            x = np.zeros((3, d))
            x[0] = ref[0]
        else:
            x = np.array(initial_state, dtype=float).reshape(3, d)

        # Future increments Dr_{k+j}, j = 1..N, with the reference held after its end.
        padded = np.vstack([ref, np.repeat(ref[-1:], self.n_preview, axis=0)])
        increments = np.diff(padded, axis=0)                   # increments[m] = r_{m+1} - r_m
        feedforward = np.empty((n, d))
        for axis in range(d):
            # sum_j f_j Dr_{k+j} = sum_j f_j increments[k + j - 1]
            feedforward[:, axis] = np.correlate(increments[:, axis], self.preview_gains,
                                                mode="valid")[:n]

        k_e, k_x = self.K[0, 0], self.K[0, 1:]
        position = np.empty((n, d))
        velocity = np.empty((n, d))
        acceleration = np.empty((n, d))
        jerk = np.empty((n, d))
        u = np.zeros(d)
        dx = np.zeros((3, d))                                    # at rest before sample 0
        for k in range(n):
            position[k], velocity[k], acceleration[k] = x
            e = (self.C @ x)[0] - ref[k]
            u = u - k_e * e - k_x @ dx + feedforward[k]
            jerk[k] = u
            x_next = self.A @ x + self.B @ u[None, :]
            dx = x_next - x
            x = x_next
        zmp = position - (self.z_c / self.gravity) * acceleration
        if one_axis:
            position, velocity, acceleration, jerk, zmp = (
                a[:, 0] for a in (position, velocity, acceleration, jerk, zmp))
        return CoMTrajectory(position, velocity, acceleration, jerk, zmp)
