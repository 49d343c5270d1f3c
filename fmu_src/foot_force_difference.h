/* Foot force difference control (paper III-E, eq. 18-21; docs/controller.md 2.9). */
#ifndef FOOT_FORCE_DIFFERENCE_H
#define FOOT_FORCE_DIFFERENCE_H

typedef struct {
    double z_ctrl;   /* relative foot elevation (m), eq. 18 */
} FootForceDifference;

void foot_force_difference_reset(FootForceDifference *s);
/* fz_ref, fz: vertical force of [right, left]; active: both contacts confirmed. */
void foot_force_difference_update(FootForceDifference *s, const double fz_ref[2],
                                  const double fz[2], int active, double D, double T, double dt,
                                  double limit);
/* eq. 21: R_B_mod = R_B R_rpy(z_ctrl / w, 0, 0); returns phi_ctrl. */
double foot_force_difference_pelvis(const FootForceDifference *s, double hip_distance,
                                    const double R_B[9], double R_B_mod[9]);
/* eq. 19-20: sole heights p_Rz + z/2, p_Lz - z/2. */
void foot_force_difference_soles(const FootForceDifference *s, const double sole_p[2][3],
                                 double sole_p_mod[2][3]);

#endif
