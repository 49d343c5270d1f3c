/* One controller tick of the stabilizer (docs/controller.md 2): the blocks in their order.
 * Knows the FMU variables by their generated names, nothing of FMI. */
#ifndef CONTROLLER_H
#define CONTROLLER_H

#include "fmu_variables.h"
#include "attitude_estimator.h"
#include "pattern_acceleration.h"
#include "measurement.h"
#include "lipm_tracking.h"
#include "foot_torque_damping.h"
#include "foot_force_difference.h"
#include "chest_posture.h"
#include "landing_height.h"
#include "imu_calibration.h"
#include "ground_tilt.h"

typedef struct {
    AttitudeEstimator attitude;
    PatternAcceleration pattern_acc;
    ComVelocity com_vel;           /* measured robot */
    ComVelocity com_vel_ref;       /* pattern */
    double zmp_ground[2];          /* last measurable ZMP, ground frame */
    LipmGains gains;
    FootTorqueDamping foot;
    FootForceDifference force_diff;
    ChestPosture chest;
    LandingHeight landing;
    GroundTilt ground;
    ImuCalibration imu_calibration;
    double zmp_ref_prev[2];        /* pattern ZMP of the previous tick, world (feed-forward) */
    int fallen;
    int input_rejected;            /* an input was rejected in this communication step */
    int tick;
} ControllerState;

void controller_reset(ControllerState *s);
/* The gains K and any other calculated parameter, from the current parameters. */
void controller_update_calculated(ControllerState *s, RealVariables *r, const BooleanVariables *b);
/* One tick: reads inputs and parameters, updates the state, writes every output. */
void controller_tick(ControllerState *s, RealVariables *r, IntegerVariables *iv,
                     BooleanVariables *b);

#endif
