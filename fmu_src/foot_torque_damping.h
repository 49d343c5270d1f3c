/* Foot torque control (paper III-D, eq. 14-17; docs/controller.md 2.8). */
#ifndef FOOT_TORQUE_DAMPING_H
#define FOOT_TORQUE_DAMPING_H

typedef struct {
    double delta[2][2];    /* [side][0: roll, 1: pitch] (rad) */
    double since_touch[2]; /* time since the foot's measured contact began (s), capped */
    int was_contact[2];    /* measured contact of the previous update */
} FootTorqueDamping;

typedef struct {
    double D_roll, D_pitch;    /* damping gains (N.m.s/rad) */
    double D_touchdown;        /* both axes, of a foot the pattern still has in the air, and of
                                  a foot that touched down less than T_landing ago */
    double T_landing;          /* landing window after a measured touchdown (s; 0: none) */
    double T_support;          /* return to neutral of a loaded foot (s) */
    double T_swing;            /* of a foot in the air (s) */
    double limit;              /* saturation (rad) */
} FootDampingGains;

/* Both feet as if standing since long before (the robot starts on them: no landing). */
void foot_torque_damping_reset(FootTorqueDamping *s);
/* tau_ref, tau: [side][x, y] in the sole frames (paper's torque convention); pattern_contact:
 * the pattern's contact flags; contact: measured contact of each foot; neutral: [side][roll, pitch] the point a foot in the air returns to (the
 * ground it is about to meet, 2.8a; 0: the pattern's orientation). A loaded foot returns to 0. */
void foot_torque_damping_update(FootTorqueDamping *s, const double tau_ref[2][2],
                                const double tau[2][2], const int pattern_contact[2],
                                const int contact[2], const double neutral[2][2],
                                const FootDampingGains *g, double dt);
/* R_mod = R R_rpy(droll, dpitch, 0) (eq. 15). */
void foot_torque_damping_apply(const FootTorqueDamping *s, int side, const double R[9],
                               double R_mod[9]);

#endif
