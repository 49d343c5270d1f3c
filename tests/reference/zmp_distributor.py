"""ZMP distributor (paper III-C, eq. 4-13; docs/controller.md §2.7).

Polygons live in the horizontal plane, placed with the sole's position and yaw. Torques are in
the paper's eq. 6 convention tau_i = (p_i - p) x f_i (= minus the sensor moment).
"""
from dataclasses import dataclass

import numpy as np
from scipy.spatial import ConvexHull

from .ground_frame import DS, NONE, SS_L, SS_R
from .rotation import clamp, yaw

E_Z = np.array([0.0, 0.0, 1.0])


@dataclass
class SolePolygon:
    x_min: float
    x_max: float
    y_inner: float
    y_outer: float

    def y_range(self, side):
        """side 0 right: [-y_outer, y_inner]; 1 left: [-y_inner, y_outer] (sole frame)."""
        if side == 0:
            return -self.y_outer, self.y_inner
        return -self.y_inner, self.y_outer


def _rot2(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s], [s, c]])


def _local(sole_p, yaw_, p):
    return _rot2(yaw_).T @ (np.asarray(p, dtype=float)[0:2] - np.asarray(sole_p, dtype=float)[0:2])


def sole_polygon_contains(side, poly, sole_p, yaw_, p):
    lx, ly = _local(sole_p, yaw_, p)
    y_lo, y_hi = poly.y_range(side)
    return bool(poly.x_min <= lx <= poly.x_max and y_lo <= ly <= y_hi)


def sole_polygon_closest(side, poly, sole_p, yaw_, p):
    lx, ly = _local(sole_p, yaw_, p)
    y_lo, y_hi = poly.y_range(side)
    c = np.array([clamp(lx, poly.x_min, poly.x_max), clamp(ly, y_lo, y_hi)])
    return _rot2(yaw_) @ c + np.asarray(sole_p, dtype=float)[0:2]


@dataclass
class ZmpDistribution:
    p: np.ndarray            # (2,) the ZMP distributed, world x, y
    alpha: float
    f_z: np.ndarray          # (2,) vertical reference forces [right, left]
    tau: np.ndarray          # (2, 3) reference torques, world
    tau_sole: np.ndarray     # (2, 2) reference torques x, y in the sole frames
    case_neither: bool
    tau0_prime: tuple = None  # (tau_0x', tau_0y') of eq. 9-13 when case_neither


def shrunk(poly, margin):
    """The polygon shrunk by `margin` on every side; where it is narrower than 2 margin, to its
    centre line in that direction (the ZMP is kept `zmp.polygon_margin` inside the sole)."""
    mx = min(margin, 0.5 * (poly.x_max - poly.x_min))
    my = min(margin, 0.5 * (poly.y_inner + poly.y_outer))
    return SolePolygon(poly.x_min + mx, poly.x_max - mx, poly.y_inner - my, poly.y_outer - my)


def polygon_corners(side, poly, sole_p, yaw_):
    """The 4 corners of the polygon of `side` placed at sole_p with yaw_, world x, y."""
    y_lo, y_hi = poly.y_range(side)
    loc = np.array([[poly.x_min, y_lo], [poly.x_max, y_lo], [poly.x_max, y_hi],
                    [poly.x_min, y_hi]])
    return loc @ _rot2(yaw_).T + np.asarray(sole_p, dtype=float)[0:2]


def limit_to_hull(poly, margin, sole_p, yaws, p):
    """p limited to the convex hull of both soles, each shrunk by `margin` (p itself when
    inside, else the closest point of the hull's boundary); the hull by scipy's Qhull."""
    inner = shrunk(poly, margin)
    pts = np.vstack([polygon_corners(i, inner, sole_p[i], yaws[i]) for i in range(2)])
    hull = ConvexHull(pts)
    if np.all(hull.equations[:, :2] @ p + hull.equations[:, 2] <= 0.0):
        return p.copy()
    best, q_best = np.inf, None
    for a_i, b_i in hull.simplices:
        a, b = pts[a_i], pts[b_i]
        e = b - a
        t = clamp(float((p - a) @ e) / float(e @ e), 0.0, 1.0)
        q = a + t * e
        d = float((p - q) @ (p - q))
        if d < best:
            best, q_best = d, q
    return q_best


