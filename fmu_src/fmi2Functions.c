/* FMI 2.0 co-simulation interface of HRP4CStabilizer.
 *
 * Knows nothing of the robot: it moves values between the FMI calls and the Model (model.h)
 * through the generated variable tables (fmu_variables.h), keeps the state machine of FMI 2.0
 * section 4.2.4, counts controller ticks and stores FMU states.
 *
 * - Every function checks the state it is called in; misuse and bad arguments return fmi2Error
 *   with a message and leave the instance as it was (a rejected call is a no-op, so the
 *   instance stays usable). Only a failure of the model itself (a tick or the initialisation
 *   returning MODEL_ERROR) moves the instance to the state Error, from which fmi2Reset,
 *   fmi2SetFMUstate or fmi2FreeInstance lead out.
 * - Memory: one block per instance (the Instance below, FMU-state slots included) from the
 *   importer's allocateMemory in fmi2Instantiate, returned in fmi2FreeInstance. Nothing else is
 *   allocated. No mutable globals: any number of instances per process.
 * - Logging only through the importer's logger, formatted into the instance's fixed buffer.
 * - Time: tick k runs at t0 + k*dt; tick 0 in fmi2ExitInitializationMode; fmi2DoStep(t, h) runs
 *   the ticks with t0 + k*dt in (t, t+h], counted with integers.
 */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "model.h"

#ifndef FMU_STATE_POOL_SIZE
#define FMU_STATE_POOL_SIZE 16        /* FMU states per instance (fmi2GetFMUstate) */
#endif
#ifndef FMU_MAX_TICKS_PER_STEP
#define FMU_MAX_TICKS_PER_STEP 10000  /* controller ticks one fmi2DoStep may run */
#endif
#define LOG_BUFFER_SIZE 1024
#define NAME_SIZE 128
#define INSTANCE_MAGIC 0x48345354u    /* marks a live Instance */
#define TICK_EPS 1e-6                 /* a tick within 1e-6 dt of t+h belongs to the step */
#define TIME_TOL 1e-9                 /* |t - time| <= TIME_TOL * max(1, |t|) */

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

/* States of FMI 2.0 co-simulation (section 4.2.4). StepInProgress and StepCanceled are never
 * entered (fmi2DoStep is synchronous) and neither is Fatal, but calls are checked against them
 * like against every other state. */
enum {
    ST_INSTANTIATED = 1 << 0,
    ST_INITIALIZATION = 1 << 1,
    ST_STEP_COMPLETE = 1 << 2,
    ST_STEP_IN_PROGRESS = 1 << 3,
    ST_STEP_FAILED = 1 << 4,
    ST_STEP_CANCELED = 1 << 5,
    ST_TERMINATED = 1 << 6,
    ST_ERROR = 1 << 7,
    ST_FATAL = 1 << 8
};

/* Where each function may be called (FMI 2.0, table of section 4.2.4). */
#define MASK_ALIVE (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE | ST_STEP_FAILED | \
                    ST_STEP_CANCELED | ST_TERMINATED | ST_ERROR)
#define MASK_SET_DEBUG_LOGGING (MASK_ALIVE | ST_STEP_IN_PROGRESS)
#define MASK_SETUP_EXPERIMENT ST_INSTANTIATED
#define MASK_ENTER_INIT ST_INSTANTIATED
#define MASK_EXIT_INIT ST_INITIALIZATION
#define MASK_TERMINATE (ST_STEP_COMPLETE | ST_STEP_FAILED)
#define MASK_RESET MASK_ALIVE
#define MASK_GET (ST_INITIALIZATION | ST_STEP_COMPLETE | ST_STEP_FAILED | ST_STEP_CANCELED | \
                  ST_TERMINATED | ST_ERROR)
#define MASK_SET (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE)
#define MASK_FMU_STATE MASK_ALIVE
#define MASK_DIRECTIONAL_DERIVATIVE MASK_GET
#define MASK_SET_INPUT_DERIVATIVES (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE)
#define MASK_GET_OUTPUT_DERIVATIVES (ST_STEP_COMPLETE | ST_STEP_FAILED | ST_STEP_CANCELED | \
                                     ST_TERMINATED | ST_ERROR)
#define MASK_DO_STEP ST_STEP_COMPLETE
#define MASK_CANCEL_STEP ST_STEP_IN_PROGRESS
#define MASK_GET_STATUS (ST_STEP_COMPLETE | ST_STEP_IN_PROGRESS | ST_STEP_FAILED | ST_TERMINATED)

/* Everything that makes up "the FMU state" (fmi2GetFMUstate copies exactly this). The state
 * of the state machine is part of it: fmi2SetFMUstate returns to the state the FMU was in
 * (e.g. from Error or StepFailed back to StepComplete). `machine` comes first: it is the first
 * field of a serialized state's payload. */
typedef struct {
    int machine;                  /* ST_* */
    int calc_dirty;               /* a parameter changed since model_update_calculated */
    int stop_defined;
    int reserved;
    double t0;                    /* start time (fmi2SetupExperiment) */
    double time;                  /* the current communication point */
    double last_successful_time;  /* fmi2GetRealStatus(fmi2LastSuccessfulTime) */
    double stop_time;
    long long ticks;              /* index of the last tick run (0 after initialisation) */
    Model model;
} Snapshot;

typedef struct {
    int in_use;
    Snapshot snap;
} StateSlot;

typedef struct {
    unsigned int magic;
    Snapshot s;                   /* the live state */
    Model preview;                /* initialisation mode: the outputs of tick 0 on the current knowns */
    int preview_valid;
    fmi2CallbackFunctions cb;     /* a copy of the importer's callbacks */
    int category_on[FMU_N_LOG_CATEGORIES];
    char name[NAME_SIZE];
    char message[LOG_BUFFER_SIZE];
    char escaped[2 * LOG_BUFFER_SIZE];
    StateSlot slots[FMU_STATE_POOL_SIZE];
} Instance;

/* --- serialized FMU state --------------------------------------------------------------------
 * header (88 bytes) + the Snapshot's bytes. Native byte order and layout: a serialized state
 * reads back on the same platform and build of this FMU (the sizes, the byte-order mark and the
 * GUID are checked; the checksum catches corruption). */
