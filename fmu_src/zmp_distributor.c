/* ZMP distributor (paper III-C, eq. 4-13; docs/controller.md 2.7). */
#include <math.h>

#include "zmp_distributor.h"
#include "rotation.h"

/* The sole polygon's extent in y: the inner edge faces the other foot. */
static void polygon_y_range(int side, const SolePolygon *poly, double *y_lo, double *y_hi)
{
    if (side == 0) {   /* right foot: inner side is +y */
        *y_lo = -poly->y_outer;
        *y_hi = poly->y_inner;
    } else {
        *y_lo = -poly->y_inner;
        *y_hi = poly->y_outer;
    }
}

static void to_sole(const double sole_p[3], double yaw, const double p[2], double u[2])
{
    const double c = cos(yaw), s = sin(yaw);
    const double dx = p[0] - sole_p[0], dy = p[1] - sole_p[1];
    u[0] = c * dx + s * dy;
    u[1] = -s * dx + c * dy;
}

int sole_polygon_contains(int side, const SolePolygon *poly, const double sole_p[3], double yaw,
                          const double p[2])
{
    double u[2], y_lo, y_hi;
    to_sole(sole_p, yaw, p, u);
    polygon_y_range(side, poly, &y_lo, &y_hi);
    return u[0] >= poly->x_min && u[0] <= poly->x_max && u[1] >= y_lo && u[1] <= y_hi;
}

void sole_polygon_closest(int side, const SolePolygon *poly, const double sole_p[3], double yaw,
                          const double p[2], double closest[2])
{
    double u[2], y_lo, y_hi;
    to_sole(sole_p, yaw, p, u);
    polygon_y_range(side, poly, &y_lo, &y_hi);
    u[0] = clampd(u[0], poly->x_min, poly->x_max);
    u[1] = clampd(u[1], y_lo, y_hi);
    const double c = cos(yaw), s = sin(yaw);
    closest[0] = sole_p[0] + c * u[0] - s * u[1];
    closest[1] = sole_p[1] + s * u[0] + c * u[1];
}

/* The polygon shrunk by `margin` on every side (to its centre line where it is narrower). */
static SolePolygon shrunk(const SolePolygon *poly, double margin)
{
    SolePolygon s = *poly;
    const double mx = fmin(margin, 0.5 * (poly->x_max - poly->x_min));
    const double my = fmin(margin, 0.5 * (poly->y_inner + poly->y_outer));
    s.x_min += mx;
    s.x_max -= mx;
    s.y_inner -= my;
    s.y_outer -= my;
    return s;
}

/* The ZMP p limited to the polygon of `side` shrunk by `margin`: p itself when inside, so
 * nothing moves by rounding, else the closest point of that polygon. The margin keeps the
 * torque reference off the sole's edge: a foot tipping on its edge then has a torque error
 * that lays it back flat, where a reference on the edge (the measured ZMP's place) has none. */
static void limit_to_polygon(int side, const SolePolygon *poly_full, double margin,
                             const double sole_p[3], double yaw, const double p[2], double out[2])
{
    const SolePolygon inner = shrunk(poly_full, margin);
    const SolePolygon *poly = &inner;
    if (sole_polygon_contains(side, poly, sole_p, yaw, p)) {
        out[0] = p[0];
        out[1] = p[1];
    } else {
        sole_polygon_closest(side, poly, sole_p, yaw, p, out);
    }
}

/* The corners of the polygon of `side` placed at sole_p with yaw, in the world. */
static void polygon_corners(int side, const SolePolygon *poly, const double sole_p[3], double yaw,
                            double c[4][2])
{
    double y_lo, y_hi;
    polygon_y_range(side, poly, &y_lo, &y_hi);
    const double u[4][2] = {{poly->x_min, y_lo}, {poly->x_max, y_lo}, {poly->x_max, y_hi},
                            {poly->x_min, y_hi}};
    const double cs = cos(yaw), sn = sin(yaw);
    for (int k = 0; k < 4; k++) {
        c[k][0] = sole_p[0] + cs * u[k][0] - sn * u[k][1];
        c[k][1] = sole_p[1] + sn * u[k][0] + cs * u[k][1];
    }
}

