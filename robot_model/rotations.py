"""Rotation matrices as CasADi SX expressions, and their Euler-angle inverse.

- ``rot_x(a)``, ``rot_y(a)``, ``rot_z(a)``: elementary rotations.
- ``rot_axis(axis, angle)``: rotation about a unit axis (exact elementary rotation for a
  coordinate axis, so a revolute joint about y gives exactly ``cos`` on the diagonal).
- ``rpy_to_matrix(rpy)``: ``Rz(yaw) Ry(pitch) Rx(roll)`` (docs/controller.md §1).
- ``euler_angles(R, axes)``: angles ``(a, b, c)`` with ``R = R_i(a) R_j(b) R_k(c)`` for three
  distinct coordinate axes ``(i, j, k)`` (0 = x, 1 = y, 2 = z); the middle angle in
  ``[-pi/2, pi/2]``. Used by the hip and chest IK.

Everything accepts SX symbols (and plain floats), and returns SX.
"""
import casadi as ca
import numpy as np


def rot_x(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))


def rot_y(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def rot_z(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


ELEMENTARY = (rot_x, rot_y, rot_z)


def coordinate_axis(axis) -> int | None:
    """0, 1, 2 if `axis` is +x, +y, +z exactly, else None."""
    axis = np.asarray(axis, dtype=float)
    for k in range(3):
        if np.array_equal(axis, np.eye(3)[k]):
            return k
    return None


def rot_axis(axis, angle):
    k = coordinate_axis(axis)
    if k is not None:
        return ELEMENTARY[k](angle)
    # Rodrigues: R = c I + s [n]x + (1 - c) n n^T.
    n = ca.DM(np.asarray(axis, dtype=float))
    c, s = ca.cos(angle), ca.sin(angle)
    return c * ca.DM.eye(3) + s * ca.skew(n) + (1 - c) * ca.mtimes(n, n.T)


def rpy_to_matrix(rpy):
    return ca.mtimes([rot_z(rpy[2]), rot_y(rpy[1]), rot_x(rpy[0])])


def euler_angles(R, axes):
    """Inverse of R = R_i(a) R_j(b) R_k(c) for distinct (i, j, k).

    With e = +1 for a cyclic (i, j, k) and -1 otherwise: R[i,k] = e sin b,
    (R[j,k], R[k,k]) = cos b (-e sin a, cos a) and (R[i,j], R[i,i]) = cos b (-e sin c, cos c).
    Every angle is an atan2, so no input gives NaN.
    """
    i, j, k = axes
    if sorted(axes) != [0, 1, 2]:
        raise ValueError(f"axes must be a permutation of (0, 1, 2), got {axes}")
    e = 1.0 if (j - i) % 3 == 1 else -1.0
    b = ca.atan2(e * R[i, k], ca.hypot(R[j, k], R[k, k]))
    a = ca.atan2(-e * R[j, k], R[k, k])
    c = ca.atan2(-e * R[i, j], R[i, i])
    return a, b, c