#define SER_MAGIC "HRP4CFMS"
#define SER_VERSION 1u
#define SER_BYTE_ORDER 0x01020304u
#define SER_GUID_SIZE 48
#define SER_OFF_MAGIC 0
#define SER_OFF_VERSION 8
#define SER_OFF_ORDER 12
#define SER_OFF_TOTAL 16
#define SER_OFF_PAYLOAD 24
#define SER_OFF_CHECKSUM 32
#define SER_OFF_GUID 40
#define SER_HEADER_SIZE (SER_OFF_GUID + SER_GUID_SIZE)

typedef char guid_fits[(sizeof(FMU_GUID) <= SER_GUID_SIZE) ? 1 : -1];

/* --- logging ------------------------------------------------------------------------------- */

static const char *state_name(int machine)
{
    switch (machine) {
    case ST_INSTANTIATED: return "Instantiated";
    case ST_INITIALIZATION: return "InitializationMode";
    case ST_STEP_COMPLETE: return "StepComplete";
    case ST_STEP_IN_PROGRESS: return "StepInProgress";
    case ST_STEP_FAILED: return "StepFailed";
    case ST_STEP_CANCELED: return "StepCanceled";
    case ST_TERMINATED: return "Terminated";
    case ST_ERROR: return "Error";
    case ST_FATAL: return "Fatal";
    default: return "?";
    }
}

/* Copy text into out with every '%' doubled: the logger's message is a printf format. */
static void escape_percent(const char *text, char *out, size_t size)
{
    size_t n = 0;
    for (; *text && n + 2 < size; ++text) {
        if (*text == '%')
            out[n++] = '%';
        out[n++] = *text;
    }
    out[n] = '\0';
}

static void log_v(Instance *inst, fmi2Status status, FmuLogCategory category, const char *fmt,
                  va_list ap)
{
    if (!inst->cb.logger || !inst->category_on[category])
        return;
    vsnprintf(inst->message, sizeof inst->message, fmt, ap);
    escape_percent(inst->message, inst->escaped, sizeof inst->escaped);
    inst->cb.logger(inst->cb.componentEnvironment, inst->name, status,
                    fmu_log_categories[category], inst->escaped);
}

static void log_at(Instance *inst, fmi2Status status, FmuLogCategory category, const char *fmt,
                   ...) PRINTF_LIKE(4, 5);
static void log_at(Instance *inst, fmi2Status status, FmuLogCategory category, const char *fmt,
                   ...)
{
    va_list ap;
    va_start(ap, fmt);
    log_v(inst, status, category, fmt, ap);
    va_end(ap);
}

static fmi2Status error(Instance *inst, const char *fmt, ...) PRINTF_LIKE(2, 3);
static fmi2Status error(Instance *inst, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    log_v(inst, fmi2Error, FMU_LOG_STATUS_ERROR, fmt, ap);
    va_end(ap);
    return fmi2Error;
}

static fmi2Status discard(Instance *inst, const char *fmt, ...) PRINTF_LIKE(2, 3);
static fmi2Status discard(Instance *inst, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    log_v(inst, fmi2Discard, FMU_LOG_STATUS_DISCARD, fmt, ap);
    va_end(ap);
    return fmi2Discard;
}

#define LOG_CALL(inst, ...)                                                                    \
    do {                                                                                       \
        if ((inst)->category_on[FMU_LOG_CALLS])                                                \
            log_at((inst), fmi2OK, FMU_LOG_CALLS, __VA_ARGS__);                               \
    } while (0)

/* Before an instance exists (fmi2Instantiate): a stack buffer. */
static void log_without_instance(const fmi2CallbackFunctions *cb, const char *name,
                                 const char *fmt, ...) PRINTF_LIKE(3, 4);
static void log_without_instance(const fmi2CallbackFunctions *cb, const char *name,
                                 const char *fmt, ...)
{
    char message[LOG_BUFFER_SIZE], escaped[2 * LOG_BUFFER_SIZE];
    va_list ap;
    if (!cb || !cb->logger)
        return;
    va_start(ap, fmt);
    vsnprintf(message, sizeof message, fmt, ap);
    va_end(ap);
    escape_percent(message, escaped, sizeof escaped);
    cb->logger(cb->componentEnvironment, name ? name : "", fmi2Error,
               fmu_log_categories[FMU_LOG_STATUS_ERROR], escaped);
}

static int find_category(const char *name)
{
    int i;
    if (!name)
        return -1;
    for (i = 0; i < FMU_N_LOG_CATEGORIES; ++i)
        if (strcmp(name, fmu_log_categories[i]) == 0)
            return i;
    return -1;
}

static fmi2Status from_model_status(ModelStatus st)
{
    switch (st) {
    case MODEL_OK: return fmi2OK;
    case MODEL_WARNING: return fmi2Warning;
    case MODEL_DISCARD: return fmi2Discard;
    default: return fmi2Error;
    }
}

/* The model's messages: category by name (unknown names count as logController). */
static void model_logger(void *context, ModelStatus status, const char *category,
                         const char *message)
{
    Instance *inst = (Instance *)context;
    int c = find_category(category);
    log_at(inst, from_model_status(status), c < 0 ? FMU_LOG_CONTROLLER : (FmuLogCategory)c, "%s",
           message ? message : "");
}

/* --- instance checks ------------------------------------------------------------------------ */

/* The instance if c is one and the call is allowed in its state; else NULL (logged). */
static Instance *checked(fmi2Component c, int mask, const char *function)
{
    Instance *inst = (Instance *)c;
    if (!inst || inst->magic != INSTANCE_MAGIC)
        return NULL;
    if (!(inst->s.machine & mask)) {
        error(inst, "%s: not allowed in state %s (FMI 2.0 section 4.2.4)", function,
              state_name(inst->s.machine));
        return NULL;
    }
    return inst;
}

static fmi2Status null_argument(Instance *inst, const char *function, const char *argument)
{
    return error(inst, "%s: argument %s is NULL", function, argument);
}

static void start_values(Instance *inst)
{
    memset(&inst->s, 0, sizeof inst->s);
    model_set_start_values(&inst->s.model);
    inst->s.machine = ST_INSTANTIATED;
    inst->preview_valid = 0;
}

/* --- common functions ----------------------------------------------------------------------- */

const char *fmi2GetTypesPlatform(void)
{
    return fmi2TypesPlatform;
}

