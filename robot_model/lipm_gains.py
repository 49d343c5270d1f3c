"""Gain design of the LIPM tracking controller (IV-C, eq. 25-27) by pole placement, in CasADi SX.

Python API
----------
``lipm_gains_function() -> casadi.Function`` named ``hrp4c_lipm_gains`` (cached): inputs
``z_c, T_p, p1, p2, p3, g`` (scalars), output ``K[3]`` = (k1, k2, k3) such that
``eig(A - B K) = (p1, p2, p3)`` for eq. 25,
``A = [[0, 1, 0], [g/z_c, 0, -g/z_c], [0, 0, -1/T_p]]``, ``B = [0, 0, 1/T_p]^T``.
With the controller of eq. 26, ``u = p^{d*} = K (x^d - x) + p^d``, the error
``dx = x - x^d`` obeys eq. 27, ``d/dt dx = (A - B K) dx``.

``lipm_gains(z_c, T_p, p1, p2, p3, g) -> K (3,)`` (NumPy), and ``lipm_matrices(z_c, T_p, g)
-> (A (3, 3), B (3,))`` for checks.

Derivation (done by CasADi when the Function is built, not typed in): the coefficients of the
characteristic polynomial ``det(sI - (A - B K)) = s^3 + c2 s^2 + c1 s + c0`` are, by
``c2 = -tr M``, ``c1`` = the sum of the principal 2x2 minors, ``c0 = -det M``; for a single
input they are affine in K (checked), so matching them with those of
``(s - p1)(s - p2)(s - p3)`` is a 3x3 linear system, solved symbolically. The result is
polynomial in the poles, so it holds for any real poles, repeated ones included; it divides
only by T_p and g/z_c.
"""
import functools

import casadi as ca
import numpy as np

from .numpy_call import evaluate


def lipm_system(z_c, T_p, g):
    """A and B of eq. 25 (state x = [CoM, CoM velocity, ZMP], input u = p^{d*})."""
    w2 = g / z_c
    A = ca.vertcat(ca.horzcat(0, 1, 0), ca.horzcat(w2, 0, -w2), ca.horzcat(0, 0, -1 / T_p))
    B = ca.vertcat(0, 0, 1 / T_p)
    return A, B


def characteristic_coefficients(M):
    """(c2, c1, c0) of det(sI - M) = s^3 + c2 s^2 + c1 s + c0 for a 3x3 M.

    c2 = -trace, c1 = the sum of the principal 2x2 minors, c0 = -det (cofactors of row 0).
    Written so that every product takes at most one entry from each row: with K only in the
    last row of A - B K, the coefficients are then affine in K term by term.
    """
    minors = sum(M[i, i] * M[j, j] - M[i, j] * M[j, i] for i, j in ((0, 1), (0, 2), (1, 2)))
    det = (M[0, 0] * (M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1])
           - M[0, 1] * (M[1, 0] * M[2, 2] - M[1, 2] * M[2, 0])
           + M[0, 2] * (M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]))
    return ca.vertcat(-ca.trace(M), minors, -det)


@functools.lru_cache(maxsize=None)
def lipm_gains_function() -> ca.Function:
    z_c, T_p, p1, p2, p3, g = (ca.SX.sym(name) for name in ("z_c", "T_p", "p1", "p2", "p3", "g"))
    A, B = lipm_system(z_c, T_p, g)
    K = ca.SX.sym("K", 1, 3)
    coefficients = characteristic_coefficients(A - ca.mtimes(B, K))
    jacobian = ca.jacobian(coefficients, K)
    if ca.depends_on(jacobian, K):
        raise AssertionError("the characteristic polynomial must be affine in K (single input)")
    free = ca.substitute(coefficients, K, ca.SX.zeros(1, 3))
    desired = ca.vertcat(-(p1 + p2 + p3), p1 * p2 + p1 * p3 + p2 * p3, -p1 * p2 * p3)
    gains = ca.solve(jacobian, desired - free)
    return ca.Function("hrp4c_lipm_gains", [z_c, T_p, p1, p2, p3, g], [gains],
                       ["z_c", "T_p", "p1", "p2", "p3", "g"], ["K"])


def lipm_gains(z_c, T_p, p1, p2, p3, g):
    (K,) = evaluate(lipm_gains_function(), z_c, T_p, p1, p2, p3, g)
    return K


def lipm_matrices(z_c, T_p, g):
    A, B = lipm_system(ca.DM(z_c), ca.DM(T_p), ca.DM(g))
    return np.array(A), np.array(B).ravel()
