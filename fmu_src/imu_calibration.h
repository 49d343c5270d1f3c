/* IMU bias calibration while the robot stands at the start (docs/controller.md 2.0).
 * The gyro reads the pelvis rate plus its bias; the accelerometer reads gravity and the pelvis
 * acceleration in the pelvis frame plus its bias. The pelvis attitude and its motion come from
 * the leg kinematics, the soles being flat on level ground: an accelerometer bias is otherwise
 * unobservable (it looks like a tilt to the attitude filter, and the posture controls would
 * lean the robot by it). The robot is not still while it stands at the start (the pattern's
 * preview shifts the CoM from the first tick: measured, a pelvis rate of
 * 0.013 rad/s and 0.05 m/s^2 of mean acceleration over the first 0.5 s), so the window's mean
 * rate and acceleration of the kinematic pelvis are taken out of the biases. */
#ifndef IMU_CALIBRATION_H
#define IMU_CALIBRATION_H

/* Samples over which each end velocity of the window is differenced (at most). */
#define IMU_CALIBRATION_SPAN 8

typedef struct {
    double gyro_sum[3], acc_sum[3], gravity_sum[3];  /* sums over the calibration ticks */
    int samples;
    int done;              /* the biases below are final */
    int acc_rejected;      /* the accelerometer bias found was beyond its bound: not used */
    double gyro_bias[3];   /* rad/s, body frame */
    double acc_bias[3];    /* m/s^2, body frame */
    /* The kinematic pelvis over the window: roll and pitch of the first and latest sample; the
     * soles' midpoint seen from the pelvis in world axes (its rate is minus the pelvis
     * velocity, the soles standing) at the first samples and the latest ones (a ring). */
    double rp_first[2], rp_last[2];
    double soles_first[IMU_CALIBRATION_SPAN + 1][3];
    double soles_ring[IMU_CALIBRATION_SPAN + 1][3];
} ImuCalibration;

void imu_calibration_reset(ImuCalibration *s);
/* One tick of the calibration window: gravity_body is g R_B^T e_z for the kinematic pelvis
 * attitude rp (R_B = R_rpy(rp[0], rp[1], 0)), soles the soles' midpoint minus the pelvis
 * origin in world axes (R_B times its pelvis-frame value), dt the tick. standing: both soles
 * loaded in the pattern's double support; a tick not standing after the window began starts it
 * again (the means need one unbroken window). After n_samples ticks the biases are computed
 * and `done` set. A bias larger than its bound (max_gyro rad/s, max_acc m/s^2, per axis) is
 * not believed: that sensor's bias stays 0 (an accelerometer "bias" of 0.34 m/s^2 is what a
 * robot standing on a 2 degree slope would find, the soles not being level). */
void imu_calibration_add(ImuCalibration *s, const double gyro[3], const double acc[3],
                         const double gravity_body[3], const double rp[2],
                         const double soles[3], double dt, int standing, int n_samples,
                         double max_gyro, double max_acc);
/* The sensor values with the biases removed (unchanged until the calibration is done). */
void imu_calibration_apply(const ImuCalibration *s, const double gyro[3], const double acc[3],
                           double gyro_out[3], double acc_out[3]);
/* Pelvis roll and pitch for which the mean of the two soles (sole_R_B: their rotations in the
 * pelvis frame, from the encoders) is level. */
void pelvis_attitude_from_soles(const double sole_R_B[2][9], double rp[2]);

#endif