const char *fmi2GetVersion(void)
{
    return fmi2Version;
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    Instance *inst = checked(c, MASK_SET_DEBUG_LOGGING, "fmi2SetDebugLogging");
    size_t k;
    int on = loggingOn ? 1 : 0, i;
    if (!inst)
        return fmi2Error;
    if (nCategories > 0 && !categories)
        return null_argument(inst, "fmi2SetDebugLogging", "categories");
    for (k = 0; k < nCategories; ++k) {
        if (find_category(categories[k]) < 0) {
            return error(inst, "fmi2SetDebugLogging: unknown log category \"%s\" (the categories "
                         "are listed in modelDescription.xml <LogCategories>); nothing changed",
                         categories[k] ? categories[k] : "(NULL)");
        }
    }
    if (nCategories == 0) {
        for (i = 0; i < FMU_N_LOG_CATEGORIES; ++i)
            inst->category_on[i] = on;
    } else {
        for (k = 0; k < nCategories; ++k)
            inst->category_on[find_category(categories[k])] = on;
    }
    LOG_CALL(inst, "fmi2SetDebugLogging(loggingOn=%d, nCategories=%lu)", on,
             (unsigned long)nCategories);
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    char why[256];
    Instance *inst;
    int i;
    (void)fmuResourceLocation; /* the FMU has no resources */
    (void)visible;
    if (!functions)
        return NULL;
    if (!instanceName || !instanceName[0]) {
        log_without_instance(functions, instanceName, "fmi2Instantiate: instanceName is missing");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        log_without_instance(functions, instanceName, "fmi2Instantiate: %s supports "
                             "co-simulation only (fmuType = fmi2CoSimulation), not fmuType %d",
                             FMU_MODEL_IDENTIFIER, (int)fmuType);
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, FMU_GUID) != 0) {
        log_without_instance(functions, instanceName, "fmi2Instantiate: GUID %s does not match "
                             "this binary's %s (modelDescription.xml and binary of different "
                             "builds)", fmuGUID ? fmuGUID : "(NULL)", FMU_GUID);
        return NULL;
    }
    if (model_self_check(why, sizeof why) != 0) {
        log_without_instance(functions, instanceName, "fmi2Instantiate: self-check failed: %s",
                             why);
        return NULL;
    }
    if (functions->allocateMemory && functions->freeMemory)
        inst = (Instance *)functions->allocateMemory(1, sizeof(Instance));
    else
        inst = (Instance *)calloc(1, sizeof(Instance));
    if (!inst) {
        log_without_instance(functions, instanceName, "fmi2Instantiate: out of memory "
                             "(%lu bytes)", (unsigned long)sizeof(Instance));
        return NULL;
    }
    memset(inst, 0, sizeof *inst);
    inst->cb = *functions;
    strncpy(inst->name, instanceName, NAME_SIZE - 1);
    inst->name[NAME_SIZE - 1] = '\0';
    /* loggingOn: every category. Otherwise (until fmi2SetDebugLogging) the messages that
     * FMI 2.0 (2.1.3) expects the user to see whatever the debug mode: those of fmi2Warning,
     * fmi2Error and fmi2Fatal; fmi2Discard messages, call traces and the controller's
     * information are debug messages. */
    for (i = 0; i < FMU_N_LOG_CATEGORIES; ++i)
        inst->category_on[i] = loggingOn ? 1 : 0;
    inst->category_on[FMU_LOG_STATUS_WARNING] = 1;
    inst->category_on[FMU_LOG_STATUS_ERROR] = 1;
    inst->category_on[FMU_LOG_STATUS_FATAL] = 1;
    start_values(inst);
    inst->magic = INSTANCE_MAGIC;
    LOG_CALL(inst, "fmi2Instantiate(instanceName=\"%s\", GUID=%s): %lu bytes", inst->name,
             fmuGUID, (unsigned long)sizeof(Instance));
    return (fmi2Component)inst;
}

void fmi2FreeInstance(fmi2Component c)
{
    Instance *inst = (Instance *)c;
    fmi2CallbackFunctions cb;
    if (!inst || inst->magic != INSTANCE_MAGIC)
        return;
    LOG_CALL(inst, "fmi2FreeInstance()");
    cb = inst->cb;
    inst->magic = 0;
    if (cb.allocateMemory && cb.freeMemory)
        cb.freeMemory(inst);
    else
        free(inst);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined,
                               fmi2Real stopTime)
{
    Instance *inst = checked(c, MASK_SETUP_EXPERIMENT, "fmi2SetupExperiment");
    if (!inst)
        return fmi2Error;
    (void)toleranceDefined; /* a sampled controller: no tolerance to honour */
    (void)tolerance;
    LOG_CALL(inst, "fmi2SetupExperiment(startTime=%.17g, stopTimeDefined=%d, stopTime=%.17g)",
             startTime, stopTimeDefined ? 1 : 0, stopTime);
    if (!isfinite(startTime))
        return error(inst, "fmi2SetupExperiment: startTime %g is not finite", startTime);
    if (stopTimeDefined && !(isfinite(stopTime) && stopTime >= startTime))
        return error(inst, "fmi2SetupExperiment: stopTime %.17g must be finite and >= startTime "
                     "%.17g", stopTime, startTime);
    inst->s.t0 = startTime;
    inst->s.time = startTime;
    inst->s.last_successful_time = startTime;
    inst->s.stop_defined = stopTimeDefined ? 1 : 0;
    inst->s.stop_time = stopTimeDefined ? stopTime : 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    Instance *inst = checked(c, MASK_ENTER_INIT, "fmi2EnterInitializationMode");
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2EnterInitializationMode()");
    inst->s.machine = ST_INITIALIZATION;
    inst->preview_valid = 0;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    Instance *inst = checked(c, MASK_EXIT_INIT, "fmi2ExitInitializationMode");
    ModelStatus st;
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2ExitInitializationMode(): tick 0 at t = %.17g", inst->s.t0);
    if (inst->s.calc_dirty) {
        model_update_calculated(&inst->s.model);
        inst->s.calc_dirty = 0;
    }
    st = model_initialize(&inst->s.model, model_logger, inst);
    model_end_step(&inst->s.model);
    inst->preview_valid = 0;
    inst->s.ticks = 0;
    inst->s.time = inst->s.t0;
    inst->s.last_successful_time = inst->s.t0;
    if (st == MODEL_OK || st == MODEL_WARNING) {
        inst->s.machine = ST_STEP_COMPLETE;
        return from_model_status(st);
    }
    inst->s.machine = ST_ERROR;
    return error(inst, "fmi2ExitInitializationMode: the controller's initialisation (tick 0) "
                 "failed; fmi2Reset to start over");
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    Instance *inst = checked(c, MASK_TERMINATE, "fmi2Terminate");
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2Terminate() at t = %.17g", inst->s.time);
    inst->s.machine = ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    Instance *inst = checked(c, MASK_RESET, "fmi2Reset");
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2Reset()");
    start_values(inst); /* FMU states and logging settings are kept */
    return fmi2OK;
}

