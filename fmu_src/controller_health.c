/* The health of the controller state (controller_health.h).
 *
 * To extend when ControllerState (controller.h) or a block's struct gains a field: add the
 * field to state_problem() below (CHECK_DOUBLES for doubles, CHECK_INT for ints with their
 * range) and its size to LISTED_SIZE; decide in controller_restart_blocks() whether a restart
 * keeps it. The static assertion after LISTED_SIZE fails to compile until the size is listed. */
#include <math.h>
#include <stddef.h>

#include "controller_health.h"
#include "rotation.h"

#define MEMBER_SIZE(m) sizeof(((const ControllerState *)0)->m)
/* The top-level members of ControllerState that state_problem() checks. */
#define LISTED_SIZE                                                                            \
    (MEMBER_SIZE(attitude) + MEMBER_SIZE(pattern_acc) + MEMBER_SIZE(com_vel) +                 \
     MEMBER_SIZE(com_vel_ref) + MEMBER_SIZE(zmp_ground) + MEMBER_SIZE(gains) +                 \
     MEMBER_SIZE(foot) +                                                                       \
     MEMBER_SIZE(force_diff) + MEMBER_SIZE(chest) + MEMBER_SIZE(landing) +                      \
     MEMBER_SIZE(ground) + MEMBER_SIZE(imu_calibration) + MEMBER_SIZE(zmp_ref_prev) +           \
     MEMBER_SIZE(fallen) + MEMBER_SIZE(input_rejected) + MEMBER_SIZE(tick))
/* Only the padding at the end may be left: a new field of ControllerState makes this fail. */
typedef char controller_health_lists_every_field_of_ControllerState[
    (sizeof(ControllerState) >= LISTED_SIZE &&
     sizeof(ControllerState) - LISTED_SIZE < sizeof(double)) ? 1 : -1];

/* A pitch of the ZYX attitude lies in [-pi/2, pi/2]; a little more is a filter transient, more
 * than this is a diverged estimate. */
#define PITCH_BOUND 1.6
/* Covariances a little below 0 are rounding; more is a filter that lost its positivity. */
#define COVARIANCE_FLOOR (-1e-9)
/* |ground normal| is kept 1 by the block; more than this off is a broken state. */
#define NORMAL_LENGTH_TOL 1e-6

static int all_finite(const double *x, size_t n, size_t *bad)
{
    size_t k;
    for (k = 0; k < n; ++k) {
        if (!isfinite(x[k])) {
            *bad = k;
            return 0;
        }
    }
    return 1;
}

#define CHECK_DOUBLES(field)                                                                   \
    do {                                                                                       \
        size_t bad_;                                                                           \
        const double *p_ = (const double *)(const void *)&(s->field);                          \
        if (!all_finite(p_, sizeof(s->field) / sizeof(double), &bad_)) {                       \
            *value = p_[bad_];                                                                 \
            return #field;                                                                     \
        }                                                                                      \
    } while (0)

#define CHECK_INT(field, lo, hi)                                                               \
    do {                                                                                       \
        if (s->field < (lo) || s->field > (hi)) {                                              \
            *value = (double)s->field;                                                         \
            return #field;                                                                     \
        }                                                                                      \
    } while (0)

#define CHECK_BOUND(field, condition)                                                          \
    do {                                                                                       \
        if (!(condition)) {                                                                    \
            *value = (s->field);                                                               \
            return #field " (out of bounds)";                                                  \
        }                                                                                      \
    } while (0)