/* (a - o) x (b - o): > 0 when o, a, b turn counter-clockwise. */
static double cross_2d(const double o[2], const double a[2], const double b[2])
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* The ZMP p limited to the convex hull of both soles, each shrunk by `margin` (double
 * support): p itself when inside, else the closest point of the hull's boundary. A reference
 * beyond the toes of both feet (a push, the CoM feedback of eq. 26) would ask the soles for
 * more torque than they can give: the measured ZMP stops at the edge and the damping of
 * eq. 14 keeps turning the ankles towards the reference, which only tilts the body further.
 * Eight corners, Andrew's monotone chain: a bounded loop. */
static void limit_to_hull(const SolePolygon *poly_full, double margin, const double sole_p[2][3],
                          const double yaw[2], const double p[2], double out[2])
{
    const SolePolygon inner = shrunk(poly_full, margin);
    double pts[8][2], hull[16][2];
    polygon_corners(0, &inner, sole_p[0], yaw[0], pts);
    polygon_corners(1, &inner, sole_p[1], yaw[1], pts + 4);
    for (int i = 1; i < 8; i++)             /* insertion sort by x, then y */
        for (int j = i; j > 0 && (pts[j][0] < pts[j - 1][0]
                                  || (pts[j][0] == pts[j - 1][0] && pts[j][1] < pts[j - 1][1]));
             j--) {
            const double t0 = pts[j][0], t1 = pts[j][1];
            pts[j][0] = pts[j - 1][0];
            pts[j][1] = pts[j - 1][1];
            pts[j - 1][0] = t0;
            pts[j - 1][1] = t1;
        }
    int n = 0;
    for (int i = 0; i < 8; i++) {           /* lower hull */
        while (n >= 2 && cross_2d(hull[n - 2], hull[n - 1], pts[i]) <= 0.0)
            n--;
        hull[n][0] = pts[i][0];
        hull[n][1] = pts[i][1];
        n++;
    }
    for (int i = 6, lower = n + 1; i >= 0; i--) {   /* upper hull */
        while (n >= lower && cross_2d(hull[n - 2], hull[n - 1], pts[i]) <= 0.0)
            n--;
        hull[n][0] = pts[i][0];
        hull[n][1] = pts[i][1];
        n++;
    }
    n--;                                     /* the last point repeats the first */
    int inside = n >= 3;
    for (int k = 0; k < n && inside; k++)    /* counter-clockwise: p left of every edge */
        inside = cross_2d(hull[k], hull[(k + 1) % n], p) >= 0.0;
    if (inside) {
        out[0] = p[0];
        out[1] = p[1];
        return;
    }
    double best = INFINITY;                  /* n >= 2: eight points, even if they coincide */
    for (int k = 0; k < n; k++) {
        const double *a = hull[k], *b = hull[(k + 1) % n];
        const double ex = b[0] - a[0], ey = b[1] - a[1], len2 = ex * ex + ey * ey;
        const double t = len2 > 0.0
            ? clampd(((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / len2, 0.0, 1.0) : 0.0;
        const double q[2] = {a[0] + t * ex, a[1] + t * ey};
        const double d2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]);
        if (d2 < best) {
            best = d2;
            out[0] = q[0];
            out[1] = q[1];
        }
    }
}

/* Torque of a vertical force fz acting at the ZMP p, about the sole origin p_i, in the paper's
 * convention tau = (p_i - p) x f (eq. 6); world frame. */
static void vertical_force_torque(const double p_i[3], const double p[2], double fz,
                                  double tau[3])
{
    tau[0] = (p_i[1] - p[1]) * fz;
    tau[1] = -(p_i[0] - p[0]) * fz;
    tau[2] = 0.0;
}