/* --- getting and setting variables ---------------------------------------------------------- */

/* The model whose values fmi2GetXXX returns. In initialisation mode the outputs are those
 * tick 0 computes from the current knowns (FMI 2.0: initial unknowns can be inquired in
 * initialisation mode), evaluated on a copy; elsewhere the live model, with the calculated
 * parameters brought up to date. */
static const Model *values_for_get(Instance *inst, fmi2Status *status)
{
    *status = fmi2OK;
    if (inst->s.machine == ST_INITIALIZATION) {
        if (!inst->preview_valid) {
            ModelStatus st;
            memcpy(&inst->preview, &inst->s.model, sizeof inst->preview);
            model_update_calculated(&inst->preview);
            st = model_initialize(&inst->preview, model_logger, inst);
            if (st != MODEL_OK && st != MODEL_WARNING) {
                *status = error(inst, "fmi2GetXXX: the outputs of tick 0 cannot be computed from "
                                "the current inputs and parameters");
                return NULL;
            }
            inst->preview_valid = 1;
        }
        return &inst->preview;
    }
    if (inst->s.calc_dirty) {
        model_update_calculated(&inst->s.model);
        inst->s.calc_dirty = 0;
    }
    return &inst->s.model;
}

/* 0 if a variable may be set in the current state, else the reason (FMI 2.0, 4.2.4 table,
 * footnotes of fmi2SetXXX). */
static const char *why_not_settable(const Instance *inst, FmuCausality causality,
                                    FmuVariability variability)
{
    switch (causality) {
    case FMU_CAUSALITY_OUTPUT:
        return "it is an output (computed by the FMU)";
    case FMU_CAUSALITY_CALCULATED_PARAMETER:
        return "it is a calculated parameter (computed from the parameters)";
    case FMU_CAUSALITY_PARAMETER:
        if (variability == FMU_VARIABILITY_FIXED &&
            !(inst->s.machine & (ST_INSTANTIATED | ST_INITIALIZATION)))
            return "it is a fixed parameter: it can only be set before "
                   "fmi2ExitInitializationMode";
        return NULL;
    case FMU_CAUSALITY_INPUT:
        return NULL;
    default:
        return "its causality is unknown";
    }
}

static void values_changed(Instance *inst, int parameters_changed)
{
    inst->preview_valid = 0;
    if (parameters_changed)
        inst->s.calc_dirty = 1;
}

