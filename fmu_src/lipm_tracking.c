/* LIPM tracking (paper IV-B, IV-C; docs/controller.md 2.6). */
#include "lipm_tracking.h"
#include "robot_kinematics.h"

double lipm_tracking_zmp(const double K[3], const double x[3], const double x_ref[3])
{
    /* eq. 26: u = p^{d*} = K (x^d - x) + p^d; the error then obeys eq. 27. */
    return K[0] * (x_ref[0] - x[0]) + K[1] * (x_ref[1] - x[1]) + K[2] * (x_ref[2] - x[2])
         + x_ref[2];
}

double lipm_preliminary_zmp(double k_p, double k_d, double p_aux, const double x[3],
                            const double x_ref[3])
{
    /* eq. 24: the controller of the step-response experiment (Fig. 9); note the absolute CoM
     * velocity, not its error, and the auxiliary step subtracted. */
    return x_ref[2] - k_p * (x[0] - x_ref[0]) - k_d * x[1] - p_aux;
}

void lipm_gains_reset(LipmGains *s)
{
    s->z_c = s->T_p = s->p1 = s->p2 = s->p3 = s->g = 0.0;
    s->K[0] = s->K[1] = s->K[2] = 0.0;
    s->valid = 0;
}

int lipm_gains_update(LipmGains *s, double z_c, double T_p, double p1, double p2, double p3,
                      double g)
{
    if (s->valid && s->z_c == z_c && s->T_p == T_p && s->p1 == p1 && s->p2 == p2 && s->p3 == p3
        && s->g == g)
        return 0;
    robot_lipm_gains(z_c, T_p, p1, p2, p3, g, s->K);
    s->z_c = z_c;
    s->T_p = T_p;
    s->p1 = p1;
    s->p2 = p2;
    s->p3 = p3;
    s->g = g;
    s->valid = 1;
    return 1;
}
