"""zmp_distributor.c vs the reference (docs/controller.md §2.7, paper eq. 4-13)."""
import math

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from cblocks import CBlocks, assert_close, report_max_dev
from reference import ground_frame as gf
from reference import zmp_distributor as ref
from reference.rotation import R_rpy, yaw

BLOCK = "zmp_distributor"
POLY = dict(x_min=-0.06, x_max=0.10, y_inner=0.028, y_outer=0.048)   # HRP-4C soles
MASS, G = 43.0, 9.81


@pytest.fixture(scope="module")
def lib(controller_lib_path):
    yield CBlocks(controller_lib_path)
    report_max_dev(BLOCK)


def polys(lib, **kw):
    d = dict(POLY, **kw)
    return lib.sole_polygon(**d), ref.SolePolygon(**d)


def test_polygon_contains_and_closest(lib):
    rng = np.random.default_rng(50)
    cp, rp = polys(lib)
    n_in = n_out = 0
    for k in range(1000):
        side = k % 2
        sole_p = rng.uniform(-1, 1, 3)
        psi = rng.uniform(-4, 4)
        p = sole_p[:2] + rng.uniform(-0.15, 0.15, 2)
        inside = ref.sole_polygon_contains(side, rp, sole_p, psi, p)
        # skip points within rounding of an edge
        lx, ly = ref._local(sole_p, psi, p)
        y_lo, y_hi = rp.y_range(side)
        if min(abs(lx - rp.x_min), abs(lx - rp.x_max), abs(ly - y_lo), abs(ly - y_hi)) > 1e-12:
            assert bool(lib.sole_polygon_contains(side, cp, sole_p, psi, p)) == inside
        n_in += inside
        n_out += not inside
        assert_close(lib.sole_polygon_closest(side, cp, sole_p, psi, p),
                     ref.sole_polygon_closest(side, rp, sole_p, psi, p), "closest", BLOCK)
    assert n_in > 100 and n_out > 100


def test_polygon_sides_and_boundary(lib):
    """Right foot y in [-y_outer, y_inner], left foot y in [-y_inner, y_outer]; edges included."""
    cp, rp = polys(lib)
    o = np.zeros(3)
    for side, y_in, y_out in ((0, 0.028, -0.048), (1, -0.028, 0.048)):
        for p, want in (((0.10, y_in), True), ((-0.06, y_out), True), ((0.0, 0.0), True),
                        ((0.0, y_in * 1.1), False), ((0.0, y_out * 1.01), False),
                        ((0.1001, 0.0), False), ((-0.0601, 0.0), False)):
            assert bool(lib.sole_polygon_contains(side, cp, o, 0.0, p)) == want, (side, p)
            assert ref.sole_polygon_contains(side, rp, o, 0.0, p) == want, (side, p)
    # with a yaw of pi/2 the sole's x axis is the world's y axis
    assert lib.sole_polygon_contains(1, cp, o, math.pi / 2, (-0.04, 0.09))
    assert not lib.sole_polygon_contains(1, cp, o, math.pi / 2, (0.04, 0.09))
    assert_close(lib.sole_polygon_closest(0, cp, o, 0.0, (0.3, 0.3)), [0.10, 0.028], "corner",
                 BLOCK)


def feet(rng, kind):
    """Pattern soles: a realistic stance (step length, width, yaws) with small tilts, or
    touching inner edges (so that the closest points of the polygons can coincide)."""
    if kind == "touching":
        yR = yL = rng.uniform(-1, 1)
        c = rng.uniform(-1, 1, 2)
        ey = np.array([-math.sin(yR), math.cos(yR)])
        sole_p = np.array([np.r_[c - POLY["y_inner"] * ey, 0.0], np.r_[c + POLY["y_inner"] * ey, 0.0]])
        return sole_p, [R_rpy(0, 0, yR), R_rpy(0, 0, yL)]
    base = rng.uniform(-1, 1, 2)
    heading = rng.uniform(-math.pi, math.pi)
    step, width = rng.uniform(-0.3, 0.3), rng.uniform(0.12, 0.22)
    c, s = math.cos(heading), math.sin(heading)
    pR = base + np.array([-s, c]) * (-width / 2)
    pL = base + np.array([c, s]) * step + np.array([-s, c]) * (width / 2)
    z = rng.uniform(-0.02, 0.02, 2)
    sole_p = np.array([np.r_[pR, z[0]], np.r_[pL, z[1]]])
    sole_R = [R_rpy(*rng.uniform(-0.1, 0.1, 2), heading + rng.uniform(-0.4, 0.4)) for _ in range(2)]
    return sole_p, sole_R


