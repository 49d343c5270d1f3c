/* One tick of the stabilizer (docs/controller.md 2): the servo layer's attitude estimate, the
 * measurement, the CoM/ZMP control layer and the posture/force control layer of the paper's
 * Fig. 2, then the inverse kinematics of the modified frames. */
#include <math.h>

#include "controller.h"
#include "ground_frame.h"
#include "robot_kinematics.h"
#include "rotation.h"
#include "whole_body_ik.h"
#include "zmp_distributor.h"
#include "posture_start.h"

enum {
    STATUS_ZMP_NOT_MEASURABLE = 16,
    STATUS_INPUT_REJECTED = 32,
    STATUS_IMU_CALIBRATING = 64,
    STATUS_LATE_TOUCHDOWN = 128,
    STATUS_ZMP_CORRECTION_BOUNDED = 256,
    STATUS_ACC_BIAS_REJECTED = 8
};

void controller_reset(ControllerState *s)
{
    attitude_estimator_reset(&s->attitude);
    pattern_acceleration_reset(&s->pattern_acc);
    com_velocity_reset(&s->com_vel);
    com_velocity_reset(&s->com_vel_ref);
    s->zmp_ground[0] = s->zmp_ground[1] = 0.0;
    lipm_gains_reset(&s->gains);
    foot_torque_damping_reset(&s->foot);
    foot_force_difference_reset(&s->force_diff);
    chest_posture_reset(&s->chest);
    landing_height_reset(&s->landing);
    ground_tilt_reset(&s->ground);
    imu_calibration_reset(&s->imu_calibration);
    s->zmp_ref_prev[0] = s->zmp_ref_prev[1] = 0.0;
    s->fallen = 0;
    s->input_rejected = 0;
    s->tick = 0;
}

static double third_pole(const RealVariables *r, const BooleanVariables *b)
{
    /* -omega_c, the stable pole of the pendulum: the best CoM/ZMP regulator (IV-C, [23]) */
    return b->lipm_pole3_is_minus_omega ? -sqrt(r->gravity / r->lipm_z_c) : r->lipm_pole3;
}

void controller_update_calculated(ControllerState *s, RealVariables *r, const BooleanVariables *b)
{
    lipm_gains_update(&s->gains, r->lipm_z_c, r->lipm_T_p, r->lipm_pole1, r->lipm_pole2,
                      third_pole(r, b), r->gravity);
    r->lipm_K1 = s->gains.K[0];
    r->lipm_K2 = s->gains.K[1];
    r->lipm_K3 = s->gains.K[2];
}

/* One sample of the IMU bias calibration (2.0): the pelvis attitude of the leg kinematics with
 * both soles flat on level ground, the specific force a robot at rest so tilted reads, and the
 * soles' midpoint seen from the pelvis in world axes (whose rate is the pelvis velocity). */
static void calibration_sample(ControllerState *s, const RealVariables *r, const double base_p[3],
                               const double gyro[3], const double acc[3], int standing,
                               int n_samples, double kinematic_rp[2])
{
    const double level[3] = {0.0, 0.0, 0.0};   /* the soles in the pelvis frame */
    RobotFrames level_frames;
    robot_fk(base_p, level, r->sensor_q, &level_frames);
    double R_B[9], gravity_body[3], soles_B[3], soles[3];
    pelvis_attitude_from_soles((const double (*)[9])level_frames.sole_R, kinematic_rp);
    rot_rpy(kinematic_rp[0], kinematic_rp[1], 0.0, R_B);
    const double g_world[3] = {0.0, 0.0, r->gravity};
    rot_apply_t(R_B, g_world, gravity_body);
    for (int k = 0; k < 3; k++)
        soles_B[k] = 0.5 * (level_frames.sole_p[0][k] + level_frames.sole_p[1][k]) - base_p[k];
    rot_apply(R_B, soles_B, soles);
    imu_calibration_add(&s->imu_calibration, gyro, acc, gravity_body, kinematic_rp, soles,
                        r->dt, standing, n_samples, r->calibration_max_gyro_bias,
                        r->calibration_max_acc_bias);
}

