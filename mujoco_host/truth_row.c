/* The MuJoCo plant's ground-truth row in C: what mujoco_host/ground_truth.py measure_row
 * computes (pybullet_host/ground_truth.py TRUTH_COLUMNS order), for the master's 5 ms loop,
 * where that function's 40-odd NumPy calls on 12 contacts cost about 300 us a period against
 * 700-1200 us of mj_step (make bench). measure_row stays the reference (and the path of
 * GroundTruth objects): tests/mujoco_plant/test_step_loop.py compares the two rows.
 *
 * Truth goes to the trace and the validation only, never to the controller.
 */
#include <math.h>

#include <mujoco/mujoco.h>

/* Columns of the row (pybullet_host/ground_truth.py: TRUTH_COLUMNS, SIDE0, SIDE). */
enum { COL_T = 0, COL_COM = 1, COL_COM_VEL = 4, COL_BODY_POS = 7, COL_BODY_VEL = 10,
       COL_BODY_OMEGA = 13, COL_ZMP = 16, COL_FORCE = 19, COL_BODY_RPY = 22, COL_CHEST_RPY = 25,
       COL_TILT = 28, COL_SIDE0 = 29, SIDE_COLUMNS = 15, COL_OTHER = 59, N_COLUMNS = 60 };

typedef struct {
    int base_body;
    int chest_body;
    int sole_body[2];           /* R, L: the bodies that carry the sole contacts */
    int has_bush;
    int bush_qadr[2][3];        /* per side: z, roll, pitch */
} truth_row_layout;

int truth_row_columns(void) { return N_COLUMNS; }

/* pybullet_host/rotations.py rpy_from_matrix, R row-major. */
static void rpy_into(double* out, const mjtNum* R)
{
    out[0] = atan2(R[7], R[8]);
    out[1] = atan2(-R[6], hypot(R[7], R[8]));
    out[2] = atan2(R[3], R[0]);
}

/* The row at the current state into out (N_COLUMNS). zmp_height: the height of the ZMP's
 * plane, NaN for the loaded points' mean height (measure_row's None). */
void truth_row(const mjModel* m, mjData* d, const truth_row_layout* L, double time,
               double zmp_height, double* out)
{
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_comVel(m, d);
    mj_subtreeVel(m, d);

    const int b = L->base_body;
    out[COL_T] = time;
    for (int k = 0; k < 3; ++k) {
        out[COL_COM + k] = d->subtree_com[3 * b + k];
        out[COL_COM_VEL + k] = d->subtree_linvel[3 * b + k];
        out[COL_BODY_POS + k] = d->qpos[k];
        out[COL_BODY_VEL + k] = d->qvel[k];
    }
    mjtNum R[9];
    mju_quat2Mat(R, d->qpos + 3);
    for (int r = 0; r < 3; ++r)       /* the free joint's angular velocity is in the body frame */
        out[COL_BODY_OMEGA + r] = R[3 * r] * d->qvel[3] + R[3 * r + 1] * d->qvel[4] +
                                  R[3 * r + 2] * d->qvel[5];

    /* Loaded contacts (contact.py loaded_contacts): the force on the robot, the ground's
     * surface point, the normal force; sums over all, and per sole. */
    double F[3] = {0, 0, 0}, M[3] = {0, 0, 0}, fn_sum = 0.0, fn_z = 0.0;
    double load[2] = {0, 0}, moment[2][3] = {{0, 0, 0}, {0, 0, 0}};
    int count[2] = {0, 0}, n_loaded = 0;
    for (int c = 0; c < d->ncon; ++c) {
        const mjContact* con = d->contact + c;
        const int adr = con->efc_address;
        if (adr < 0)
            continue;                               /* left out of the solve: no force */
        const mjtNum* f = d->efc_force + adr;
        if (!(f[0] > 0.0))
            continue;
        const int robot_is_2 = m->geom_bodyid[con->geom[1]] > 0;
        const double sign = robot_is_2 ? 1.0 : -1.0;
        const int body = m->geom_bodyid[con->geom[robot_is_2 ? 1 : 0]];
        const mjtNum* fr = con->frame;             /* rows: normal, tangent 1, tangent 2 */
        double fc[3], p[3];
        for (int j = 0; j < 3; ++j) {
            fc[j] = (fr[j] * f[0] + fr[3 + j] * f[1] + fr[6 + j] * f[2]) * sign;
            p[j] = con->pos[j] - 0.5 * con->dist * sign * fr[j];
        }
        for (int j = 0; j < 3; ++j)
            F[j] += fc[j];
        M[0] += p[1] * fc[2] - p[2] * fc[1];
        M[1] += p[2] * fc[0] - p[0] * fc[2];
        M[2] += p[0] * fc[1] - p[1] * fc[0];
        fn_sum += f[0];
        fn_z += f[0] * p[2];
        ++n_loaded;
        for (int s = 0; s < 2; ++s) {
            if (body == L->sole_body[s]) {
                load[s] += f[0];
                ++count[s];
                for (int j = 0; j < 3; ++j)
                    moment[s][j] += f[0] * p[j];
            }
        }
    }
    if (n_loaded > 0 && F[2] > 0.0) {
        const double h = isnan(zmp_height) ? fn_z / fn_sum : zmp_height;
        out[COL_ZMP] = (h * F[0] - M[1]) / F[2];
        out[COL_ZMP + 1] = (M[0] + h * F[1]) / F[2];
        out[COL_ZMP + 2] = h;
    } else {
        out[COL_ZMP] = out[COL_ZMP + 1] = out[COL_ZMP + 2] = NAN;
    }
    for (int j = 0; j < 3; ++j)
        out[COL_FORCE + j] = F[j];

    rpy_into(out + COL_BODY_RPY, R);
    rpy_into(out + COL_CHEST_RPY, d->xmat + 9 * L->chest_body);
    out[COL_TILT] = acos(fmax(-1.0, fmin(1.0, R[8])));

    for (int s = 0; s < 2; ++s) {
        double* o = out + COL_SIDE0 + SIDE_COLUMNS * s;
        const int sb = L->sole_body[s];
        o[0] = load[s] > 0.0;
        o[1] = load[s];
        o[2] = count[s];
        for (int j = 0; j < 3; ++j) {
            o[3 + j] = load[s] > 0.0 ? moment[s][j] / load[s] : NAN;
            o[6 + j] = d->xpos[3 * sb + j];
            o[12 + j] = L->has_bush ? d->qpos[L->bush_qadr[s][j]] : NAN;
        }
        rpy_into(o + 9, d->xmat + 9 * sb);
    }
    out[COL_OTHER] = count[0] + count[1] < n_loaded;
}
