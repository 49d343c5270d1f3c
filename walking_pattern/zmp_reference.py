"""The ZMP reference of a footstep plan, sampled on the pattern grid.

In single support the ZMP stays at one point of the support sole's polygon (its "ZMP point":
by default the centre of the polygon). In double support it moves from the ZMP point(s) it
comes from to the one(s) it goes to: p(s) = (1 - w(s)) p_start + w(s) p_end with w from 0 to 1.
Both ends lie in the polygons of the feet on the ground, so every sample is a convex
combination of points of the two polygons: inside their convex hull, the support polygon of
double support. Standing, the ZMP is the mean of the two ZMP points.

w(s) is either linear or the quintic smoothstep 10 s^3 - 15 s^4 + 6 s^5 (the default: zero
ZMP velocity and acceleration at the ends of double support, so the reference has a bounded
third difference and the preview controller tracks it more closely).

The polygon of a sole (docs/controller.md §1, sole frame): left x in [x_min, x_max],
y in [-y_inner, y_outer]; right x in [x_min, x_max], y in [-y_outer, y_inner]. A ZMP point is
given as (forward, outward) in the sole frame; outward is +y for the left foot, -y for the right.
"""
from __future__ import annotations

import math

import numpy as np

from .footsteps import FootstepPlan, Footstep

INTERPOLATIONS = ("smooth", "linear")


def polygon_centre_offset(sole) -> tuple:
    """(forward, outward) of the centre of the sole polygon (`sole`: x_min, x_max, y_inner,
    y_outer)."""
    return ((sole.x_min + sole.x_max) / 2.0, (sole.y_outer - sole.y_inner) / 2.0)


def check_offset_in_polygon(offset, sole) -> None:
    forward, outward = offset
    if not (sole.x_min <= forward <= sole.x_max and -sole.y_inner <= outward <= sole.y_outer):
        raise ValueError(f"ZMP point {offset} (forward, outward) is outside the sole polygon {sole}")


def zmp_point(footstep: Footstep, offset) -> np.ndarray:
    """World (x, y) of the ZMP point of a footstep; offset = (forward, outward), sole frame."""
    forward, outward = offset
    lateral = outward if footstep.side == "L" else -outward
    c, s = math.cos(footstep.yaw), math.sin(footstep.yaw)
    return np.array([footstep.x + c * forward - s * lateral, footstep.y + s * forward + c * lateral])


def blend_weight(s: np.ndarray, interpolation: str) -> np.ndarray:
    """w(s) for s in [0, 1]: from 0 to 1, monotonic, so p stays on the segment."""
    if interpolation == "linear":
        return s
    if interpolation == "smooth":
        return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
    raise ValueError(f"interpolation must be one of {INTERPOLATIONS}")


def zmp_reference(plan: FootstepPlan, sole, offset=None, interpolation: str = "smooth") -> np.ndarray:
    """(n_samples, 2) world ZMP reference of `plan`; `sole` the polygon figures, `offset`
    (forward, outward) of the ZMP point in the sole frame (default: the polygon centre)."""
    offset = polygon_centre_offset(sole) if offset is None else tuple(offset)
    check_offset_in_polygon(offset, sole)
    points = np.array([zmp_point(f, offset) for f in plan.footsteps])
    zmp = np.empty((plan.n_samples, 2))
    for phase in plan.phases:
        start = points[list(phase.zmp_start)].mean(axis=0)
        end = points[list(phase.zmp_end)].mean(axis=0)
        k = np.arange(phase.k_start, phase.k_end + 1)   # the end sample is the next phase's start
        w = blend_weight((k - phase.k_start) / (phase.k_end - phase.k_start), interpolation)
        zmp[phase.k_start:phase.k_end + 1] = start + w[:, None] * (end - start)
    return zmp
