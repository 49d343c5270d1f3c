/* CoM/ZMP control layer (paper IV-B, IV-C; docs/controller.md 2.6): the linear inverted
 * pendulum tracking controller (eq. 26), its pole-placement gains (eq. 25, 27) and the
 * preliminary controller of the step-response experiment (eq. 24). */
#ifndef LIPM_TRACKING_H
#define LIPM_TRACKING_H

/* State of one axis: x = [CoM position, CoM velocity, ZMP]. */
double lipm_tracking_zmp(const double K[3], const double x[3], const double x_ref[3]);
double lipm_preliminary_zmp(double k_p, double k_d, double p_aux, const double x[3],
                            const double x_ref[3]);

/* Gains recomputed only when one of their arguments changes. */
typedef struct {
    double z_c, T_p, p1, p2, p3, g;
    double K[3];
    int valid;
} LipmGains;

void lipm_gains_reset(LipmGains *s);
/* Returns 1 when the gains were recomputed. */
int lipm_gains_update(LipmGains *s, double z_c, double T_p, double p1, double p2, double p3,
                      double g);

#endif
