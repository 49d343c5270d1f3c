/* Foot torque control (paper III-D, eq. 14-17; docs/controller.md 2.8). */
#ifndef FOOT_TORQUE_DAMPING_H
#define FOOT_TORQUE_DAMPING_H

typedef struct {
    double delta[2][2];   /* [side][0: roll, 1: pitch] (rad) */
} FootTorqueDamping;

void foot_torque_damping_reset(FootTorqueDamping *s);
/* tau_ref, tau: [side][x, y] in the sole frames (paper's torque convention). */
void foot_torque_damping_update(FootTorqueDamping *s, const double tau_ref[2][2],
                                const double tau[2][2], const int contact[2], double D_roll,
                                double D_pitch, double T, double dt, double limit);
/* R_mod = R R_rpy(droll, dpitch, 0) (eq. 15). */
void foot_torque_damping_apply(const FootTorqueDamping *s, int side, const double R[9],
                               double R_mod[9]);

#endif
