/* The robot's kinematics and gain design, evaluated through the CasADi-generated code in
 * build/generated/hrp4c_kinematics.c (built from robot_model/hrp4c.urdf). Side index: 0 right,
 * 1 left, everywhere in the controller. */
#ifndef ROBOT_KINEMATICS_H
#define ROBOT_KINEMATICS_H

#include "hrp4c_model.h"

typedef struct {
    double pelvis_R[9];
    double chest_R[9];        /* CHEST_Y_LINK, world */
    double sole_p[2][3];      /* sole origins (F/T sensor frames), world */
    double sole_R[2][9];
    double com[3];            /* whole-body centre of mass, world */
} RobotFrames;

/* Forward kinematics of the floating base (pelvis BODY at base_p with R_rpy(base_rpy)) and the
 * 42 joints (order of the model file). */
void robot_fk(const double base_p[3], const double base_rpy[3], const double q[HRP4C_NJ],
              RobotFrames *out);

/* Both postures of a tick in one call (docs/controller.md 2.2): pat = FK(base_p, base_rpy,
 * q_pat), meas = FK(base_p, (meas_rp[0], meas_rp[1], base_rpy[2]), q_meas). */
void robot_fk_tick(const double base_p[3], const double base_rpy[3], const double q_pat[HRP4C_NJ],
                   const double meas_rp[2], const double q_meas[HRP4C_NJ], RobotFrames *pat,
                   RobotFrames *meas);

/* Analytical leg IK: sole pose relative to the pelvis (rel_p = R_B^T (p_sole - p_B),
 * rel_R = R_B^T R_sole) -> 6 joints HIP_Y, HIP_R, HIP_P, KNEE_P, ANKLE_P, ANKLE_R.
 * Returns 0 when the pose is reachable, 1 when the nearest reachable solution was returned. */
int robot_leg_ik(int side, const double rel_p[3], const double rel_R[9], double q6[6]);

/* Chest IK: R_rel = R_B^T R_chest = Ry(p) Rx(r) Rz(y) -> CHEST_P, CHEST_R, CHEST_Y. */
void robot_chest_ik(const double rel_R[9], double q3[3]);

/* Pole placement for eq. 25: K with eig(A - B K) = (p1, p2, p3). */
void robot_lipm_gains(double z_c, double T_p, double p1, double p2, double p3, double g,
                      double K[3]);

/* 0 when the generated functions need no more work memory than the fixed buffers here. */
int robot_kinematics_check_workspace(void);

#endif