def zmp_distribute(p_ref, phase, sole_p, sole_R, poly, mass, g, margin=0.0, limit_ds=False):
    """margin: in single support the ZMP distributed is the point of the support polygon shrunk
    by `margin` closest to p_ref (p_ref itself when inside); with limit_ds in double support the
    point of the convex hull of both soles shrunk by `margin` closest to p_ref."""
    sole_p = np.asarray(sole_p, dtype=float)
    sole_R = np.asarray(sole_R, dtype=float)
    yaws = [yaw(sole_R[0]), yaw(sole_R[1])]
    p_ref = np.asarray(p_ref, dtype=float)[0:2]

    # limit to the (shrunk) support polygon in single support
    if phase in (SS_R, SS_L):
        side = 0 if phase == SS_R else 1
        inner = shrunk(poly, margin)
        if sole_polygon_contains(side, inner, sole_p[side], yaws[side], p_ref):
            p = p_ref.copy()
        else:
            p = sole_polygon_closest(side, inner, sole_p[side], yaws[side], p_ref)
    elif limit_ds:
        p = limit_to_hull(poly, margin, sole_p, yaws, p_ref)
    else:
        p = p_ref.copy()

    neither = False
    t0 = None
    if phase == SS_R:
        alpha = 1.0
    elif phase == SS_L:
        alpha = 0.0
    elif sole_polygon_contains(0, poly, sole_p[0], yaws[0], p):
        alpha = 1.0
    elif sole_polygon_contains(1, poly, sole_p[1], yaws[1], p):
        alpha = 0.0
    else:
        neither = True
        pR = sole_polygon_closest(0, poly, sole_p[0], yaws[0], p)
        pL = sole_polygon_closest(1, poly, sole_p[1], yaws[1], p)
        d = pL - pR
        n = float(np.hypot(d[0], d[1]))
        if n < 1e-9:
            alpha = 0.5
        else:
            t = float((p - pR) @ d) / (n * n)
            alpha = 1.0 - clamp(t, 0.0, 1.0)

    Mg = mass * g
    f = np.array([alpha * Mg * E_Z, (1.0 - alpha) * Mg * E_Z])
    p3 = np.array([p[0], p[1], 0.0])   # the z of p drops out: the forces are vertical
    arms = [sole_p[i] - p3 for i in range(2)]
    tau = np.zeros((2, 3))
    if not neither:
        # eq. 6 (single support, or double support with p in a polygon); NONE is treated as DS
        # (see the report: the spec names only SS and DS for the torque rule)
        for i in range(2):
            tau[i] = np.cross(arms[i], f[i])
    else:
        # eq. 8-13, eq. 9 in the sign convention of eq. 6
        tau0 = np.cross(arms[0], f[0]) + np.cross(arms[1], f[1])
        dy = sole_p[1, 0:2] - sole_p[0, 0:2]
        yp = np.array([dy[0], dy[1], 0.0]) / np.hypot(dy[0], dy[1])
        xp = np.cross(yp, E_Z)
        t0x, t0y = float(tau0 @ xp), float(tau0 @ yp)
        t0 = (t0x, t0y)
        tRy, tLy = alpha * t0y, (1.0 - alpha) * t0y
        if t0x < 0.0:
            tRx, tLx = t0x, 0.0
        else:
            tRx, tLx = 0.0, t0x
        tau[0] = tRx * xp + tRy * yp
        tau[1] = tLx * xp + tLy * yp
    tau_sole = np.array([(sole_R[i].T @ tau[i])[0:2] for i in range(2)])
    return ZmpDistribution(p=p, alpha=alpha, f_z=np.array([f[0][2], f[1][2]]), tau=tau,
                           tau_sole=tau_sole, case_neither=neither, tau0_prime=t0)
