/* Calls into the CasADi-generated kinematics (build/generated/hrp4c_kinematics.c). The
 * generated functions are re-entrant and, being SX functions, need at most small work arrays:
 * fixed buffers on the stack serve them, checked once by robot_kinematics_check_workspace(), so
 * nothing is allocated per call. */
#include "robot_kinematics.h"
#include "hrp4c_kinematics.h"

#define MAX_ARG 8
#define MAX_RES 14
#define MAX_IW 8
#define MAX_W 256

typedef int (*WorkFn)(casadi_int *, casadi_int *, casadi_int *, casadi_int *);

static int fits(WorkFn work)
{
    casadi_int n_arg = 0, n_res = 0, n_iw = 0, n_w = 0;
    if (work(&n_arg, &n_res, &n_iw, &n_w) != 0)
        return 0;
    return n_arg <= MAX_ARG && n_res <= MAX_RES && n_iw <= MAX_IW && n_w <= MAX_W;
}

int robot_kinematics_check_workspace(void)
{
    return fits(hrp4c_fk_work) && fits(hrp4c_fk_tick_work) && fits(hrp4c_leg_ik_right_work) && fits(hrp4c_leg_ik_left_work)
        && fits(hrp4c_chest_ik_work) && fits(hrp4c_lipm_gains_work) ? 0 : 1;
}

void robot_fk(const double base_p[3], const double base_rpy[3], const double q[HRP4C_NJ],
              RobotFrames *out)
{
    const casadi_real *arg[MAX_ARG] = {base_p, base_rpy, q};
    casadi_real *res[MAX_RES] = {out->pelvis_R, out->chest_R, out->sole_p[0], out->sole_R[0],
                                 out->sole_p[1], out->sole_R[1], out->com};
    casadi_int iw[MAX_IW];
    casadi_real w[MAX_W];
    hrp4c_fk(arg, res, iw, w, 0);
}

void robot_fk_tick(const double base_p[3], const double base_rpy[3], const double q_pat[HRP4C_NJ],
                   const double meas_rp[2], const double q_meas[HRP4C_NJ], RobotFrames *pat,
                   RobotFrames *meas)
{
    const casadi_real *arg[MAX_ARG] = {base_p, base_rpy, q_pat, meas_rp, q_meas};
    casadi_real *res[MAX_RES] = {pat->pelvis_R, pat->chest_R, pat->sole_p[0], pat->sole_R[0],
                                 pat->sole_p[1], pat->sole_R[1], pat->com,
                                 meas->pelvis_R, meas->chest_R, meas->sole_p[0], meas->sole_R[0],
                                 meas->sole_p[1], meas->sole_R[1], meas->com};
    casadi_int iw[MAX_IW];
    casadi_real w[MAX_W];
    hrp4c_fk_tick(arg, res, iw, w, 0);
}

int robot_leg_ik(int side, const double rel_p[3], const double rel_R[9], double q6[6])
{
    double status = 0.0;
    const casadi_real *arg[MAX_ARG] = {rel_p, rel_R};
    casadi_real *res[MAX_RES] = {q6, &status};
    casadi_int iw[MAX_IW];
    casadi_real w[MAX_W];
    if (side == 0)
        hrp4c_leg_ik_right(arg, res, iw, w, 0);
    else
        hrp4c_leg_ik_left(arg, res, iw, w, 0);
    return status != 0.0;
}

void robot_chest_ik(const double rel_R[9], double q3[3])
{
    const casadi_real *arg[MAX_ARG] = {rel_R};
    casadi_real *res[MAX_RES] = {q3};
    casadi_int iw[MAX_IW];
    casadi_real w[MAX_W];
    hrp4c_chest_ik(arg, res, iw, w, 0);
}

void robot_lipm_gains(double z_c, double T_p, double p1, double p2, double p3, double g,
                      double K[3])
{
    const casadi_real *arg[MAX_ARG] = {&z_c, &T_p, &p1, &p2, &p3, &g};
    casadi_real *res[MAX_RES] = {K};
    casadi_int iw[MAX_IW];
    casadi_real w[MAX_W];
    hrp4c_lipm_gains(arg, res, iw, w, 0);
}