def target(rng, sole_p, sole_R, where):
    """A ZMP reference: inside the right or left polygon, between the feet, or anywhere."""
    rp = ref.SolePolygon(**POLY)
    if where in (0, 1):
        psi = yaw(sole_R[where])
        y_lo, y_hi = rp.y_range(where)
        loc = np.array([rng.uniform(rp.x_min, rp.x_max), rng.uniform(y_lo, y_hi)])
        c, s = math.cos(psi), math.sin(psi)
        return sole_p[where, :2] + np.array([[c, -s], [s, c]]) @ loc
    if where == "between":
        t = rng.uniform(0, 1)
        return (1 - t) * sole_p[0, :2] + t * sole_p[1, :2] + rng.normal(0, 0.06, 2)
    return (sole_p[0, :2] + sole_p[1, :2]) / 2 + rng.normal(0, 0.25, 2)


def compare(lib, p_ref, phase, sole_p, sole_R, what, margin=0.0, limit_ds=False, **kw):
    cp, rp = polys(lib, **kw)
    out = lib.zmp_distribute(p_ref, phase, sole_p, sole_R, cp, MASS, G, margin=margin,
                             limit_ds=limit_ds)
    d = ref.zmp_distribute(p_ref, phase, sole_p, sole_R, rp, MASS, G, margin=margin,
                           limit_ds=limit_ds)
    assert bool(out.case_neither) == d.case_neither, f"{what}: case_neither"
    assert_close(np.array(out.p[:]), d.p, f"{what}: p", BLOCK)
    assert_close(out.alpha, d.alpha, f"{what}: alpha", BLOCK)
    assert_close(np.array(out.f_z[:]), d.f_z, f"{what}: f_z", BLOCK)
    assert_close(np.ctypeslib.as_array(out.tau_sole), d.tau_sole, f"{what}: tau_sole", BLOCK)
    return d


def classify(d, phase, p_ref):
    """The branch of a case, by the reference."""
    if phase == gf.SS_R or phase == gf.SS_L:
        return ("SS_R" if phase == gf.SS_R else "SS_L") + \
            (" inside" if np.allclose(d.p, p_ref[:2], atol=1e-12) else " limited")
    name = "DS" if phase == gf.DS else "NONE"
    if not d.case_neither:
        return f"{name} in right" if d.alpha == 1.0 else f"{name} in left"
    return f"{name} neither " + ("tau0x'<0" if d.tau0_prime[0] < 0 else "tau0x'>=0")