const char *controller_state_problem(const ControllerState *s, double *value)
{
    *value = 0.0;
    /* 2.1 attitude */
    CHECK_DOUBLES(attitude.angle);
    CHECK_DOUBLES(attitude.bias);
    CHECK_DOUBLES(attitude.P);
    CHECK_INT(attitude.initialized, 0, 1);
    CHECK_BOUND(attitude.angle[0], fabs(s->attitude.angle[0]) <= 3.1415926535897932);
    CHECK_BOUND(attitude.angle[1], fabs(s->attitude.angle[1]) <= PITCH_BOUND);
    CHECK_BOUND(attitude.P[0][0], s->attitude.P[0][0] >= COVARIANCE_FLOOR);
    CHECK_BOUND(attitude.P[0][3], s->attitude.P[0][3] >= COVARIANCE_FLOOR);
    CHECK_BOUND(attitude.P[1][0], s->attitude.P[1][0] >= COVARIANCE_FLOOR);
    CHECK_BOUND(attitude.P[1][3], s->attitude.P[1][3] >= COVARIANCE_FLOOR);
    /* 2.1a the pattern's last pelvis positions (a restart forgets them) */
    CHECK_DOUBLES(pattern_acc.p);
    CHECK_INT(pattern_acc.n, 0, 2);
    /* 2.5 CoM velocities */
    CHECK_DOUBLES(com_vel.prev_com);
    CHECK_DOUBLES(com_vel.prev_sole_p);
    CHECK_DOUBLES(com_vel.vel);
    CHECK_INT(com_vel.initialized, 0, 1);
    CHECK_DOUBLES(com_vel_ref.prev_com);
    CHECK_DOUBLES(com_vel_ref.prev_sole_p);
    CHECK_DOUBLES(com_vel_ref.vel);
    CHECK_INT(com_vel_ref.initialized, 0, 1);
    CHECK_DOUBLES(zmp_ground);
    /* 2.6 gains (recomputed from the parameters every tick) */
    CHECK_DOUBLES(gains.z_c);
    CHECK_DOUBLES(gains.T_p);
    CHECK_DOUBLES(gains.p1);
    CHECK_DOUBLES(gains.p2);
    CHECK_DOUBLES(gains.p3);
    CHECK_DOUBLES(gains.g);
    CHECK_DOUBLES(gains.K);
    CHECK_INT(gains.valid, 0, 1);
    /* 2.8-2.10 posture/force layer */
    CHECK_DOUBLES(foot.delta);
    CHECK_DOUBLES(foot.since_touch);
    CHECK_INT(foot.was_contact[0], 0, 1);
    CHECK_INT(foot.was_contact[1], 0, 1);
    CHECK_DOUBLES(force_diff.z_ctrl);
    CHECK_DOUBLES(chest.dphi);
    CHECK_DOUBLES(chest.dtheta);
    CHECK_DOUBLES(landing.dz);
    CHECK_DOUBLES(landing.z_ref_prev);
    CHECK_INT(landing.mode[0], LANDING_SUPPORT, LANDING_EXTENDING);
    CHECK_INT(landing.mode[1], LANDING_SUPPORT, LANDING_EXTENDING);
    CHECK_INT(landing.initialized, 0, 1);
    CHECK_DOUBLES(ground.normal);
    CHECK_INT(ground.valid, 0, 1);
    CHECK_BOUND(ground.normal[2],
                fabs(sqrt(s->ground.normal[0] * s->ground.normal[0] +
                          s->ground.normal[1] * s->ground.normal[1] +
                          s->ground.normal[2] * s->ground.normal[2]) - 1.0) <= NORMAL_LENGTH_TOL);
    /* 2.0 IMU calibration */
    CHECK_DOUBLES(imu_calibration.gyro_sum);
    CHECK_DOUBLES(imu_calibration.acc_sum);
    CHECK_DOUBLES(imu_calibration.gravity_sum);
    CHECK_DOUBLES(imu_calibration.gyro_bias);
    CHECK_DOUBLES(imu_calibration.acc_bias);
    CHECK_INT(imu_calibration.samples, 0, 2147483647);
    CHECK_INT(imu_calibration.done, 0, 1);
    /* the run */
    CHECK_DOUBLES(zmp_ref_prev);
    CHECK_INT(fallen, 0, 1);
    CHECK_INT(input_rejected, 0, 1);
    CHECK_INT(tick, 0, 2147483647);
    return NULL;
}

void controller_wrap_angles(ControllerState *s)
{
    int a;
    for (a = 0; a < 2; ++a)
        if (isfinite(s->attitude.angle[a]))
            s->attitude.angle[a] = wrap_angle(s->attitude.angle[a]);
}

double controller_attitude_innovation(const ControllerState *s, const double acc[3],
                                      int calibrating)
{
    double gyro0[3] = {0.0, 0.0, 0.0}, gyro[3], a[3], roll_acc, pitch_acc, d_roll, d_pitch;
    if (!s->attitude.initialized || calibrating)
        return 0.0;
    imu_calibration_apply(&s->imu_calibration, gyro0, acc, gyro, a);
    /* the tilt the filter measures (attitude_estimator.c): a = g (-sin th, sin ph cos th,
     * cos ph cos th) */
    roll_acc = atan2(a[1], a[2]);
    pitch_acc = atan2(-a[0], hypot(a[1], a[2]));
    d_roll = fabs(wrap_angle(s->attitude.angle[0] - roll_acc));
    d_pitch = fabs(wrap_angle(s->attitude.angle[1] - pitch_acc));
    return d_roll > d_pitch ? d_roll : d_pitch;
}

static int calibration_finite(const ImuCalibration *c)
{
    size_t bad;
    return all_finite(c->gyro_sum, 3, &bad) && all_finite(c->acc_sum, 3, &bad) &&
           all_finite(c->gravity_sum, 3, &bad) && all_finite(c->gyro_bias, 3, &bad) &&
           all_finite(c->acc_bias, 3, &bad) && c->samples >= 0 && (c->done == 0 || c->done == 1);
}

void controller_restart_blocks(ControllerState *s)
{
    const ImuCalibration calibration = s->imu_calibration;
    const int keep_calibration = calibration_finite(&calibration);
    const int fallen = s->fallen ? 1 : 0;
    const int rejected = s->input_rejected ? 1 : 0;
    const int tick = s->tick < 0 ? 0 : s->tick;
    const double zmp_prev[2] = {s->zmp_ref_prev[0], s->zmp_ref_prev[1]};
    controller_reset(s);
    if (keep_calibration)
        s->imu_calibration = calibration;
    s->fallen = fallen;
    s->input_rejected = rejected;
    s->tick = tick;
    if (isfinite(zmp_prev[0]) && isfinite(zmp_prev[1])) {
        s->zmp_ref_prev[0] = zmp_prev[0];
        s->zmp_ref_prev[1] = zmp_prev[1];
    }
}
