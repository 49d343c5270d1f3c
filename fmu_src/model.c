/* The model behind the FMI glue: start values, consistency checks the variable table cannot
 * express, and the controller ticks (see model.h). */
#include <stdio.h>

#include "model.h"
#include "robot_kinematics.h"

/* The FMU's joint vectors and the model file's must be the same length. */
typedef char joint_count_matches[(FMU_NJ == HRP4C_NJ) ? 1 : -1];

void model_set_start_values(Model *m)
{
    fmu_set_start_values(&m->r, &m->i, &m->b);
    controller_reset(&m->ctrl);
    model_update_calculated(m);
}

int model_self_check(char *why, unsigned long why_size)
{
    if (robot_kinematics_check_workspace() != 0) {
        snprintf(why, why_size, "the generated kinematics need larger work arrays than "
                 "fmu_src/robot_kinematics.c provides");
        return 1;
    }
    return 0;
}

void model_update_calculated(Model *m)
{
    controller_update_calculated(&m->ctrl, &m->r, &m->b);
}

double model_period(const Model *m)
{
    return m->r.dt;
}

void model_note_rejected_input(Model *m)
{
    m->ctrl.input_rejected = 1;
}

void model_end_step(Model *m)
{
    m->ctrl.input_rejected = 0;
}

/* Relations between parameters that their individual min/max cannot express. */
static ModelStatus check_parameters(const Model *m, ModelLogger log, void *context)
{
    char msg[256];
    const RealVariables *r = &m->r;
    if (!(r->robot_sole_x_min < r->robot_sole_x_max)) {
        snprintf(msg, sizeof msg, "robot.sole.x_min = %g must be below robot.sole.x_max = %g",
                 r->robot_sole_x_min, r->robot_sole_x_max);
    } else if (!(r->robot_sole_y_inner + r->robot_sole_y_outer > 0.0)) {
        snprintf(msg, sizeof msg, "the sole polygon is empty: robot.sole.y_inner + "
                 "robot.sole.y_outer = %g must be positive",
                 r->robot_sole_y_inner + r->robot_sole_y_outer);
    } else {
        return MODEL_OK;
    }
    if (log)
        log(context, MODEL_ERROR, "logStatusError", msg);
    return MODEL_ERROR;
}

static void report_events(int fallen_before, int status_before, const Model *m, ModelLogger log,
                          void *context)
{
    char msg[160];
    if (!log)
        return;
    if (!fallen_before && m->ctrl.fallen) {
        snprintf(msg, sizeof msg, "tick %d: pelvis tilt (roll %.3f, pitch %.3f rad) beyond "
                 "fall.tilt_limit %.3f rad: diag.fallen latched", m->i.diag_tick,
                 m->r.est_pelvis_roll, m->r.est_pelvis_pitch, m->r.fall_tilt_limit);
        log(context, MODEL_WARNING, "logStatusWarning", msg);
    }
    const int ik_bits = 1 | 2 | 4;
    if ((m->i.diag_status & ik_bits) != (status_before & ik_bits)) {
        snprintf(msg, sizeof msg, "tick %d: IK status now 0x%x (1 right leg, 2 left leg "
                 "unreachable; 4 joint limit clamped)", m->i.diag_tick, m->i.diag_status & ik_bits);
        log(context, MODEL_OK, "logController", msg);
    }
}

static ModelStatus run_tick(Model *m, ModelLogger log, void *context)
{
    const ModelStatus st = check_parameters(m, log, context);
    if (st != MODEL_OK)
        return st;
    const int fallen_before = m->ctrl.fallen;
    const int status_before = m->i.diag_status;
    controller_tick(&m->ctrl, &m->r, &m->i, &m->b);
    report_events(fallen_before, status_before, m, log, context);
    return MODEL_OK;
}

ModelStatus model_initialize(Model *m, ModelLogger log, void *context)
{
    const int rejected = m->ctrl.input_rejected;   /* set during initialisation mode */
    controller_reset(&m->ctrl);
    m->ctrl.input_rejected = rejected;
    m->i.diag_status = 0;
    return run_tick(m, log, context);
}

ModelStatus model_tick(Model *m, ModelLogger log, void *context)
{
    return run_tick(m, log, context);
}
