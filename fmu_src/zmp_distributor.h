/* ZMP distributor (paper III-C, eq. 4-13; docs/controller.md 2.7): the modified ZMP reference
 * -> force ratio alpha, vertical foot forces and foot reference torques. */
#ifndef ZMP_DISTRIBUTOR_H
#define ZMP_DISTRIBUTOR_H

#include "ground_frame.h"

typedef struct {
    double x_min, x_max;   /* sole frame, both feet */
    double y_inner;        /* distance of the inner edge from the sole origin */
    double y_outer;        /* distance of the outer edge */
} SolePolygon;

typedef struct {
    double p[2];            /* the ZMP distributed (limited to the support polygon) */
    double alpha;           /* eq. 4-7 */
    double f_z[2];          /* vertical reference force of each foot (N) */
    double tau_sole[2][2];  /* reference torque x, y of each foot in its sole frame (eq. 6-13) */
    int case_neither;       /* 1 when eq. 7-13 (DS, ZMP in neither polygon) applied */
} ZmpDistribution;

/* Is p inside the polygon of sole `side` placed at sole_p with yaw? (boundary included) */
int sole_polygon_contains(int side, const SolePolygon *poly, const double sole_p[3], double yaw,
                          const double p[2]);
/* The point of that polygon closest to p. */
void sole_polygon_closest(int side, const SolePolygon *poly, const double sole_p[3], double yaw,
                          const double p[2], double closest[2]);

/* margin: in single support the ZMP distributed is kept this far inside the support polygon;
 * with limit_ds also in double support, inside the convex hull of both soles each shrunk by
 * margin. */
void zmp_distribute(const double p_ref[2], SupportPhase phase, const double sole_p[2][3],
                    const double sole_R[2][9], const SolePolygon *poly, double margin,
                    int limit_ds, double mass, double g, ZmpDistribution *out);

#endif