void controller_tick(ControllerState *s, RealVariables *r, IntegerVariables *iv,
                     BooleanVariables *b)
{
    const double dt = r->dt;
    const double g = r->gravity;
    const double fz_min = r->contact_fz_threshold;
    int status = 0;

    controller_update_calculated(s, r, b);

    const double base_p[3] = {r->ref_base_x, r->ref_base_y, r->ref_base_z};
    const double base_rpy[3] = {r->ref_base_roll, r->ref_base_pitch, r->ref_base_yaw};
    const double raw_gyro[3] = {r->sensor_imu_gyro_x, r->sensor_imu_gyro_y, r->sensor_imu_gyro_z};
    const double raw_acc[3] = {r->sensor_imu_acc_x, r->sensor_imu_acc_y, r->sensor_imu_acc_z};
    const double fz[2] = {r->sensor_ft_R_fz, r->sensor_ft_L_fz};
    /* 2.3 (first half) the measured contact of each foot */
    const int contact[2] = {fz[0] >= fz_min, fz[1] >= fz_min};

    /* 2.0 IMU bias calibration while standing still at the start: the biases are measured
     * against the attitude of the leg kinematics (soles flat on level ground); when it ends, the
     * attitude estimate restarts from that attitude if the accelerometer bias was believed. */
    const int n_calib = (int)(r->calibration_duration / dt + 0.5);
    const int calibrating = b->enable_imu_calibration && !s->imu_calibration.done && n_calib > 0;
    double kinematic_rp[2] = {0.0, 0.0};
    if (calibrating) {
        const int standing = support_phase(b->ref_contact_R, b->ref_contact_L) == PHASE_DS
                             && contact[0] && contact[1];
        calibration_sample(s, r, base_p, raw_gyro, raw_acc, standing, n_calib, kinematic_rp);
        status |= STATUS_IMU_CALIBRATING;
    }
    /* 2.1 servo layer: pelvis roll and pitch, from the sensors less their biases; 2.1a the
     * accelerometer less the pelvis acceleration the pattern plans */
    {
        double gyro[3], acc[3], a_pattern[3];
        imu_calibration_apply(&s->imu_calibration, raw_gyro, raw_acc, gyro, acc);
        pattern_acceleration_update(&s->pattern_acc, base_p, dt, g, a_pattern);
        if (b->estimator_acc_compensation && s->attitude.initialized)
            pattern_acceleration_compensate(acc, a_pattern, s->attitude.angle[0],
                                            s->attitude.angle[1], r->ref_base_yaw, acc);
        attitude_estimator_update(&s->attitude, gyro, acc, dt, r->estimator_q_angle,
                                  r->estimator_q_bias, r->estimator_r_acc);
        if (calibrating && s->imu_calibration.done && !s->imu_calibration.acc_rejected)
            attitude_estimator_set(&s->attitude, kinematic_rp[0], kinematic_rp[1]);
    }
    const double roll = s->attitude.angle[0], pitch = s->attitude.angle[1];

    RobotFrames pat_fk, meas_fk;
    /* 2.2 frames of the pattern and of the measured robot; the pelvis position and yaw are not
     * sensed, so the measured robot borrows the pattern's: only differences of its positions and
     * ground-frame quantities are used, and these do not depend on them. */
    const double meas_rp[2] = {roll, pitch};
    robot_fk_tick(base_p, base_rpy, r->ref_q, meas_rp, r->sensor_q, &pat_fk, &meas_fk);
    const RobotFrames pat = pat_fk, meas = meas_fk;  /* const: ISO C99 passes only const rows */

    double chest_rpy[3], chest_rpy_ref[3];
    rot_to_rpy(meas.chest_R, chest_rpy);
    rot_to_rpy(pat.chest_R, chest_rpy_ref);

    const FootWrench wrench[2] = {
        {r->sensor_ft_R_fx, r->sensor_ft_R_fy, r->sensor_ft_R_fz,
         r->sensor_ft_R_mx, r->sensor_ft_R_my, r->sensor_ft_R_mz},
        {r->sensor_ft_L_fx, r->sensor_ft_L_fy, r->sensor_ft_L_fz,
         r->sensor_ft_L_mx, r->sensor_ft_L_my, r->sensor_ft_L_mz}};
    /* the paper's foot torque tau = (p_i - p) x f is minus the ground moment about the sole */
    const double tau[2][2] = {{-wrench[0][3], -wrench[0][4]}, {-wrench[1][3], -wrench[1][4]}};

    /* 2.3 support phase of the pattern */
    const SupportPhase phase = support_phase(b->ref_contact_R, b->ref_contact_L);
    const int pattern_contact[2] = {b->ref_contact_R, b->ref_contact_L};

    /* 2.4 ground frames */
    GroundFrame G, G_ref;
    ground_frame_from_soles(phase, meas.sole_p, meas.sole_R, &G);
    ground_frame_from_soles(phase, pat.sole_p, pat.sole_R, &G_ref);

    /* 2.5 CoM and ZMP in the ground frames */
    double com_G[3], com_ref_G[3];
    ground_to_local(&G, meas.com, com_G);
    ground_to_local(&G_ref, pat.com, com_ref_G);
    com_velocity_update(&s->com_vel, phase, &G, meas.com, meas.sole_p, dt, r->estimator_com_vel_T);
    com_velocity_update(&s->com_vel_ref, phase, &G_ref, pat.com, pat.sole_p, dt,
                        r->estimator_com_vel_T);

    double zmp_w[2];
    if (measured_zmp(meas.sole_p, meas.sole_R, wrench, G.o[2], fz_min, zmp_w)) {
        const double p[3] = {zmp_w[0], zmp_w[1], G.o[2]};
        double p_G[3];
        ground_to_local(&G, p, p_G);
        s->zmp_ground[0] = p_G[0];
        s->zmp_ground[1] = p_G[1];
    } else {
        status |= STATUS_ZMP_NOT_MEASURABLE;   /* both feet unloaded: hold the last ZMP */
    }
    double zmp_ref_G[3];
    {
        const double p[3] = {r->ref_zmp_x, r->ref_zmp_y, G_ref.o[2]};
        ground_to_local(&G_ref, p, zmp_ref_G);
    }

    /* 2.6 CoM/ZMP control layer: the modified ZMP reference p^{d*}, per ground-frame axis */
    const double p_aux[2] = {r->lipm_p_aux_x, r->lipm_p_aux_y};
    const double max_correction[2] = {r->lipm_max_correction_x, r->lipm_max_correction_y};
    /* ZMP-delay feed-forward: the pattern ZMP's rate, world, in the ground frame's axes */
    double zmp_ref_rate[2] = {0.0, 0.0};
    if (s->tick > 0) {
        const double d[3] = {(r->ref_zmp_x - s->zmp_ref_prev[0]) / dt,
                             (r->ref_zmp_y - s->zmp_ref_prev[1]) / dt, 0.0};
        const GroundFrame axes = {{0.0, 0.0, 0.0}, G_ref.yaw};
        double d_G[3];
        ground_to_local(&axes, d, d_G);
        zmp_ref_rate[0] = d_G[0];
        zmp_ref_rate[1] = d_G[1];
    }
    s->zmp_ref_prev[0] = r->ref_zmp_x;
    s->zmp_ref_prev[1] = r->ref_zmp_y;
    double p_star[3] = {0.0, 0.0, 0.0};
    for (int a = 0; a < 2; a++) {
        const double x[3] = {com_G[a], s->com_vel.vel[a], s->zmp_ground[a]};
        const double x_ref[3] = {com_ref_G[a], s->com_vel_ref.vel[a], zmp_ref_G[a]};
        if (!b->enable_lipm || phase == PHASE_NONE) {
            p_star[a] = zmp_ref_G[a];
            continue;
        }
        double u;
        if (iv->lipm_mode == 1)
            u = lipm_preliminary_zmp(r->lipm_k_p, r->lipm_k_d, p_aux[a], x, x_ref);
        else
            u = lipm_tracking_zmp(s->gains.K, x, x_ref) + r->lipm_T_ff * zmp_ref_rate[a];
        /* a bounded correction: the ZMP demand stays within reach of the feet */
        const double bounded = clampd(u - zmp_ref_G[a], -max_correction[a], max_correction[a]);
        if (bounded != u - zmp_ref_G[a])
            status |= STATUS_ZMP_CORRECTION_BOUNDED;
        p_star[a] = zmp_ref_G[a] + bounded;
    }
    double p_star_w[3];
    ground_to_world(&G_ref, p_star, p_star_w);

    /* 2.7 ZMP distributor, on the pattern's soles */
    const SolePolygon poly = {r->robot_sole_x_min, r->robot_sole_x_max, r->robot_sole_y_inner,
                              r->robot_sole_y_outer};
    ZmpDistribution dist;
    zmp_distribute(p_star_w, phase, pat.sole_p, pat.sole_R, &poly, r->zmp_polygon_margin,
                   b->zmp_limit_double_support, r->robot_mass, g, &dist);

    /* 2.8b bumpless start: the modifications begin from the posture the robot stands in */
    if (s->tick == 0 && b->enable_posture_start) {
        double delta[2][2], dz[2];
        posture_start_offsets(&pat, &meas, base_p, delta, dz);
        for (int i = 0; i < 2; i++) {
            if (b->enable_foot_damping) {
                s->foot.delta[i][0] = clampd(delta[i][0], -r->foot_damping_max_angle,
                                             r->foot_damping_max_angle);
                s->foot.delta[i][1] = clampd(delta[i][1], -r->foot_damping_max_angle,
                                             r->foot_damping_max_angle);
            }
            if (b->enable_landing)
                s->landing.dz[i] = clampd(dz[i], -r->landing_max_offset, r->landing_max_offset);
        }
    }

    /* 2.8-2.10 posture/force control layer */
    /* 2.8a the ground under the pattern's single-support foot, while it is loaded */
    const int support = phase == PHASE_SS_R && contact[0] ? 0
                      : phase == PHASE_SS_L && contact[1] ? 1 : -1;
    if (support >= 0)
        ground_tilt_update(&s->ground, meas.sole_R[support], dt, r->foot_damping_T_ground);
    double neutral[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
    if (b->foot_damping_follow_ground && s->ground.valid)
        for (int i = 0; i < 2; i++)
            ground_tilt_neutral(&s->ground, pat.sole_R[i], pat.pelvis_R, meas.pelvis_R,
                                neutral[i]);
    if (b->enable_foot_damping) {
        const FootDampingGains fg = {r->foot_damping_D_roll, r->foot_damping_D_pitch,
                                     r->foot_damping_D_touchdown, r->foot_damping_T_landing,
                                     r->foot_damping_T_support, r->foot_damping_T_swing,
                                     r->foot_damping_max_angle};
        foot_torque_damping_update(&s->foot, (const double (*)[2])dist.tau_sole, tau,
                                   pattern_contact, contact, (const double (*)[2])neutral, &fg,
                                   dt);
    } else {
        foot_torque_damping_reset(&s->foot);
    }

    if (b->enable_force_diff)
        /* In the pattern's double support, also while a foot that should be down is still in
         * the air (the force error then lengthens that leg until it carries its share: a late
         * touchdown would otherwise leave the ZMP on the other foot), and in the measured one
         * (a foot that landed early carries only its share, zero until the pattern's double
         * support). */
        foot_force_difference_update(&s->force_diff, dist.f_z, fz,
                                     phase == PHASE_DS || (b->force_diff_in_measured_ds
                                                           && contact[0] && contact[1]),
                                     r->force_diff_D, r->force_diff_T, dt, r->force_diff_max_z);
    else
        foot_force_difference_reset(&s->force_diff);

    /* 2.9a landing height */
    if (b->enable_landing) {
        const double z_ref[2] = {pat.sole_p[0][2], pat.sole_p[1][2]};
        const LandingGains lg = {r->landing_touch_force, r->landing_extend_speed,
                                 r->landing_release_T, r->landing_max_offset};
        if (landing_height_update(&s->landing, pattern_contact, contact, fz, z_ref, &lg, dt))
            status |= STATUS_LATE_TOUCHDOWN;
    } else {
        landing_height_reset(&s->landing);
    }

    if (b->enable_chest) {
        const double rp_ref[2] = {chest_rpy_ref[0], chest_rpy_ref[1]};
        const double rp[2] = {chest_rpy[0], chest_rpy[1]};
        chest_posture_update(&s->chest, rp_ref, rp, r->chest_k_C, r->chest_T_C, dt,
                             r->chest_max_angle);
    } else {
        chest_posture_reset(&s->chest);
    }

    /* 2.11 the modified frames, and their inverse kinematics */
    BodyFrames pattern, modified;
    for (int k = 0; k < 3; k++)
        pattern.pelvis_p[k] = base_p[k];
    rot_copy(pat.pelvis_R, pattern.pelvis_R);
    rot_copy(pat.chest_R, pattern.chest_R);
    for (int i = 0; i < 2; i++) {
        for (int k = 0; k < 3; k++)
            pattern.sole_p[i][k] = pat.sole_p[i][k];
        rot_copy(pat.sole_R[i], pattern.sole_R[i]);
    }
    modified = pattern;
    foot_torque_damping_apply(&s->foot, 0, pattern.sole_R[0], modified.sole_R[0]);
    foot_torque_damping_apply(&s->foot, 1, pattern.sole_R[1], modified.sole_R[1]);
    double phi_ctrl = 0.0;
    if (iv->force_diff_mode == 0)
        phi_ctrl = foot_force_difference_pelvis(&s->force_diff, r->robot_hip_distance,
                                                pattern.pelvis_R, modified.pelvis_R);
    else
        foot_force_difference_soles(&s->force_diff, (const double (*)[3])pattern.sole_p,
                                    modified.sole_p);
    for (int i = 0; i < 2; i++)
        if (s->landing.dz[i] != 0.0)
            modified.sole_p[i][2] += s->landing.dz[i];
    chest_posture_apply(&s->chest, pattern.chest_R, modified.chest_R);
    status |= whole_body_ik(r->ref_q, &pattern, &modified, r->cmd_q);

    /* 2.12 diagnostics */
    if (fabs(roll) > r->fall_tilt_limit || fabs(pitch) > r->fall_tilt_limit)
        s->fallen = 1;
    if (s->imu_calibration.acc_rejected)
        status |= STATUS_ACC_BIAS_REJECTED;
    if (s->input_rejected)   /* cleared by the host at the end of the communication step */
        status |= STATUS_INPUT_REJECTED;

    double w[3];
    ground_to_world(&G_ref, com_G, w);   /* the ground frame tracked through the pattern (IV-A) */
    r->est_com_x = w[0];
    r->est_com_y = w[1];
    r->est_com_z = w[2];
    r->est_com_vel_x = s->com_vel.vel[0];
    r->est_com_vel_y = s->com_vel.vel[1];
    {
        const double p[3] = {s->zmp_ground[0], s->zmp_ground[1], 0.0};
        ground_to_world(&G_ref, p, w);
        r->est_zmp_x = w[0];
        r->est_zmp_y = w[1];
    }
    r->est_pelvis_roll = roll;
    r->est_pelvis_pitch = pitch;
    r->est_chest_roll = chest_rpy[0];
    r->est_chest_pitch = chest_rpy[1];
    r->est_tau_R_x = tau[0][0];
    r->est_tau_R_y = tau[0][1];
    r->est_tau_L_x = tau[1][0];
    r->est_tau_L_y = tau[1][1];
    r->pattern_com_x = pat.com[0];
    r->pattern_com_y = pat.com[1];
    r->pattern_com_z = pat.com[2];
    r->pattern_com_vel_x = s->com_vel_ref.vel[0];
    r->pattern_com_vel_y = s->com_vel_ref.vel[1];
    r->ctrl_zmp_x = p_star_w[0];
    r->ctrl_zmp_y = p_star_w[1];
    r->ctrl_alpha = dist.alpha;
    r->ctrl_tau_R_x = dist.tau_sole[0][0];
    r->ctrl_tau_R_y = dist.tau_sole[0][1];
    r->ctrl_tau_L_x = dist.tau_sole[1][0];
    r->ctrl_tau_L_y = dist.tau_sole[1][1];
    r->ctrl_foot_R_roll = s->foot.delta[0][0];
    r->ctrl_foot_R_pitch = s->foot.delta[0][1];
    r->ctrl_foot_L_roll = s->foot.delta[1][0];
    r->ctrl_foot_L_pitch = s->foot.delta[1][1];
    r->ctrl_z_ctrl = s->force_diff.z_ctrl;
    r->ctrl_pelvis_roll = phi_ctrl;
    r->ctrl_landing_R_z = s->landing.dz[0];
    r->ctrl_landing_L_z = s->landing.dz[1];
    {
        /* the ground estimate as the roll and pitch of its normal, world */
        const double *n = s->ground.normal;
        r->ctrl_foot_ground_roll = atan2(-n[1], n[2]);
        r->ctrl_foot_ground_pitch = atan2(n[0], sqrt(n[1] * n[1] + n[2] * n[2]));
    }
    r->est_gyro_bias_x = s->imu_calibration.gyro_bias[0];
    r->est_gyro_bias_y = s->imu_calibration.gyro_bias[1];
    r->est_gyro_bias_z = s->imu_calibration.gyro_bias[2];
    r->est_acc_bias_x = s->imu_calibration.acc_bias[0];
    r->est_acc_bias_y = s->imu_calibration.acc_bias[1];
    r->est_acc_bias_z = s->imu_calibration.acc_bias[2];
    r->ctrl_chest_roll = s->chest.dphi;
    r->ctrl_chest_pitch = s->chest.dtheta;
    iv->diag_phase = (int)phase;
    iv->diag_status = status;
    iv->diag_tick = s->tick;
    b->diag_contact_R = contact[0];
    b->diag_contact_L = contact[1];
    b->diag_fallen = s->fallen;
    s->tick++;
}
