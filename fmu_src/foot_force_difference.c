/* Foot force difference control (paper III-E, eq. 18-21). */
#include "foot_force_difference.h"
#include "damping_control.h"
#include "rotation.h"

void foot_force_difference_reset(FootForceDifference *s)
{
    s->z_ctrl = 0.0;
}

void foot_force_difference_update(FootForceDifference *s, const double fz_ref[2],
                                  const double fz[2], int active, double D, double T, double dt,
                                  double limit)
{
    /* eq. 18: z_ctrl = damping(f_Lz^d - f_Rz^d, f_Lz - f_Rz); the difference is only
     * controllable while both feet are on the ground. */
    s->z_ctrl = damping_step(s->z_ctrl, fz_ref[1] - fz_ref[0], fz[1] - fz[0], D, T, dt, limit,
                             active);
}

double foot_force_difference_pelvis(const FootForceDifference *s, double hip_distance,
                                    const double R_B[9], double R_B_mod[9])
{
    /* eq. 21: rolling the pelvis by z_ctrl / w lengthens one leg and shortens the other by
     * about z_ctrl / 2, without the knee-singularity trouble of eq. 19-20. */
    const double phi_ctrl = s->z_ctrl / hip_distance;
    rot_modify_rp(R_B, phi_ctrl, 0.0, R_B_mod);
    return phi_ctrl;
}

void foot_force_difference_soles(const FootForceDifference *s, const double sole_p[2][3],
                                 double sole_p_mod[2][3])
{
    for (int k = 0; k < 3; k++) {
        sole_p_mod[0][k] = sole_p[0][k];
        sole_p_mod[1][k] = sole_p[1][k];
    }
    if (s->z_ctrl == 0.0)
        return;   /* bit for bit unchanged (no signed-zero surprises downstream) */
    sole_p_mod[0][2] += 0.5 * s->z_ctrl;   /* eq. 19 */
    sole_p_mod[1][2] -= 0.5 * s->z_ctrl;   /* eq. 20 */
}
