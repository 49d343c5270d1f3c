/* Inverse kinematics of the modified frames to the joint command (paper III-A;
 * docs/controller.md 2.11): cmd = ref.q + (IK(modified frames) - IK(pattern frames)) for the
 * legs and the chest; every other joint passes the pattern through. */
#ifndef WHOLE_BODY_IK_H
#define WHOLE_BODY_IK_H

#include "hrp4c_model.h"

typedef struct {
    double pelvis_p[3];
    double pelvis_R[9];
    double sole_p[2][3];
    double sole_R[2][9];
    double chest_R[9];
} BodyFrames;

enum {
    IK_STATUS_RIGHT_LEG = 1,
    IK_STATUS_LEFT_LEG = 2,
    IK_STATUS_JOINT_LIMIT = 4
};

/* Returns the status bits above. */
int whole_body_ik(const double ref_q[HRP4C_NJ], const BodyFrames *pattern,
                  const BodyFrames *modified, double cmd_q[HRP4C_NJ]);

#endif
