/* Foot torque control (paper III-D, eq. 14-17): each sole is rotated in roll and pitch until
 * it produces the reference torque of the ZMP distributor. */
#include "foot_torque_damping.h"
#include "damping_control.h"
#include "rotation.h"

/* The landing window's clock stops here: longer than any window, and bounded. */
#define SINCE_TOUCH_CAP 1e3

void foot_torque_damping_reset(FootTorqueDamping *s)
{
    for (int i = 0; i < 2; i++) {
        s->delta[i][0] = s->delta[i][1] = 0.0;
        s->since_touch[i] = SINCE_TOUCH_CAP;
        s->was_contact[i] = 1;
    }
}

void foot_torque_damping_update(FootTorqueDamping *s, const double tau_ref[2][2],
                                const double tau[2][2], const int pattern_contact[2],
                                const int contact[2], const double neutral[2][2],
                                const FootDampingGains *g, double dt)
{
    for (int i = 0; i < 2; i++) {
        /* A foot in the air returns to the ground it is about to meet, quickly (T_swing); a
         * loaded foot to the pattern's orientation, slowly (T_support: the leak is a spring
         * D / T in series with the foot's own compliance, and holds the foot against the torque
         * reference). */
        const double n0 = contact[i] ? 0.0 : neutral[i][0];
        const double n1 = contact[i] ? 0.0 : neutral[i][1];
        const double T = contact[i] ? g->T_support : g->T_swing;
        /* eq. 16: roll from the x torque; eq. 17: pitch from the y torque. The torque term acts
         * on every foot at every tick, as eq. 14 is written: a foot that touches the ground
         * lightly, before it counts as loaded, already turns to lay itself flat (in the air the
         * sensor reads only the sole plate's own small moments). */
        /* A foot touching down before the pattern lands it carries little load: its smaller
         * gain lays it flat on the ground it met within the touch, where the support feet's
         * gains damp the robot's lean. So does a foot that touched down less than T_landing
         * ago (docs/controller.md 2.8): landing on the edge of a tilted tile, its ZMP stays on
         * that edge until the sole lies flat, and meanwhile the CoM gains speed towards the
         * other side (measured: 0.18 s on the inner edge, 9 cm/s outward, a fall over the
         * outer edge in the next single support). */
        if (contact[i] && !s->was_contact[i])
            s->since_touch[i] = 0.0;
        else if (contact[i] && s->since_touch[i] < SINCE_TOUCH_CAP)
            s->since_touch[i] += dt;
        s->was_contact[i] = contact[i] ? 1 : 0;
        const int landing = contact[i] && s->since_touch[i] < g->T_landing;
        const int soft = !pattern_contact[i] || landing;
        const double D_roll = soft ? g->D_touchdown : g->D_roll;
        const double D_pitch = soft ? g->D_touchdown : g->D_pitch;
        s->delta[i][0] = damping_step_to(s->delta[i][0], n0, tau_ref[i][0], tau[i][0],
                                         D_roll, T, dt, g->limit, 1);
        s->delta[i][1] = damping_step_to(s->delta[i][1], n1, tau_ref[i][1], tau[i][1],
                                         D_pitch, T, dt, g->limit, 1);
    }
}

void foot_torque_damping_apply(const FootTorqueDamping *s, int side, const double R[9],
                               double R_mod[9])
{
    rot_modify_rp(R, s->delta[side][0], s->delta[side][1], R_mod);   /* eq. 15 */
}
