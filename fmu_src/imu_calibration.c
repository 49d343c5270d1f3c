/* IMU bias calibration (docs/controller.md 2.0). */
#include <math.h>

#include "imu_calibration.h"
#include "rotation.h"

void imu_calibration_reset(ImuCalibration *s)
{
    for (int k = 0; k < 3; k++) {
        s->gyro_sum[k] = s->acc_sum[k] = s->gravity_sum[k] = 0.0;
        s->gyro_bias[k] = s->acc_bias[k] = 0.0;
    }
    for (int k = 0; k < 2; k++)
        s->rp_first[k] = s->rp_last[k] = 0.0;
    for (int i = 0; i <= IMU_CALIBRATION_SPAN; i++)
        for (int k = 0; k < 3; k++)
            s->soles_first[i][k] = s->soles_ring[i][k] = 0.0;
    s->samples = 0;
    s->done = 0;
    s->acc_rejected = 0;
}

static int within(const double v[3], double bound)
{
    return fabs(v[0]) <= bound && fabs(v[1]) <= bound && fabs(v[2]) <= bound;
}

/* The differencing span of a window of n samples: up to IMU_CALIBRATION_SPAN, and the two
 * ends' spans must not overlap. */
static int span_of(int n)
{
    const int m = (n - 1) / 2;
    return m < IMU_CALIBRATION_SPAN ? m : IMU_CALIBRATION_SPAN;
}

/* The kinematic pelvis's mean rate (body frame, small angles: the roll and pitch rates; yaw 0)
 * and mean acceleration (body frame) over the window of s->samples ticks. The acceleration is
 * the change of the pelvis velocity between the window's ends over the time between them, each
 * velocity differenced over `span` samples: v = -d(soles)/dt, the soles standing. */
static void window_motion(const ImuCalibration *s, double dt, double rate[3], double accel[3])
{
    const int n = s->samples, m = span_of(n);
    for (int k = 0; k < 3; k++)
        rate[k] = accel[k] = 0.0;
    if (m < 1)
        return;
    for (int k = 0; k < 2; k++)
        rate[k] = (s->rp_last[k] - s->rp_first[k]) / ((n - 1) * dt);
    const int last = (n - 1) % (IMU_CALIBRATION_SPAN + 1);
    const int before = (n - 1 - m) % (IMU_CALIBRATION_SPAN + 1);
    double a_world[3], R_B[9];
    for (int k = 0; k < 3; k++) {
        const double v_first = -(s->soles_first[m][k] - s->soles_first[0][k]) / (m * dt);
        const double v_last = -(s->soles_ring[last][k] - s->soles_ring[before][k]) / (m * dt);
        a_world[k] = (v_last - v_first) / ((n - 1 - m) * dt);
    }
    rot_rpy(s->rp_last[0], s->rp_last[1], 0.0, R_B);
    rot_apply_t(R_B, a_world, accel);
}

void imu_calibration_add(ImuCalibration *s, const double gyro[3], const double acc[3],
                         const double gravity_body[3], const double rp[2],
                         const double soles[3], double dt, int standing, int n_samples,
                         double max_gyro, double max_acc)
{
    if (s->done)
        return;
    if (!standing) {
        if (s->samples > 0)
            imu_calibration_reset(s);
        return;
    }
    const int i = s->samples;
    for (int k = 0; k < 3; k++) {
        s->gyro_sum[k] += gyro[k];
        s->acc_sum[k] += acc[k];
        s->gravity_sum[k] += gravity_body[k];
        if (i <= IMU_CALIBRATION_SPAN)
            s->soles_first[i][k] = soles[k];
        s->soles_ring[i % (IMU_CALIBRATION_SPAN + 1)][k] = soles[k];
    }
    for (int k = 0; k < 2; k++) {
        if (i == 0)
            s->rp_first[k] = rp[k];
        s->rp_last[k] = rp[k];
    }
    s->samples++;
    if (s->samples >= n_samples) {
        double gb[3], ab[3], rate[3], accel[3];
        window_motion(s, dt, rate, accel);
        for (int k = 0; k < 3; k++) {
            gb[k] = s->gyro_sum[k] / s->samples - rate[k];
            ab[k] = (s->acc_sum[k] - s->gravity_sum[k]) / s->samples - accel[k];
        }
        const int gyro_ok = within(gb, max_gyro), acc_ok = within(ab, max_acc);
        for (int k = 0; k < 3; k++) {
            s->gyro_bias[k] = gyro_ok ? gb[k] : 0.0;
            s->acc_bias[k] = acc_ok ? ab[k] : 0.0;
        }
        s->acc_rejected = !acc_ok;
        s->done = 1;
    }
}

void imu_calibration_apply(const ImuCalibration *s, const double gyro[3], const double acc[3],
                           double gyro_out[3], double acc_out[3])
{
    for (int k = 0; k < 3; k++) {
        gyro_out[k] = gyro[k] - s->gyro_bias[k];
        acc_out[k] = acc[k] - s->acc_bias[k];
    }
}

void pelvis_attitude_from_soles(const double sole_R_B[2][9], double rp[2])
{
    /* The mean sole's z axis in the pelvis frame is the world vertical (soles level): the
     * pelvis roll and pitch are those that make it vertical, R_B^T e_z = z. With
     * R_B = Ry(theta) Rx(phi) (yaw is free), R_B^T e_z = (-sin th, sin ph cos th, cos ph cos th). */
    double z[3];
    for (int k = 0; k < 3; k++)
        z[k] = 0.5 * (MAT(sole_R_B[0], k, 2) + MAT(sole_R_B[1], k, 2));
    const double n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    rp[0] = atan2(z[1], z[2]);
    rp[1] = atan2(-z[0] / n, sqrt(z[1] * z[1] + z[2] * z[2]) / n);
}