static fmi2Status check_vector_args(Instance *inst, const char *function, size_t nvr,
                                    const void *vr, const void *value)
{
    if (nvr > 0 && !vr)
        return null_argument(inst, function, "vr[]");
    if (nvr > 0 && !value)
        return null_argument(inst, function, "value[]");
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[])
{
    Instance *inst = checked(c, MASK_GET, "fmi2GetReal");
    const Model *m;
    fmi2Status st;
    size_t k;
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2GetReal(nvr=%lu)", (unsigned long)nvr);
    if (check_vector_args(inst, "fmi2GetReal", nvr, vr, value) != fmi2OK)
        return fmi2Error;
    if (nvr == 0)
        return fmi2OK;
    m = values_for_get(inst, &st);
    if (!m)
        return st;
    for (k = 0; k < nvr; ++k) {
        const FmuRealVariable *v = fmu_find_real(vr[k]);
        if (!v)
            return error(inst, "fmi2GetReal: unknown value reference %u (no Real variable has it)",
                         vr[k]);
        value[k] = *(const double *)(const void *)((const char *)&m->r + v->offset);
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    Instance *inst = checked(c, MASK_GET, "fmi2GetInteger");
    const Model *m;
    fmi2Status st;
    size_t k;
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2GetInteger(nvr=%lu)", (unsigned long)nvr);
    if (check_vector_args(inst, "fmi2GetInteger", nvr, vr, value) != fmi2OK)
        return fmi2Error;
    if (nvr == 0)
        return fmi2OK;
    m = values_for_get(inst, &st);
    if (!m)
        return st;
    for (k = 0; k < nvr; ++k) {
        const FmuIntegerVariable *v = fmu_find_integer(vr[k]);
        if (!v)
            return error(inst, "fmi2GetInteger: unknown value reference %u (no Integer variable "
                         "has it)", vr[k]);
        value[k] = *(const int *)(const void *)((const char *)&m->i + v->offset);
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    Instance *inst = checked(c, MASK_GET, "fmi2GetBoolean");
    const Model *m;
    fmi2Status st;
    size_t k;
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2GetBoolean(nvr=%lu)", (unsigned long)nvr);
    if (check_vector_args(inst, "fmi2GetBoolean", nvr, vr, value) != fmi2OK)
        return fmi2Error;
    if (nvr == 0)
        return fmi2OK;
    m = values_for_get(inst, &st);
    if (!m)
        return st;
    for (k = 0; k < nvr; ++k) {
        const FmuBooleanVariable *v = fmu_find_boolean(vr[k]);
        if (!v)
            return error(inst, "fmi2GetBoolean: unknown value reference %u (no Boolean variable "
                         "has it)", vr[k]);
        value[k] = *(const int *)(const void *)((const char *)&m->b + v->offset) ? fmi2True
                                                                                 : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    Instance *inst = checked(c, MASK_GET, "fmi2GetString");
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2GetString(nvr=%lu)", (unsigned long)nvr);
    if (check_vector_args(inst, "fmi2GetString", nvr, vr, value) != fmi2OK)
        return fmi2Error;
    if (nvr == 0)
        return fmi2OK;
    return error(inst, "fmi2GetString: unknown value reference %u (the FMU has no String "
                 "variables)", vr[0]);
}

/* Setting: all values are checked first; an error rejects the whole call (nothing changes).
 * A non-finite input value is rejected alone: the last good value is held, the others are
 * taken, the call returns fmi2Discard. */
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    Instance *inst = checked(c, MASK_SET, "fmi2SetReal");
    fmi2Status result = fmi2OK;
    int params = 0;
    size_t k;
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2SetReal(nvr=%lu)", (unsigned long)nvr);
    if (check_vector_args(inst, "fmi2SetReal", nvr, vr, value) != fmi2OK)
        return fmi2Error;
    for (k = 0; k < nvr; ++k) {
        const FmuRealVariable *v = fmu_find_real(vr[k]);
        const char *why;
        const double x = value[k];
        if (!v)
            return error(inst, "fmi2SetReal: unknown value reference %u (no Real variable has "
                         "it); nothing set", vr[k]);
        why = why_not_settable(inst, v->causality, v->variability);
        if (why)
            return error(inst, "fmi2SetReal: %s (vr %u) cannot be set in state %s: %s; "
                         "nothing set", v->name, v->vr, state_name(inst->s.machine), why);
        if (v->causality != FMU_CAUSALITY_PARAMETER)
            continue;
        if (!isfinite(x))
            return error(inst, "fmi2SetReal: parameter %s = %g is not finite: rejected, %s "
                         "keeps %.17g; nothing set", v->name, x, v->name,
                         *fmu_real_ptr(&inst->s.model.r, v));
        if (v->has_min && x < v->min)
            return error(inst, "fmi2SetReal: parameter %s = %.17g is below its minimum %.17g: "
                         "rejected, %s keeps %.17g; nothing set", v->name, x, v->min, v->name,
                         *fmu_real_ptr(&inst->s.model.r, v));
        if (v->has_max && x > v->max)
            return error(inst, "fmi2SetReal: parameter %s = %.17g is above its maximum %.17g: "
                         "rejected, %s keeps %.17g; nothing set", v->name, x, v->max, v->name,
                         *fmu_real_ptr(&inst->s.model.r, v));
    }
    for (k = 0; k < nvr; ++k) {
        const FmuRealVariable *v = fmu_find_real(vr[k]);
        double *p = fmu_real_ptr(&inst->s.model.r, v);
        const double x = value[k];
        if (v->causality == FMU_CAUSALITY_INPUT &&
            (!isfinite(x) || (v->has_min && x < v->min) || (v->has_max && x > v->max))) {
            result = discard(inst, "fmi2SetReal: input %s (vr %u) = %g rejected (%s): the last "
                             "good value %.17g is held", v->name, v->vr, x,
                             isfinite(x) ? "outside its min/max" : "not finite", *p);
            model_note_rejected_input(&inst->s.model);
            continue;
        }
        *p = x;
        if (v->causality == FMU_CAUSALITY_PARAMETER)
            params = 1;
    }
    if (nvr > 0)
        values_changed(inst, params);
    return result;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    Instance *inst = checked(c, MASK_SET, "fmi2SetInteger");
    fmi2Status result = fmi2OK;
    int params = 0;
    size_t k;
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2SetInteger(nvr=%lu)", (unsigned long)nvr);
    if (check_vector_args(inst, "fmi2SetInteger", nvr, vr, value) != fmi2OK)
        return fmi2Error;
    for (k = 0; k < nvr; ++k) {
        const FmuIntegerVariable *v = fmu_find_integer(vr[k]);
        const char *why;
        const int x = value[k];
        if (!v)
            return error(inst, "fmi2SetInteger: unknown value reference %u (no Integer variable "
                         "has it); nothing set", vr[k]);
        why = why_not_settable(inst, v->causality, v->variability);
        if (why)
            return error(inst, "fmi2SetInteger: %s (vr %u) cannot be set in state %s: %s; "
                         "nothing set", v->name, v->vr, state_name(inst->s.machine), why);
        if (v->causality != FMU_CAUSALITY_PARAMETER)
            continue;
        if (v->has_min && x < v->min)
            return error(inst, "fmi2SetInteger: parameter %s = %d is below its minimum %d: "
                         "rejected, %s keeps %d; nothing set", v->name, x, v->min, v->name,
                         *fmu_integer_ptr(&inst->s.model.i, v));
        if (v->has_max && x > v->max)
            return error(inst, "fmi2SetInteger: parameter %s = %d is above its maximum %d: "
                         "rejected, %s keeps %d; nothing set", v->name, x, v->max, v->name,
                         *fmu_integer_ptr(&inst->s.model.i, v));
    }
    for (k = 0; k < nvr; ++k) {
        const FmuIntegerVariable *v = fmu_find_integer(vr[k]);
        int *p = fmu_integer_ptr(&inst->s.model.i, v);
        const int x = value[k];
        if (v->causality == FMU_CAUSALITY_INPUT &&
            ((v->has_min && x < v->min) || (v->has_max && x > v->max))) {
            result = discard(inst, "fmi2SetInteger: input %s (vr %u) = %d rejected (outside its "
                             "min/max): the last good value %d is held", v->name, v->vr, x, *p);
            model_note_rejected_input(&inst->s.model);
            continue;
        }
        *p = x;
        if (v->causality == FMU_CAUSALITY_PARAMETER)
            params = 1;
    }
    if (nvr > 0)
        values_changed(inst, params);
    return result;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    Instance *inst = checked(c, MASK_SET, "fmi2SetBoolean");
    int params = 0;
    size_t k;
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2SetBoolean(nvr=%lu)", (unsigned long)nvr);
    if (check_vector_args(inst, "fmi2SetBoolean", nvr, vr, value) != fmi2OK)
        return fmi2Error;
    for (k = 0; k < nvr; ++k) {
        const FmuBooleanVariable *v = fmu_find_boolean(vr[k]);
        const char *why;
        if (!v)
            return error(inst, "fmi2SetBoolean: unknown value reference %u (no Boolean variable "
                         "has it); nothing set", vr[k]);
        why = why_not_settable(inst, v->causality, v->variability);
        if (why)
            return error(inst, "fmi2SetBoolean: %s (vr %u) cannot be set in state %s: %s; "
                         "nothing set", v->name, v->vr, state_name(inst->s.machine), why);
    }
    for (k = 0; k < nvr; ++k) {
        const FmuBooleanVariable *v = fmu_find_boolean(vr[k]);
        *fmu_boolean_ptr(&inst->s.model.b, v) = value[k] ? 1 : 0;
        if (v->causality == FMU_CAUSALITY_PARAMETER)
            params = 1;
    }
    if (nvr > 0)
        values_changed(inst, params);
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    Instance *inst = checked(c, MASK_SET, "fmi2SetString");
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2SetString(nvr=%lu)", (unsigned long)nvr);
    if (check_vector_args(inst, "fmi2SetString", nvr, vr, value) != fmi2OK)
        return fmi2Error;
    if (nvr == 0)
        return fmi2OK;
    return error(inst, "fmi2SetString: unknown value reference %u (the FMU has no String "
                 "variables); nothing set", vr[0]);
}

/* --- FMU state ------------------------------------------------------------------------------ */

/* The slot behind an fmi2FMUstate of this instance, NULL if it is not one (never dereferences a
 * foreign pointer: it is compared with the addresses of the own slots). */
static StateSlot *own_slot(Instance *inst, fmi2FMUstate state)
{
    int i;
    for (i = 0; i < FMU_STATE_POOL_SIZE; ++i)
        if ((void *)&inst->slots[i] == (void *)state)
            return &inst->slots[i];
    return NULL;
}

static StateSlot *free_slot(Instance *inst)
{
    int i;
    for (i = 0; i < FMU_STATE_POOL_SIZE; ++i)
        if (!inst->slots[i].in_use)
            return &inst->slots[i];
    return NULL;
}

static StateSlot *slot_in_use(Instance *inst, fmi2FMUstate state, const char *function)
{
    StateSlot *slot;
    if (!state) {
        null_argument(inst, function, "FMUstate");
        return NULL;
    }
    slot = own_slot(inst, state);
    if (!slot) {
        error(inst, "%s: the FMUstate was not made by this instance (FMU states do not move "
              "between instances: serialize and de-serialize them)", function);
        return NULL;
    }
    if (!slot->in_use) {
        error(inst, "%s: the FMUstate was freed", function);
        return NULL;
    }
    return slot;
}

/* The slot to write an FMU state into: *state itself if it is one of ours in use (FMI 2.0:
 * "*FMUstate points to a previously returned FMUstate"), a free one if *state is NULL. */
static StateSlot *slot_for_write(Instance *inst, fmi2FMUstate *state, const char *function)
{
    StateSlot *slot;
    if (*state) {
        return slot_in_use(inst, *state, function);
    }
    slot = free_slot(inst);
    if (!slot)
        error(inst, "%s: all %d FMU-state slots of this instance are in use: free one with "
              "fmi2FreeFMUstate", function, FMU_STATE_POOL_SIZE);
    return slot;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    Instance *inst = checked(c, MASK_FMU_STATE, "fmi2GetFMUstate");
    StateSlot *slot;
    if (!inst)
        return fmi2Error;
    if (!FMUstate)
        return null_argument(inst, "fmi2GetFMUstate", "FMUstate");
    slot = slot_for_write(inst, FMUstate, "fmi2GetFMUstate");
    if (!slot)
        return fmi2Error;
    slot->snap = inst->s;
    slot->in_use = 1;
    *FMUstate = (fmi2FMUstate)slot;
    LOG_CALL(inst, "fmi2GetFMUstate(): slot %d at t = %.17g", (int)(slot - inst->slots),
             inst->s.time);
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    Instance *inst = checked(c, MASK_FMU_STATE, "fmi2SetFMUstate");
    StateSlot *slot;
    if (!inst)
        return fmi2Error;
    slot = slot_in_use(inst, FMUstate, "fmi2SetFMUstate");
    if (!slot)
        return fmi2Error;
    inst->s = slot->snap;
    inst->preview_valid = 0;
    LOG_CALL(inst, "fmi2SetFMUstate(): slot %d, back to t = %.17g in state %s",
             (int)(slot - inst->slots), inst->s.time, state_name(inst->s.machine));
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    Instance *inst = checked(c, MASK_FMU_STATE, "fmi2FreeFMUstate");
    StateSlot *slot;
    if (!inst)
        return fmi2Error;
    if (!FMUstate)
        return null_argument(inst, "fmi2FreeFMUstate", "FMUstate");
    if (!*FMUstate)
        return fmi2OK; /* FMI 2.0: a NULL FMU state is ignored */
    slot = slot_in_use(inst, *FMUstate, "fmi2FreeFMUstate");
    if (!slot)
        return fmi2Error;
    slot->in_use = 0;
    *FMUstate = NULL;
    LOG_CALL(inst, "fmi2FreeFMUstate(): slot %d", (int)(slot - inst->slots));
    return fmi2OK;
}

static uint64_t fnv1a(const unsigned char *p, size_t n)
{
    uint64_t h = 1469598103934665603ull;
    size_t k;
    for (k = 0; k < n; ++k) {
        h ^= p[k];
        h *= 1099511628211ull;
    }
    return h;
}

static size_t serialized_size(void)
{
    return SER_HEADER_SIZE + sizeof(Snapshot);
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    Instance *inst = checked(c, MASK_FMU_STATE, "fmi2SerializedFMUstateSize");
    if (!inst)
        return fmi2Error;
    if (!size)
        return null_argument(inst, "fmi2SerializedFMUstateSize", "size");
    if (!slot_in_use(inst, FMUstate, "fmi2SerializedFMUstateSize"))
        return fmi2Error;
    *size = serialized_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate,
                                 fmi2Byte serializedState[], size_t size)
{
    Instance *inst = checked(c, MASK_FMU_STATE, "fmi2SerializeFMUstate");
    StateSlot *slot;
    unsigned char *out = (unsigned char *)serializedState;
    char guid[SER_GUID_SIZE];
    uint32_t u32;
    uint64_t u64;
    if (!inst)
        return fmi2Error;
    if (!serializedState)
        return null_argument(inst, "fmi2SerializeFMUstate", "serializedState");
    slot = slot_in_use(inst, FMUstate, "fmi2SerializeFMUstate");
    if (!slot)
        return fmi2Error;
    if (size < serialized_size())
        return error(inst, "fmi2SerializeFMUstate: the buffer has %lu bytes, the state needs %lu "
                     "(fmi2SerializedFMUstateSize)", (unsigned long)size,
                     (unsigned long)serialized_size());
    memset(out, 0, SER_HEADER_SIZE);
    memcpy(out + SER_OFF_MAGIC, SER_MAGIC, 8);
    u32 = SER_VERSION;
    memcpy(out + SER_OFF_VERSION, &u32, 4);
    u32 = SER_BYTE_ORDER;
    memcpy(out + SER_OFF_ORDER, &u32, 4);
    u64 = (uint64_t)serialized_size();
    memcpy(out + SER_OFF_TOTAL, &u64, 8);
    u64 = (uint64_t)sizeof(Snapshot);
    memcpy(out + SER_OFF_PAYLOAD, &u64, 8);
    memset(guid, 0, sizeof guid);
    memcpy(guid, FMU_GUID, sizeof(FMU_GUID));
    memcpy(out + SER_OFF_GUID, guid, SER_GUID_SIZE);
    memcpy(out + SER_HEADER_SIZE, &slot->snap, sizeof(Snapshot));
    u64 = fnv1a(out + SER_HEADER_SIZE, sizeof(Snapshot));
    memcpy(out + SER_OFF_CHECKSUM, &u64, 8);
    LOG_CALL(inst, "fmi2SerializeFMUstate(): slot %d, %lu bytes", (int)(slot - inst->slots),
             (unsigned long)serialized_size());
    return fmi2OK;
}

static int valid_machine_state(int machine)
{
    return machine == ST_INSTANTIATED || machine == ST_INITIALIZATION ||
           machine == ST_STEP_COMPLETE || machine == ST_STEP_FAILED ||
           machine == ST_TERMINATED || machine == ST_ERROR;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate)
{
    const char *const fn = "fmi2DeSerializeFMUstate";
    Instance *inst = checked(c, MASK_FMU_STATE, "fmi2DeSerializeFMUstate");
    const unsigned char *in = (const unsigned char *)serializedState;
    const unsigned char *payload;
    char guid[SER_GUID_SIZE];
    uint32_t version, order;
    uint64_t total, payload_size, checksum;
    int machine;
    double times[4];
    long long ticks;
    StateSlot *slot;
    if (!inst)
        return fmi2Error;
    if (!serializedState)
        return null_argument(inst, fn, "serializedState");
    if (!FMUstate)
        return null_argument(inst, fn, "FMUstate");
    if (size < SER_HEADER_SIZE || memcmp(in + SER_OFF_MAGIC, SER_MAGIC, 8) != 0)
        return error(inst, "%s: not a serialized state of %s (no header)", fn,
                     FMU_MODEL_IDENTIFIER);
    memcpy(&version, in + SER_OFF_VERSION, 4);
    memcpy(&order, in + SER_OFF_ORDER, 4);
    memcpy(&total, in + SER_OFF_TOTAL, 8);
    memcpy(&payload_size, in + SER_OFF_PAYLOAD, 8);
    memcpy(&checksum, in + SER_OFF_CHECKSUM, 8);
    memset(guid, 0, sizeof guid);
    memcpy(guid, FMU_GUID, sizeof(FMU_GUID));
    if (order != SER_BYTE_ORDER)
        return error(inst, "%s: the state was serialized on a platform of another byte order", fn);
    if (version != SER_VERSION)
        return error(inst, "%s: serialization format %u, this FMU reads %u", fn,
                     (unsigned)version, SER_VERSION);
    if (memcmp(in + SER_OFF_GUID, guid, SER_GUID_SIZE) != 0)
        return error(inst, "%s: the state was serialized by an FMU with another GUID", fn);
    if (payload_size != (uint64_t)sizeof(Snapshot) || total != (uint64_t)serialized_size())
        return error(inst, "%s: the state has %lu bytes of data, this build of the FMU %lu "
                     "(another platform or build)", fn, (unsigned long)payload_size,
                     (unsigned long)sizeof(Snapshot));
    if ((uint64_t)size != total)
        return error(inst, "%s: %lu bytes given, the serialized state has %lu", fn,
                     (unsigned long)size, (unsigned long)total);
    payload = in + SER_HEADER_SIZE;
    if (fnv1a(payload, sizeof(Snapshot)) != checksum)
        return error(inst, "%s: checksum mismatch: the serialized state is corrupt", fn);
    memcpy(&machine, payload + offsetof(Snapshot, machine), sizeof machine);
    memcpy(&times[0], payload + offsetof(Snapshot, t0), sizeof(double));
    memcpy(&times[1], payload + offsetof(Snapshot, time), sizeof(double));
    memcpy(&times[2], payload + offsetof(Snapshot, last_successful_time), sizeof(double));
    memcpy(&times[3], payload + offsetof(Snapshot, stop_time), sizeof(double));
    memcpy(&ticks, payload + offsetof(Snapshot, ticks), sizeof ticks);
    if (!valid_machine_state(machine) || !isfinite(times[0]) || !isfinite(times[1]) ||
        !isfinite(times[2]) || !isfinite(times[3]) || ticks < 0)
        return error(inst, "%s: the serialized state is inconsistent", fn);
    slot = slot_for_write(inst, FMUstate, fn);
    if (!slot)
        return fmi2Error;
    memcpy(&slot->snap, payload, sizeof(Snapshot));
    slot->in_use = 1;
    *FMUstate = (fmi2FMUstate)slot;
    LOG_CALL(inst, "fmi2DeSerializeFMUstate(): slot %d", (int)(slot - inst->slots));
    return fmi2OK;
}

/* --- not provided ----------------------------------------------------------------------------- */

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    Instance *inst = checked(c, MASK_DIRECTIONAL_DERIVATIVE, "fmi2GetDirectionalDerivative");
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    if (!inst)
        return fmi2Error;
    return error(inst, "fmi2GetDirectionalDerivative: not provided "
                 "(providesDirectionalDerivative=\"false\")");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    Instance *inst = checked(c, MASK_SET_INPUT_DERIVATIVES, "fmi2SetRealInputDerivatives");
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    if (!inst)
        return fmi2Error;
    return error(inst, "fmi2SetRealInputDerivatives: the FMU holds its inputs over a step and "
                 "cannot interpolate them (canInterpolateInputs=\"false\")");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    Instance *inst = checked(c, MASK_GET_OUTPUT_DERIVATIVES, "fmi2GetRealOutputDerivatives");
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    if (!inst)
        return fmi2Error;
    return error(inst, "fmi2GetRealOutputDerivatives: not provided "
                 "(maxOutputDerivativeOrder=\"0\")");
}

/* --- co-simulation ----------------------------------------------------------------------------- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    Instance *inst = checked(c, MASK_DO_STEP, "fmi2DoStep");
    const double t = currentCommunicationPoint, h = communicationStepSize;
    double dt, end, target_f;
    long long target, n, k;
    fmi2Status result = fmi2OK;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!inst)
        return fmi2Error;
    LOG_CALL(inst, "fmi2DoStep(t=%.17g, h=%.17g)", t, h);
    if (!isfinite(t) || !isfinite(h))
        return error(inst, "fmi2DoStep: currentCommunicationPoint %g and communicationStepSize "
                     "%g must be finite", t, h);
    if (h < 0.0)
        return error(inst, "fmi2DoStep: communicationStepSize %g is negative", h);
    if (fabs(t - inst->s.time) > TIME_TOL * fmax(1.0, fabs(t)))
        return error(inst, "fmi2DoStep: currentCommunicationPoint %.17g is not the FMU's time "
                     "%.17g (the end of the previous step)", t, inst->s.time);
    dt = model_period(&inst->s.model);
    if (!(isfinite(dt) && dt > 0.0))
        return error(inst, "fmi2DoStep: the controller period dt = %g is not positive", dt);
    end = t + h;
    target_f = floor((end - inst->s.t0) / dt + TICK_EPS);
    if (!(target_f < (double)inst->s.ticks + (double)FMU_MAX_TICKS_PER_STEP + 1.0)) {
        return error(inst, "fmi2DoStep: a step of %g s would run %.0f controller ticks of %g s; "
                     "one fmi2DoStep runs at most %d: use a smaller communicationStepSize", h,
                     target_f - (double)inst->s.ticks, dt, FMU_MAX_TICKS_PER_STEP);
    }
    target = (long long)target_f;
    n = target - inst->s.ticks;
    if (inst->s.calc_dirty) {
        model_update_calculated(&inst->s.model);
        inst->s.calc_dirty = 0;
    }
    for (k = 0; k < n; ++k) {
        const ModelStatus st = model_tick(&inst->s.model, model_logger, inst);
        inst->s.ticks += 1;
        if (st == MODEL_OK)
            continue;
        if (st == MODEL_WARNING) {
            result = fmi2Warning;
            continue;
        }
        /* The step ends at this tick. */
        model_end_step(&inst->s.model);
        inst->s.time = inst->s.t0 + (double)inst->s.ticks * dt;
        inst->s.last_successful_time = inst->s.time;
        if (st == MODEL_DISCARD) {
            inst->s.machine = ST_STEP_FAILED;
            return discard(inst, "fmi2DoStep: the controller stopped the step at tick %lld "
                           "(t = %.17g)", inst->s.ticks, inst->s.time);
        }
        inst->s.machine = ST_ERROR;
        return error(inst, "fmi2DoStep: the controller failed at tick %lld (t = %.17g)",
                     inst->s.ticks, inst->s.time);
    }
    model_end_step(&inst->s.model);
    inst->s.time = end;
    inst->s.last_successful_time = end;
    return result;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    Instance *inst = checked(c, MASK_CANCEL_STEP, "fmi2CancelStep");
    if (!inst)
        return fmi2Error;
    return error(inst, "fmi2CancelStep: no step in progress"); /* unreachable: no async steps */
}

