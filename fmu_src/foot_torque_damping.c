/* Foot torque control (paper III-D, eq. 14-17): each sole is rotated in roll and pitch until
 * it produces the reference torque of the ZMP distributor. */
#include "foot_torque_damping.h"
#include "damping_control.h"
#include "rotation.h"

void foot_torque_damping_reset(FootTorqueDamping *s)
{
    for (int i = 0; i < 2; i++)
        s->delta[i][0] = s->delta[i][1] = 0.0;
}

void foot_torque_damping_update(FootTorqueDamping *s, const double tau_ref[2][2],
                                const double tau[2][2], const int contact[2], double D_roll,
                                double D_pitch, double T, double dt, double limit)
{
    for (int i = 0; i < 2; i++) {
        /* eq. 16: roll from the x torque; eq. 17: pitch from the y torque */
        s->delta[i][0] = damping_step(s->delta[i][0], tau_ref[i][0], tau[i][0], D_roll, T, dt,
                                      limit, contact[i]);
        s->delta[i][1] = damping_step(s->delta[i][1], tau_ref[i][1], tau[i][1], D_pitch, T, dt,
                                      limit, contact[i]);
    }
}

void foot_torque_damping_apply(const FootTorqueDamping *s, int side, const double R[9],
                               double R_mod[9])
{
    rot_modify_rp(R, s->delta[side][0], s->delta[side][1], R_mod);   /* eq. 15 */
}