void zmp_distribute(const double p_ref[2], SupportPhase phase, const double sole_p[2][3],
                    const double sole_R[2][9], const SolePolygon *poly, double margin,
                    int limit_ds, double mass, double g, ZmpDistribution *out)
{
    const double yaw[2] = {rot_yaw(sole_R[0]), rot_yaw(sole_R[1])};
    double p[2] = {p_ref[0], p_ref[1]};
    double alpha;
    int neither = 0;

    if (phase == PHASE_SS_R) {
        limit_to_polygon(0, poly, margin, sole_p[0], yaw[0], p_ref, p);
        alpha = 1.0;
    } else if (phase == PHASE_SS_L) {
        limit_to_polygon(1, poly, margin, sole_p[1], yaw[1], p_ref, p);
        alpha = 0.0;
    } else {
        if (limit_ds)
            limit_to_hull(poly, margin, sole_p, yaw, p_ref, p);
        if (sole_polygon_contains(0, poly, sole_p[0], yaw[0], p)) {
            alpha = 1.0;
        } else if (sole_polygon_contains(1, poly, sole_p[1], yaw[1], p)) {
            alpha = 0.0;
        } else {
            /* eq. 7: the ratio in which the foot of the perpendicular from p divides the
             * segment between the closest points of the two polygons. */
            double pR[2], pL[2];
            sole_polygon_closest(0, poly, sole_p[0], yaw[0], p, pR);
            sole_polygon_closest(1, poly, sole_p[1], yaw[1], p, pL);
            const double ex = pL[0] - pR[0], ey = pL[1] - pR[1];
            const double len2 = ex * ex + ey * ey;
            if (len2 < 1e-18) {
                alpha = 0.5;
            } else {
                const double t = ((p[0] - pR[0]) * ex + (p[1] - pR[1]) * ey) / len2;
                alpha = 1.0 - clampd(t, 0.0, 1.0);
            }
            neither = 1;
        }
    }

    /* eq. 4-5 with g = (0, 0, -g): the vertical ground reaction of each foot */
    const double fz[2] = {alpha * mass * g, (1.0 - alpha) * mass * g};
    double tau[2][3];
    if (!neither) {
        /* eq. 6 */
        vertical_force_torque(sole_p[0], p, fz[0], tau[0]);
        vertical_force_torque(sole_p[1], p, fz[1], tau[1]);
    } else {
        /* eq. 8-9 in the convention of eq. 6: the total torque about the feet that keeps the
         * moment about the ZMP zero; eq. 10-13 split it in the x'y' frame, y' from the right
         * ankle to the left. */
        double tR[3], tL[3], tau0[3];
        vertical_force_torque(sole_p[0], p, fz[0], tR);
        vertical_force_torque(sole_p[1], p, fz[1], tL);
        for (int k = 0; k < 3; k++)
            tau0[k] = tR[k] + tL[k];
        double yx = sole_p[1][0] - sole_p[0][0], yy = sole_p[1][1] - sole_p[0][1];
        const double n = hypot(yx, yy);
        if (n < 1e-9) {   /* coincident feet: the right sole's own lateral axis */
            yx = -sin(yaw[0]);
            yy = cos(yaw[0]);
        } else {
            yx /= n;
            yy /= n;
        }
        const double xx = yy, xy = -yx;   /* x' = y' x e_z */
        const double t0x = tau0[0] * xx + tau0[1] * xy;
        const double t0y = tau0[0] * yx + tau0[1] * yy;
        const double tRx = t0x < 0.0 ? t0x : 0.0;           /* eq. 12 */
        const double tLx = t0x < 0.0 ? 0.0 : t0x;           /* eq. 13 */
        const double tRy = alpha * t0y;                     /* eq. 10 */
        const double tLy = (1.0 - alpha) * t0y;             /* eq. 11 */
        tau[0][0] = tRx * xx + tRy * yx;
        tau[0][1] = tRx * xy + tRy * yy;
        tau[0][2] = 0.0;
        tau[1][0] = tLx * xx + tLy * yx;
        tau[1][1] = tLx * xy + tLy * yy;
        tau[1][2] = 0.0;
    }

    for (int i = 0; i < 2; i++) {
        double t_sole[3];
        rot_apply_t(sole_R[i], tau[i], t_sole);
        out->tau_sole[i][0] = t_sole[0];
        out->tau_sole[i][1] = t_sole[1];
        out->f_z[i] = fz[i];
    }
    out->p[0] = p[0];
    out->p[1] = p[1];
    out->alpha = alpha;
    out->case_neither = neither;
}
