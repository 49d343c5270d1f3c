/* Accelerometer compensation by the pattern's pelvis acceleration (docs/controller.md 2.1a).
 * The accelerometer's tilt is the Kalman filter's measurement (2.1); while walking it also reads
 * the pelvis's sideways and forward acceleration, about 0.5 m/s^2, i.e. 50 mrad of false tilt,
 * and the filter follows that by its gain: measured on the compliant plant, 8 mrad RMS of roll
 * and 7 of pitch error on the paper's walk, 6 mm RMS of sagittal CoM estimate. The pattern
 * plans that acceleration, so the filter is given the specific force less the planned part.
 * Not in the paper. */
#include "pattern_acceleration.h"
#include "rotation.h"

void pattern_acceleration_reset(PatternAcceleration *s)
{
    for (int i = 0; i < 3; i++)
        s->p[0][i] = s->p[1][i] = 0.0;
    s->n = 0;
}

void pattern_acceleration_update(PatternAcceleration *s, const double base_p[3], double dt,
                                 double a_max, double a_world[3])
{
    for (int i = 0; i < 3; i++) {
        const double a = s->n >= 2 ? (base_p[i] - 2.0 * s->p[0][i] + s->p[1][i]) / (dt * dt)
                                   : 0.0;
        a_world[i] = clampd(a, -a_max, a_max);
        s->p[1][i] = s->p[0][i];
        s->p[0][i] = base_p[i];
    }
    if (s->n < 2)
        s->n++;
}

void pattern_acceleration_compensate(const double acc[3], const double a_world[3], double roll,
                                     double pitch, double yaw, double acc_out[3])
{
    double R[9], a_body[3];
    rot_rpy(roll, pitch, yaw, R);
    rot_apply_t(R, a_world, a_body);
    for (int i = 0; i < 3; i++)
        acc_out[i] = acc[i] - a_body[i];
}
