/* Chest posture control (paper III-B, eq. 1-3; docs/controller.md 2.10). */
#ifndef CHEST_POSTURE_H
#define CHEST_POSTURE_H

typedef struct {
    double dphi, dtheta;   /* roll and pitch modification (rad) */
} ChestPosture;

void chest_posture_reset(ChestPosture *s);
/* rp_ref, rp: chest (roll, pitch) of the pattern and measured. */
void chest_posture_update(ChestPosture *s, const double rp_ref[2], const double rp[2], double k_C,
                          double T_C, double dt, double limit);
/* eq. 3: R_mod = R R_rpy(dphi, dtheta, 0). */
void chest_posture_apply(const ChestPosture *s, const double R[9], double R_mod[9]);

#endif
