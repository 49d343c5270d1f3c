/* The pelvis acceleration the walking pattern plans, for the attitude estimator's accelerometer
 * (docs/controller.md 2.1a): the accelerometer measures gravity plus the pelvis's own
 * acceleration, and the pattern knows the latter ahead of the sensors. */
#ifndef PATTERN_ACCELERATION_H
#define PATTERN_ACCELERATION_H

typedef struct {
    double p[2][3];   /* pattern pelvis position of ticks k-1 and k-2 (world) */
    int n;            /* positions seen so far, up to 2 */
} PatternAcceleration;

void pattern_acceleration_reset(PatternAcceleration *s);
/* Takes the pattern's pelvis position of this tick; a_world = its second difference over the
 * last three ticks (the acceleration of tick k-1), 0 until three positions were seen, each
 * component limited to +-a_max (a jump in the pattern is not a motion of the robot). */
void pattern_acceleration_update(PatternAcceleration *s, const double base_p[3], double dt,
                                 double a_max, double a_world[3]);
/* The specific force of a pelvis at rest: acc less the pattern's acceleration a_world carried
 * into the pelvis frame of attitude (roll, pitch, yaw), R_rpy(roll, pitch, yaw)^T a_world;
 * acc_out may be acc. */
void pattern_acceleration_compensate(const double acc[3], const double a_world[3], double roll,
                                     double pitch, double yaw, double acc_out[3]);

#endif
