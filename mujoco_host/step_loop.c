/* The MuJoCo plant's physics steps of one control period, in C: the servo command of each
 * step, the state saved for a torque-limit repeat, mj_step and the torque-limit check, as
 * mujoco_host/servos.py (VelocityServos.interpolate, command, over_limit) and
 * mujoco_host/plant.py (Plant._run) write them, operation for operation and in the same
 * order, so that this loop and the Python one give the same state bit for bit
 * (tests/mujoco_plant/test_step_loop.py). Python still does what is rare: a step whose servo
 * torque passed its limit is handed back (the secant repeats of servos.saturate), and a period
 * with a push active runs the Python loop (plant._apply_pushes).
 *
 * Why: per physics step the Python loop made about 20 NumPy calls and 4 engine calls, about
 * 120 us on this project's 2 GHz machines against an mj_step of 140-250 us (make bench,
 * group 6): the host's work around the engine, which issue 11 asks to be at most a quarter
 * of the loop.
 *
 * Built with truth_row.c into build/mujoco_native.so against the headers and the libmujoco of
 * the installed `mujoco` wheel (native.py, which checks at load that the library it runs with
 * is the one of the headers it was built against).
 */
#define _POSIX_C_SOURCE 199309L  /* clock_gettime under -std=c99 */
#include <math.h>
#include <time.h>

#include <mujoco/mujoco.h>

/* The servos' constants, as VelocityServos holds them (arrays of n_joints, model order;
 * addresses into qpos, qvel and the sparse inertia M). */
typedef struct {
    int n_joints;
    const int* qadr;
    const int* dadr;
    const int* madr;
    double kp;              /* position_gain */
    double kd;              /* velocity_gain */
    double dt;              /* physics step, s */
    int has_effort;         /* the torque band and limit apply */
    const double* kv;
    const double* effort_kv;    /* effort / kv */
    const double* effort_dt;    /* effort * dt */
    const double* limit;        /* (1 + LIMIT_TOLERANCE) effort */
    double band_factor;
} step_loop_servos;

/* One period's interpolation (VelocityServos.interpolate): the target of step i (1..n) is
 * q_cmd when k = i - 1 + ff equals n, else q0 + dq k; vel the fed-forward velocity. */
typedef struct {
    int n;
    int ff;                 /* 0 with velocity feed-forward, else 1 */
    const double* q0;
    const double* dq;
    const double* q_cmd;
    const double* vel;
} step_loop_period;

/* The MuJoCo these layouts are of (native.py checks it against the running library). */
int native_header_version(void) { return mjVERSION_HEADER; }

static double seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Steps `first`..p->n of the period. Returns 0 when all were made, else the index i of the
 * step after which a servo torque passed its limit: that step has been made, `state` holds
 * the state before it and d->ctrl its command, for the caller's repeat. `target` receives
 * each step's targets (the last one made); `engine_seconds` grows by the time in mj_step. */
int step_loop_run(const mjModel* m, mjData* d, const step_loop_servos* s,
                  const step_loop_period* p, int first, double* target, mjtNum* state,
                  double* engine_seconds)
{
    const int nj = s->n_joints;
    for (int i = first; i <= p->n; ++i) {
        const int k = i - 1 + p->ff;
        for (int j = 0; j < nj; ++j)
            target[j] = (k == p->n) ? p->q_cmd[j] : p->q0[j] + p->dq[j] * (double)k;

        /* VelocityServos.command: dv = kp (target - q) / dt + kd (vel - v), clipped to the
         * band, ctrl = v + dv. */
        for (int j = 0; j < nj; ++j) {
            const double q = d->qpos[s->qadr[j]];
            const double v = d->qvel[s->dadr[j]];
            double dv = s->kp * (target[j] - q) / s->dt + s->kd * (p->vel[j] - v);
            if (s->has_effort) {
                const double band = s->band_factor *
                                    (s->effort_kv[j] + s->effort_dt[j] / d->M[s->madr[j]]);
                if (dv < -band) dv = -band;
                if (dv > band) dv = band;
            }
            d->ctrl[j] = v + dv;
        }

        mj_getState(m, d, state, mjSTATE_INTEGRATION);
        const double t0 = seconds();
        mj_step(m, d);
        *engine_seconds += seconds() - t0;

        /* VelocityServos.over_limit: |kv (ctrl - v_end)| > limit. */
        if (s->has_effort) {
            for (int j = 0; j < nj; ++j) {
                const double f = s->kv[j] * (d->ctrl[j] - d->qvel[s->dadr[j]]);
                if (fabs(f) > s->limit[j])
                    return i;
            }
        }
    }
    return 0;
}
