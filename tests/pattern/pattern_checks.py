"""Geometry and table helpers of the pattern tests, written independently of walking_pattern:
sole polygons from docs/controller.md §1, containment by scipy's convex hull, the FMU's input
names from modelDescription/variables.csv."""
import csv
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull

ROOT = Path(__file__).resolve().parents[2]
VARIABLES_CSV = ROOT / "modelDescription" / "variables.csv"

# Coordinates of the patterns are below 10 m and each computed value carries a few ulps of
# rounding: 10 m * 2.2e-16 * 10 ulps = 2.2e-14 m; containment is checked to 1e-12 m.
GEOMETRY_TOL = 1e-12


def rot2(yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


def sole_corners(x, y, yaw, side, sole):
    """World corners of a flat sole polygon (docs/controller.md §1)."""
    if side == "L":
        y_lo, y_hi = -sole.y_inner, sole.y_outer
    else:
        y_lo, y_hi = -sole.y_outer, sole.y_inner
    local = np.array([[sole.x_min, y_lo], [sole.x_max, y_lo], [sole.x_max, y_hi], [sole.x_min, y_hi]])
    return local @ rot2(yaw).T + np.array([x, y])


def in_sole_polygon(point, x, y, yaw, side, sole, tol=GEOMETRY_TOL):
    """The point in the sole frame, checked against the box bounds."""
    local = rot2(yaw).T @ (np.asarray(point) - np.array([x, y]))
    if side == "L":
        y_lo, y_hi = -sole.y_inner, sole.y_outer
    else:
        y_lo, y_hi = -sole.y_outer, sole.y_inner
    return (sole.x_min - tol <= local[0] <= sole.x_max + tol) and (y_lo - tol <= local[1] <= y_hi + tol)


def in_convex_hull(point, corners, tol=GEOMETRY_TOL):
    """scipy's hull facets: normal . x + offset <= 0 inside (unit normals)."""
    hull = ConvexHull(corners)
    return bool(np.all(hull.equations[:, :2] @ np.asarray(point) + hull.equations[:, 2] <= tol))


def separation(a, b):
    """Largest gap between two convex polygons along their edge normals (> 0: disjoint)."""
    best = -np.inf
    for poly in (a, b):
        for i in range(len(poly)):
            edge = poly[(i + 1) % len(poly)] - poly[i]
            n = np.array([edge[1], -edge[0]]) / np.hypot(*edge)
            pa, pb = a @ n, b @ n
            best = max(best, pb.min() - pa.max(), pa.min() - pb.max())
    return best


def support_polygon_check(plan, zmp, sole):
    """Every sample: in the support sole's polygon in single support, in the convex hull of
    both soles' polygons in double support. Returns the number of samples checked."""
    index = plan.phase_index()
    for k in range(plan.n_samples):
        phase = plan.phases[index[k]]
        r, l = phase.stance
        if r >= 0 and l >= 0:
            fr, fl = plan.footsteps[r], plan.footsteps[l]
            corners = np.vstack([sole_corners(fr.x, fr.y, fr.yaw, "R", sole),
                                 sole_corners(fl.x, fl.y, fl.yaw, "L", sole)])
            assert in_convex_hull(zmp[k], corners), f"t = {k * plan.dt:.3f} s: ZMP outside the DS hull"
        else:
            f = plan.footsteps[r if r >= 0 else l]
            assert in_sole_polygon(zmp[k], f.x, f.y, f.yaw, f.side, sole), \
                f"t = {k * plan.dt:.3f} s: ZMP outside the support sole"
    return plan.n_samples


def fmu_variables(joint_names):
    """(name, vr, type, causality, variability) of every FMU variable of variables.csv, the
    {JOINT} rows expanded over the joints with vr = base + index."""
    rows = []
    with open(VARIABLES_CSV, newline="") as f:
        for row in csv.DictReader(f):
            if "{JOINT}" in row["name"]:
                for i, joint in enumerate(joint_names):
                    rows.append((row["name"].replace("{JOINT}", joint), int(row["vr"]) + i,
                                 row["type"], row["causality"], row["variability"]))
            else:
                rows.append((row["name"], int(row["vr"]), row["type"], row["causality"],
                             row["variability"]))
    return rows


def pattern_inputs(joint_names):
    return [r for r in fmu_variables(joint_names) if r[3] == "input" and r[0].startswith("ref.")]