static fmi2Status no_status(Instance *inst, const char *function, fmi2StatusKind s)
{
    switch (s) {
    case fmi2DoStepStatus:
    case fmi2PendingStatus:
        return discard(inst, "%s: status kind %d is only available after fmi2DoStep returned "
                       "fmi2Pending, which this FMU never does", function, (int)s);
    case fmi2LastSuccessfulTime:
    case fmi2Terminated:
        return discard(inst, "%s: status kind %d is not of this type", function, (int)s);
    default:
        return error(inst, "%s: unknown status kind %d", function, (int)s);
    }
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    Instance *inst = checked(c, MASK_GET_STATUS, "fmi2GetStatus");
    if (!inst)
        return fmi2Error;
    if (!value)
        return null_argument(inst, "fmi2GetStatus", "value");
    return no_status(inst, "fmi2GetStatus", s);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    Instance *inst = checked(c, MASK_GET_STATUS, "fmi2GetRealStatus");
    if (!inst)
        return fmi2Error;
    if (!value)
        return null_argument(inst, "fmi2GetRealStatus", "value");
    if (s == fmi2LastSuccessfulTime) {
        *value = inst->s.last_successful_time;
        return fmi2OK;
    }
    return no_status(inst, "fmi2GetRealStatus", s);
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    Instance *inst = checked(c, MASK_GET_STATUS, "fmi2GetIntegerStatus");
    if (!inst)
        return fmi2Error;
    if (!value)
        return null_argument(inst, "fmi2GetIntegerStatus", "value");
    return no_status(inst, "fmi2GetIntegerStatus", s);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    Instance *inst = checked(c, MASK_GET_STATUS, "fmi2GetBooleanStatus");
    if (!inst)
        return fmi2Error;
    if (!value)
        return null_argument(inst, "fmi2GetBooleanStatus", "value");
    if (s == fmi2Terminated) {
        *value = fmi2False; /* the FMU never asks the master to end the simulation */
        return fmi2OK;
    }
    return no_status(inst, "fmi2GetBooleanStatus", s);
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    Instance *inst = checked(c, MASK_GET_STATUS, "fmi2GetStringStatus");
    if (!inst)
        return fmi2Error;
    if (!value)
        return null_argument(inst, "fmi2GetStringStatus", "value");
    return no_status(inst, "fmi2GetStringStatus", s);
}

