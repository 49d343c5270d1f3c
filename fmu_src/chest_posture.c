/* Chest posture control (paper III-B, eq. 1-3). */
#include "chest_posture.h"
#include "rotation.h"

void chest_posture_reset(ChestPosture *s)
{
    s->dphi = s->dtheta = 0.0;
}

void chest_posture_update(ChestPosture *s, const double rp_ref[2], const double rp[2], double k_C,
                          double T_C, double dt, double limit)
{
    /* eq. 1-2: integrate the attitude error, leak back to neutral with T_C */
    s->dphi = clampd(s->dphi + dt * (k_C * (rp_ref[0] - rp[0]) - s->dphi / T_C), -limit, limit);
    s->dtheta = clampd(s->dtheta + dt * (k_C * (rp_ref[1] - rp[1]) - s->dtheta / T_C), -limit,
                       limit);
}

void chest_posture_apply(const ChestPosture *s, const double R[9], double R_mod[9])
{
    rot_modify_rp(R, s->dphi, s->dtheta, R_mod);   /* eq. 3 */
}
