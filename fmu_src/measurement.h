/* Measurement (paper III-A, IV-A): CoM velocity relative to the support and the ZMP from the
 * ankle F/T sensors (docs/controller.md 2.5). */
#ifndef MEASUREMENT_H
#define MEASUREMENT_H

#include "ground_frame.h"

/* Wrench of the ground on foot i in its sole frame: fx, fy, fz, mx, my, mz (moment about the
 * sole origin). */
typedef double FootWrench[6];

/* ZMP of both feet on the horizontal plane z = h (world). Returns 1 and writes zmp[0..1] when
 * the total vertical force is at least fz_min, else returns 0 and leaves zmp untouched. */
int measured_zmp(const double sole_p[2][3], const double sole_R[2][9], const FootWrench wrench[2],
                 double h, double fz_min, double zmp[2]);

/* CoM velocity in the ground-frame axes, differentiated relative to the support origin and
 * low-pass filtered (time constant T). */
typedef struct {
    double prev_com[3];
    double prev_sole_p[2][3];
    double vel[2];
    int initialized;
} ComVelocity;

void com_velocity_reset(ComVelocity *s);
void com_velocity_update(ComVelocity *s, SupportPhase phase, const GroundFrame *g,
                         const double com[3], const double sole_p[2][3], double dt, double T);

#endif
