/* Measured CoM velocity and ZMP (docs/controller.md 2.5). */
#include "measurement.h"
#include "rotation.h"

int measured_zmp(const double sole_p[2][3], const double sole_R[2][9], const FootWrench wrench[2],
                 double h, double fz_min, double zmp[2])
{
    /* Total ground wrench about the world origin; the ZMP is where its horizontal moment
     * vanishes on the plane z = h. Exact for tilted feet and soles at different heights. */
    double F[3] = {0.0, 0.0, 0.0}, M[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < 2; i++) {
        double f[3], m[3], pxf[3];
        rot_apply(sole_R[i], &wrench[i][0], f);
        rot_apply(sole_R[i], &wrench[i][3], m);
        vec_cross(sole_p[i], f, pxf);
        for (int k = 0; k < 3; k++) {
            F[k] += f[k];
            M[k] += pxf[k] + m[k];
        }
    }
    if (!(F[2] >= fz_min) || F[2] <= 0.0)
        return 0;
    zmp[0] = (h * F[0] - M[1]) / F[2];
    zmp[1] = (M[0] + h * F[1]) / F[2];
    return 1;
}

void com_velocity_reset(ComVelocity *s)
{
    for (int k = 0; k < 3; k++) {
        s->prev_com[k] = 0.0;
        s->prev_sole_p[0][k] = s->prev_sole_p[1][k] = 0.0;
    }
    s->vel[0] = s->vel[1] = 0.0;
    s->initialized = 0;
}

void com_velocity_update(ComVelocity *s, SupportPhase phase, const GroundFrame *g,
                         const double com[3], const double sole_p[2][3], double dt, double T)
{
    if (s->initialized) {
        /* The CoM relative to the support origin, now and one tick ago by the current phase's
         * rule: the support is at rest, so this is the CoM velocity, and the ground frame's
         * jump at touchdown or liftoff does not show up as a velocity spike. */
        double o[3], o_prev[3], d[3];
        ground_origin(phase, sole_p, o);
        ground_origin(phase, (const double (*)[3])s->prev_sole_p, o_prev);
        for (int k = 0; k < 3; k++)
            d[k] = ((com[k] - o[k]) - (s->prev_com[k] - o_prev[k])) / dt;
        double v_local[3];
        const GroundFrame axes = {{0.0, 0.0, 0.0}, g->yaw};
        ground_to_local(&axes, d, v_local);
        const double beta = dt / (T + dt);
        s->vel[0] += beta * (v_local[0] - s->vel[0]);
        s->vel[1] += beta * (v_local[1] - s->vel[1]);
    } else {
        s->vel[0] = s->vel[1] = 0.0;
        s->initialized = 1;
    }
    for (int k = 0; k < 3; k++) {
        s->prev_com[k] = com[k];
        s->prev_sole_p[0][k] = sole_p[0][k];
        s->prev_sole_p[1][k] = sole_p[1][k];
    }
}
