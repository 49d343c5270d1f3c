/* Modified frames -> joint command (paper III-A; docs/controller.md 2.11). The command is the
 * pattern's own joint angles plus the difference the modification makes through the IK, so
 * joints nothing modifies pass through bit for bit. */
#include "whole_body_ik.h"
#include "robot_kinematics.h"
#include "rotation.h"

static void sole_relative_to_pelvis(const BodyFrames *f, int side, double rel_p[3],
                                    double rel_R[9])
{
    double d[3];
    for (int k = 0; k < 3; k++)
        d[k] = f->sole_p[side][k] - f->pelvis_p[k];
    rot_apply_t(f->pelvis_R, d, rel_p);
    rot_mul_tn(f->pelvis_R, f->sole_R[side], rel_R);
}

/* cmd[j] = ref[j] + (q_mod - q_pat), clamped to the joint limits where it changed. */
static int add_correction(const double ref_q[HRP4C_NJ], int first, int n, const double *q_mod,
                          const double *q_pat, double cmd_q[HRP4C_NJ])
{
    int clamped = 0;
    for (int k = 0; k < n; k++) {
        const int j = first + k;
        const double dq = q_mod[k] - q_pat[k];
        if (dq == 0.0)
            continue;
        double q = ref_q[j] + dq;
        if (q < HRP4C_JOINT_LOWER[j]) {
            q = HRP4C_JOINT_LOWER[j];
            clamped = 1;
        } else if (q > HRP4C_JOINT_UPPER[j]) {
            q = HRP4C_JOINT_UPPER[j];
            clamped = 1;
        }
        cmd_q[j] = q;
    }
    return clamped;
}

int whole_body_ik(const double ref_q[HRP4C_NJ], const BodyFrames *pattern,
                  const BodyFrames *modified, double cmd_q[HRP4C_NJ])
{
    int status = 0, clamped = 0;
    for (int j = 0; j < HRP4C_NJ; j++)
        cmd_q[j] = ref_q[j];

    static const int leg_first[2] = {HRP4C_RLEG_FIRST, HRP4C_LLEG_FIRST};
    static const int leg_status[2] = {IK_STATUS_RIGHT_LEG, IK_STATUS_LEFT_LEG};
    for (int side = 0; side < 2; side++) {
        double rel_p[3], rel_R[9], q_mod[6], q_pat[6];
        sole_relative_to_pelvis(modified, side, rel_p, rel_R);
        if (robot_leg_ik(side, rel_p, rel_R, q_mod))
            status |= leg_status[side];
        /* Either IK falling back to its nearest solution spoils the correction. */
        sole_relative_to_pelvis(pattern, side, rel_p, rel_R);
        if (robot_leg_ik(side, rel_p, rel_R, q_pat))
            status |= leg_status[side];
        clamped |= add_correction(ref_q, leg_first[side], 6, q_mod, q_pat, cmd_q);
    }

    double rel_R[9], q_mod[3], q_pat[3];
    rot_mul_tn(modified->pelvis_R, modified->chest_R, rel_R);
    robot_chest_ik(rel_R, q_mod);
    rot_mul_tn(pattern->pelvis_R, pattern->chest_R, rel_R);
    robot_chest_ik(rel_R, q_pat);
    clamped |= add_correction(ref_q, HRP4C_CHEST_FIRST, 3, q_mod, q_pat, cmd_q);

    return status | (clamped ? IK_STATUS_JOINT_LIMIT : 0);
}