/* --- model exchange: not supported (the XML declares co-simulation only) ------------------- */

static fmi2Status no_model_exchange(fmi2Component c, const char *function)
{
    Instance *inst = (Instance *)c;
    if (!inst || inst->magic != INSTANCE_MAGIC)
        return fmi2Error;
    return error(inst, "%s: %s is a co-simulation FMU; model exchange is not supported",
                 function, FMU_MODEL_IDENTIFIER);
}

fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    return no_model_exchange(c, "fmi2EnterEventMode");
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *fmi2eventInfo)
{
    (void)fmi2eventInfo;
    return no_model_exchange(c, "fmi2NewDiscreteStates");
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    return no_model_exchange(c, "fmi2EnterContinuousTimeMode");
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    (void)enterEventMode;
    (void)terminateSimulation;
    return no_model_exchange(c, "fmi2CompletedIntegratorStep");
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    (void)time;
    return no_model_exchange(c, "fmi2SetTime");
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    (void)x;
    (void)nx;
    return no_model_exchange(c, "fmi2SetContinuousStates");
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    (void)derivatives;
    (void)nx;
    return no_model_exchange(c, "fmi2GetDerivatives");
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    (void)eventIndicators;
    (void)ni;
    return no_model_exchange(c, "fmi2GetEventIndicators");
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    (void)x;
    (void)nx;
    return no_model_exchange(c, "fmi2GetContinuousStates");
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    (void)x_nominal;
    (void)nx;
    return no_model_exchange(c, "fmi2GetNominalsOfContinuousStates");
}
