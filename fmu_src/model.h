/* The model behind the FMI glue: the FMU's variables (generated from
 * modelDescription/variables.csv) and the controller state, as one plain-data struct that
 * memcpy copies, saves and restores. Knows nothing of FMI; fmi2Functions.c knows nothing of
 * the robot. */
#ifndef MODEL_H
#define MODEL_H

#include "fmu_variables.h"
#include "controller.h"

typedef enum { MODEL_OK = 0, MODEL_WARNING = 1, MODEL_DISCARD = 2, MODEL_ERROR = 3 } ModelStatus;

/* Messages of the model to whoever hosts it (the glue forwards them to the FMI logger). */
typedef void (*ModelLogger)(void *context, ModelStatus status, const char *category,
                            const char *message);

typedef struct {
    RealVariables r;
    IntegerVariables i;
    BooleanVariables b;
    ControllerState ctrl;
} Model;

/* Start values of every variable; the controller state reset. */
void model_set_start_values(Model *m);
/* 0 when the model can run in this build (generated work arrays fit); else writes why. */
int model_self_check(char *why, unsigned long why_size);
/* Calculated parameters (the LIPM gains) from the current parameters. */
void model_update_calculated(Model *m);
/* Tick 0, at the end of initialisation. */
ModelStatus model_initialize(Model *m, ModelLogger log, void *context);
/* One controller period. */
ModelStatus model_tick(Model *m, ModelLogger log, void *context);
/* The controller period dt (s). */
double model_period(const Model *m);
/* The host rejected a non-finite input value and kept the last good one: every tick of the
 * coming communication step reports it (diag.status bit 32). */
void model_note_rejected_input(Model *m);
/* The host finished a communication step (or the initialisation): clears what
 * model_note_rejected_input noted. */
void model_end_step(Model *m);

#endif