def test_distribute_random_all_branches(lib):
    rng = np.random.default_rng(51)
    seen = {}
    for k in range(1500):
        phase = (gf.DS, gf.DS, gf.SS_R, gf.SS_L, gf.NONE)[k % 5]
        sole_p, sole_R = feet(rng, "normal")
        p_ref = target(rng, sole_p, sole_R, (0, 1, "between", "any")[(k // 5) % 4])
        d = compare(lib, p_ref, phase, sole_p, sole_R, f"case {k} phase {phase}")
        c = classify(d, phase, p_ref)
        seen[c] = seen.get(c, 0) + 1
    want = {"SS_R inside", "SS_R limited", "SS_L inside", "SS_L limited", "DS in right",
            "DS in left", "DS neither tau0x'<0", "DS neither tau0x'>=0", "NONE in right",
            "NONE in left", "NONE neither tau0x'<0", "NONE neither tau0x'>=0"}
    assert want <= set(seen), f"branches not covered: {want - set(seen)}; seen {seen}"
    assert min(seen[w] for w in want) >= 10, seen


def test_distribute_overlapping_and_degenerate(lib):
    rng = np.random.default_rng(52)
    # feet overlapping: a ZMP in both polygons is in the right one (alpha = 1)
    sole_p = np.array([[0.0, -0.01, 0.0], [0.0, 0.01, 0.0]])
    sole_R = [np.eye(3), np.eye(3)]
    d = compare(lib, [0.02, 0.0], gf.DS, sole_p, sole_R, "overlap")
    assert d.alpha == 1.0 and not d.case_neither
    # touching inner edges, ZMP ahead of the touching point: coincident closest points
    n_degenerate = 0
    for k in range(100):
        sole_p, sole_R = feet(rng, "touching")
        psi = yaw(sole_R[0])
        ex = np.array([math.cos(psi), math.sin(psi)])
        mid = (sole_p[0, :2] + sole_p[1, :2]) / 2
        p_ref = mid + ex * (POLY["x_max"] + rng.uniform(0.01, 0.2)) if k % 2 else \
            mid + ex * (POLY["x_min"] - rng.uniform(0.01, 0.2))
        d = compare(lib, p_ref, gf.DS, sole_p, sole_R, f"degenerate {k}")
        assert d.case_neither
        n_degenerate += d.alpha == 0.5
    assert n_degenerate == 100


def test_reference_physics():
    """The torques realise the reference ZMP: the moment of the reference forces and torques
    about p vanishes (eq. 8, eq. 6 convention: sum (p_i - p) x f_i = sum tau_i); in single
    support the CoP of the support foot is p, inside its polygon; the forces carry M g."""
    rng = np.random.default_rng(53)
    rp = ref.SolePolygon(**POLY)
    for k in range(500):
        phase = (gf.DS, gf.SS_R, gf.SS_L)[k % 3]
        sole_p, sole_R = feet(rng, "normal")
        p_ref = target(rng, sole_p, sole_R, "any")
        d = ref.zmp_distribute(p_ref, phase, sole_p, sole_R, rp, MASS, G)
        assert_close(d.f_z.sum(), MASS * G, "total force")
        assert 0.0 <= d.alpha <= 1.0
        p3 = np.r_[d.p, 0.0]
        moment = sum(np.cross(sole_p[i] - p3, [0, 0, d.f_z[i]]) for i in range(2))
        assert_close(d.tau.sum(axis=0)[:2], moment[:2], "eq. 8/9", tol=1e-9)
        assert np.all(d.tau[:, 2] == 0.0)
        if phase != gf.DS:
            side = 0 if phase == gf.SS_R else 1
            lx, ly = ref._local(sole_p[side], yaw(sole_R[side]), d.p)
            y_lo, y_hi = rp.y_range(side)
            assert rp.x_min - 1e-12 <= lx <= rp.x_max + 1e-12
            assert y_lo - 1e-12 <= ly <= y_hi + 1e-12
            assert np.all(d.tau[1 - side] == 0.0)
        for i in range(2):
            assert_close(d.tau_sole[i], (sole_R[i].T @ d.tau[i])[:2], "sole frame")
    # eq. 6 sign: a CoP ahead of the sole origin gives tau_y > 0
    sole_p = np.array([[0.0, -0.09, 0.0], [0.0, 0.09, 0.0]])
    d = ref.zmp_distribute([0.05, -0.09], gf.SS_R, sole_p, [np.eye(3)] * 2, rp, MASS, G)
    assert d.tau_sole[0][1] > 0 and abs(d.tau_sole[0][0]) < 1e-12


def test_reference_continuity_at_the_inner_edges():
    """Where the single-polygon case meets the eq. 7-13 case across the inner edge of a sole
    (ZMP between the feet), alpha and the torques are continuous (docs §2.7: eq. 9 in the sign
    convention of eq. 6)."""
    rp = ref.SolePolygon(**POLY)
    sole_p = np.array([[0.0, -0.09, 0.0], [0.05, 0.09, 0.0]])
    sole_R = [np.eye(3), np.eye(3)]
    for x in np.linspace(-0.05, 0.09, 8):
        for side, y_edge, sgn in ((0, -0.09 + 0.028, 1), (1, 0.09 - 0.028, -1)):
            a = ref.zmp_distribute([x + (0.05 if side else 0), y_edge - sgn * 1e-9], gf.DS,
                                   sole_p, sole_R, rp, MASS, G)
            b = ref.zmp_distribute([x + (0.05 if side else 0), y_edge + sgn * 1e-9], gf.DS,
                                   sole_p, sole_R, rp, MASS, G)
            assert not a.case_neither and b.case_neither
            assert abs(a.alpha - b.alpha) < 1e-6
            assert np.max(np.abs(a.tau_sole - b.tau_sole)) < 1e-5


@pytest.mark.parametrize("margin", [0.005, 0.01, 0.03, 0.05])
def test_polygon_margin(lib, margin):
    """zmp.polygon_margin: in single support the ZMP distributed is kept `margin` inside the
    support sole (to its centre line where the sole is narrower than 2 margin: 0.05 > half the
    width); double support is not limited. C vs reference on random cases, and the property:
    the distributed point is inside the shrunk polygon, and p_ref itself when it is inside."""
    rng = np.random.default_rng(55 + int(margin * 1000))
    _, rp = polys(lib)
    inner = ref.shrunk(rp, margin)
    assert inner.x_min <= inner.x_max and -inner.y_inner <= inner.y_outer + 1e-15
    n_kept = n_limited = 0
    for k in range(300):
        phase = (gf.SS_R, gf.SS_L, gf.DS)[k % 3]
        sole_p = np.array([[0.0, -0.09, 0.0], [0.1, 0.09, 0.0]]) + rng.normal(0, 0.05, (2, 3))
        sole_R = [R_rpy(0, 0, rng.uniform(-3.5, 3.5)) for _ in range(2)]
        side = 0 if phase == gf.SS_R else 1
        p_ref = sole_p[side, :2] + rng.uniform(-0.12, 0.14, 2)
        d = compare(lib, p_ref, phase, sole_p, sole_R, f"margin {margin} case {k}",
                    margin=margin)
        if phase == gf.DS:
            assert np.array_equal(d.p, p_ref)
            continue
        psi = yaw(sole_R[side])
        lx, ly = ref._local(sole_p[side], psi, d.p)
        y_lo, y_hi = inner.y_range(side)
        eps = 1e-12
        assert inner.x_min - eps <= lx <= inner.x_max + eps and y_lo - eps <= ly <= y_hi + eps
        if ref.sole_polygon_contains(side, inner, sole_p[side], psi, p_ref):
            assert np.array_equal(d.p, p_ref)
            n_kept += 1
        else:
            n_limited += 1
    assert n_limited > 30 and (n_kept > 10 or margin > 0.01)


def test_zero_margin_is_the_polygon_itself(lib):
    rng = np.random.default_rng(59)
    for k in range(200):
        sole_p = rng.normal(0, 0.1, (2, 3))
        sole_R = [R_rpy(0, 0, rng.uniform(-3, 3)) for _ in range(2)]
        p_ref = sole_p[k % 2, :2] + rng.uniform(-0.15, 0.15, 2)
        phase = (gf.SS_R, gf.SS_L)[k % 2]
        a = compare(lib, p_ref, phase, sole_p, sole_R, f"case {k}", margin=0.0)
        _, rp = polys(lib)
        c = ref.sole_polygon_closest(k % 2, rp, sole_p[k % 2], yaw(sole_R[k % 2]), p_ref)
        assert np.allclose(a.p, c, atol=1e-15, rtol=0)


@pytest.mark.parametrize("margin", [0.005, 0.01, 0.03])
def test_double_support_limit_to_the_hull_of_both_soles(lib, margin):
    """zmp.limit_double_support: in double support the ZMP distributed is the point of the
    convex hull of both soles (each shrunk by `margin`) closest to p_ref, p_ref itself when
    inside. C (monotone chain) vs the reference (scipy's Qhull) on random stances, yaws and
    references, and the properties: the point lies in the hull, p_ref is kept when inside, and
    no point of the hull is closer to p_ref (checked against a dense sampling of its corners'
    segments). Margins above zero only: with none, a limited point lands exactly on a sole's
    outer edge, where "inside that sole" (eq. 6) or "in neither" (eq. 7-13) is decided by the
    last bit of the rounding, differently by the two implementations."""
    rng = np.random.default_rng(61 + int(margin * 1000))
    _, rp = polys(lib)
    inner = ref.shrunk(rp, margin)
    n_kept = n_limited = 0
    for k in range(400):
        phase = (gf.DS, gf.NONE)[k % 2]
        sole_p, sole_R = feet(rng, "normal")
        yaws = [yaw(sole_R[0]), yaw(sole_R[1])]
        p_ref = target(rng, sole_p, sole_R, (0, 1, "between", "any")[(k // 2) % 4])
        d = compare(lib, p_ref, phase, sole_p, sole_R, f"hull margin {margin} case {k}",
                    margin=margin, limit_ds=True)
        pts = np.vstack([ref.polygon_corners(i, inner, sole_p[i], yaws[i]) for i in range(2)])
        hull = ConvexHull(pts)
        inside = np.all(hull.equations[:, :2] @ p_ref + hull.equations[:, 2] <= 0.0)
        assert np.all(hull.equations[:, :2] @ d.p + hull.equations[:, 2] <= 1e-12), k
        if inside:
            assert np.array_equal(d.p, p_ref[:2]), k
            n_kept += 1
            continue
        n_limited += 1
        # nothing on the hull's boundary is closer (a sampling of every edge)
        t = np.linspace(0.0, 1.0, 201)[:, None]
        dist = min(np.min(np.linalg.norm(pts[a] + t * (pts[b] - pts[a]) - p_ref[:2], axis=1))
                   for a, b in hull.simplices)
        assert np.linalg.norm(d.p - p_ref[:2]) <= dist + 1e-12, k
    assert n_kept > 40 and n_limited > 40, (n_kept, n_limited)


def test_double_support_limit_changes_only_double_support(lib):
    """With limit_ds the single support results are those without it, bit for bit."""
    rng = np.random.default_rng(62)
    for k in range(100):
        phase = (gf.SS_R, gf.SS_L)[k % 2]
        sole_p, sole_R = feet(rng, "normal")
        p_ref = target(rng, sole_p, sole_R, "any")
        cp, _ = polys(lib)
        a = lib.zmp_distribute(p_ref, phase, sole_p, sole_R, cp, MASS, G, margin=0.01)
        b = lib.zmp_distribute(p_ref, phase, sole_p, sole_R, cp, MASS, G, margin=0.01,
                               limit_ds=True)
        assert a.p[:] == b.p[:] and a.alpha == b.alpha
        assert np.array_equal(np.ctypeslib.as_array(a.tau_sole), np.ctypeslib.as_array(b.tau_sole))
