/* fmu_replay: the FMU's compute cost as an FMI master sees it (make bench, group 1 and 2).
 *
 *     fmu_replay HRP4CStabilizer.so inputs.bin [--ticks N] [--cpu C] [--timings FILE]
 *                [--outputs FILE] [--no-lock]
 *
 * Loads the FMU binary with dlopen, instantiates it, and replays the recorded inputs of a
 * closed-loop walk (bench_inputs.h) exactly as pybullet_host/master.py drives it: per tick
 * fmi2SetReal (all Real inputs), fmi2SetBoolean, fmi2DoStep(t, dt), fmi2GetReal (all Real
 * outputs), fmi2GetInteger, fmi2GetBoolean. When the recording is shorter than N ticks it is
 * cycled: at the end of each pass the instance is reset (fmi2Reset) and initialised again on
 * row 0, outside the timed calls, so every pass is a faithful replay of the recorded run.
 *
 * Every call is timed with CLOCK_MONOTONIC; consecutive calls share their clock reads, so each
 * interval contains one clock read (its cost is measured and reported, not subtracted here).
 * --timings writes uint32 ns [N][6] (the six calls above, in that order); --outputs writes the
 * outputs of the first pass (double [rows][n_out_real], int32 [rows][n_out_int],
 * int32 [rows][n_out_bool]) so the caller can check the replay against the recorded run.
 *
 * Heap calls: run under LD_PRELOAD=libmalloc_counter.so (bench/malloc_counter.c). The counter
 * is armed around the six calls of every tick (the doStep loop) and, separately, around the
 * reset and re-initialisation between passes and around fmi2Instantiate (calibration: must be
 * > 0, it shows the counter sees the FMU's allocations). This program allocates nothing while
 * armed: its buffers are allocated and touched before, the logger formats into a static buffer.
 *
 * Prints one JSON object on stdout. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "bench_clock.h"
#include "bench_inputs.h"

enum { C_SET_REAL, C_SET_BOOL, C_DO_STEP, C_GET_REAL, C_GET_INT, C_GET_BOOL, N_CALLS };
#define MALLOC_COUNTER_N 5

typedef void (*counter_fn)(void);
typedef void (*read_fn)(unsigned long counts[MALLOC_COUNTER_N]);

static counter_fn mc_arm, mc_disarm, mc_reset;
static read_fn mc_read;

static char log_text[2048];
static unsigned long log_count;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    va_list ap;
    (void)env; (void)name; (void)status; (void)category;
    va_start(ap, message);
    vsnprintf(log_text, sizeof log_text, message, ap);
    va_end(ap);
    ++log_count;
}

/* The last log message as a JSON string body (quotes, backslashes, control characters). */
static const char *log_json(void)
{
    static char out[2 * sizeof log_text + 8];
    size_t o = 0;
    for (const char *p = log_text; *p && o + 8 < sizeof out; p++) {
        const unsigned char ch = (unsigned char)*p;
        if (ch == '"' || ch == '\\') {
            out[o++] = '\\';
            out[o++] = (char)ch;
        } else if (ch < 0x20) {
            out[o++] = ' ';
        } else {
            out[o++] = (char)ch;
        }
    }
    out[o] = '\0';
    return out;
}

static void counts_read(unsigned long c[MALLOC_COUNTER_N])
{
    if (mc_read)
        mc_read(c);
    else
        memset(c, 0, sizeof(unsigned long) * MALLOC_COUNTER_N);
}

static void arm(void) { if (mc_arm) mc_arm(); }
static void disarm(void) { if (mc_disarm) mc_disarm(); }

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(lib, #name); \
    if (!name) { fprintf(stderr, "%s: missing %s\n", argv[1], #name); return 2; }

int main(int argc, char **argv)
{
    BenchOptions opt;
    BenchInputs in;

    if (argc < 3) {
        fprintf(stderr, "usage: %s HRP4CStabilizer.so inputs.bin [--ticks N] [--cpu C] "
                "[--timings FILE] [--outputs FILE] [--no-lock]\n", argv[0]);
        return 2;
    }
    if (bench_parse_options(argc, argv, 3, 1, &opt) != 0)
        return 2;
    bench_read_inputs(argv[2], &in);
    const long per_pass = (long)in.n_rows - 1;   /* doSteps of one pass of the recording */

    mc_arm = (counter_fn)dlsym(RTLD_DEFAULT, "malloc_counter_arm");
    mc_disarm = (counter_fn)dlsym(RTLD_DEFAULT, "malloc_counter_disarm");
    mc_reset = (counter_fn)dlsym(RTLD_DEFAULT, "malloc_counter_reset");
    mc_read = (read_fn)dlsym(RTLD_DEFAULT, "malloc_counter_read");
    const int counting = mc_arm && mc_disarm && mc_reset && mc_read;
    if (!counting)
        mc_arm = mc_disarm = mc_reset = NULL, mc_read = NULL;

    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "%s\n", dlerror());
        return 2;
    }
    LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode) LOAD(fmi2Terminate)
    LOAD(fmi2Reset) LOAD(fmi2SetReal) LOAD(fmi2SetInteger) LOAD(fmi2SetBoolean)
    LOAD(fmi2GetReal) LOAD(fmi2GetInteger) LOAD(fmi2GetBoolean) LOAD(fmi2DoStep)

    /* every buffer of the measured loop, allocated and touched before it */
    uint32_t *timings = calloc((size_t)opt.n_ticks * N_CALLS, sizeof(uint32_t));
    uint32_t *scratch = calloc(200000, sizeof(uint32_t));
    double *out_real = calloc(in.n_out_real + 1, sizeof(double));
    fmi2Integer *out_int = calloc(in.n_out_int + 1, sizeof(fmi2Integer));
    fmi2Boolean *out_bool = calloc(in.n_out_bool + 1, sizeof(fmi2Boolean));
    double *rec_real = calloc((size_t)in.n_rows * in.n_out_real + 1, sizeof(double));
    int32_t *rec_int = calloc((size_t)in.n_rows * in.n_out_int + 1, sizeof(int32_t));
    int32_t *rec_bool = calloc((size_t)in.n_rows * in.n_out_bool + 1, sizeof(int32_t));
    fmi2Boolean *bool_row = calloc(in.n_bool_in + 1, sizeof(fmi2Boolean));
    fmi2Boolean *par_bool = calloc(in.n_par_bool + 1, sizeof(fmi2Boolean));
    if (!timings || !scratch || !out_real || !out_int || !out_bool || !rec_real || !rec_int
        || !rec_bool || !bool_row || !par_bool) {
        fprintf(stderr, "out of memory\n");
        return 2;
    }
    /* Touch every page now (calloc maps them lazily, and mlockall may be refused): no page
     * fault inside the timed loop. */
    memset(timings, 0, (size_t)opt.n_ticks * N_CALLS * sizeof(uint32_t));
    for (uint32_t j = 0; j < in.n_par_bool; j++)
        par_bool[j] = in.par_bool[j] ? fmi2True : fmi2False;

    fmi2CallbackFunctions cb;
    memset(&cb, 0, sizeof cb);
    cb.logger = logger;
    cb.allocateMemory = calloc;
    cb.freeMemory = free;
    printf("%s", "");   /* stdout's buffer is allocated here, before any counting window */
    fflush(stdout);

    unsigned long c0[MALLOC_COUNTER_N], c1[MALLOC_COUNTER_N];
    unsigned long calibration = 0, loop_counts[MALLOC_COUNTER_N] = {0}, reinit_total = 0;
    if (counting)
        mc_reset();
    counts_read(c0);
    arm();
    fmi2Component c = fmi2Instantiate("bench", fmi2CoSimulation, in.guid, "file:///tmp", &cb,
                                      fmi2False, fmi2False);
    disarm();
    counts_read(c1);
    for (int j = 0; j < MALLOC_COUNTER_N; j++)
        calibration += c1[j] - c0[j];
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed: %s\n", log_text);
        return 2;
    }

    const int cpu = bench_pin_cpu(opt.cpu);
    const TimerCost timer = bench_timer_cost(scratch, 200000);
    int failures = 0, warnings = 0, reinit_failures = 0;

/* Initialise on row 0 as the master does: setup, parameters, the inputs of tick 0. */
#define INITIALISE()                                                                         \
    do {                                                                                     \
        int f_ = 0;                                                                          \
        f_ |= fmi2SetupExperiment(c, fmi2False, 0.0, in.start_time, fmi2False, 0.0) != fmi2OK; \
        f_ |= fmi2EnterInitializationMode(c) != fmi2OK;                                      \
        if (in.n_par_real)                                                                   \
            f_ |= fmi2SetReal(c, in.vr_par_real, in.n_par_real, in.par_real) != fmi2OK;      \
        if (in.n_par_int)                                                                    \
            f_ |= fmi2SetInteger(c, in.vr_par_int, in.n_par_int, in.par_int) != fmi2OK;      \
        if (in.n_par_bool)                                                                   \
            f_ |= fmi2SetBoolean(c, in.vr_par_bool, in.n_par_bool, par_bool) != fmi2OK;      \
        f_ |= fmi2SetReal(c, in.vr_real_in, in.n_real_in, in.real_in) != fmi2OK;             \
        for (uint32_t j_ = 0; j_ < in.n_bool_in; j_++)                                       \
            bool_row[j_] = in.bool_in[j_] ? fmi2True : fmi2False;                            \
        f_ |= fmi2SetBoolean(c, in.vr_bool_in, in.n_bool_in, bool_row) != fmi2OK;            \
        f_ |= fmi2ExitInitializationMode(c) > fmi2Warning;                                   \
        reinit_failures += f_;                                                               \
    } while (0)

    INITIALISE();
    /* the outputs of tick 0 (row 0 of the first pass) */
    fmi2GetReal(c, in.vr_out_real, in.n_out_real, out_real);
    fmi2GetInteger(c, in.vr_out_int, in.n_out_int, out_int);
    fmi2GetBoolean(c, in.vr_out_bool, in.n_out_bool, out_bool);
    memcpy(rec_real, out_real, in.n_out_real * sizeof(double));
    for (uint32_t j = 0; j < in.n_out_int; j++)
        rec_int[j] = out_int[j];
    for (uint32_t j = 0; j < in.n_out_bool; j++)
        rec_bool[j] = out_bool[j];

    const int locked = opt.lock ? bench_lock_memory() : 0;

    long k = 0;          /* tick within the current pass (doStep k+1 of the recording) */
    long passes = 1;
    const uint64_t wall0 = bench_now_ns();
    for (long i = 0; i < opt.n_ticks; i++) {
        if (k == per_pass) {   /* end of the recording: start a new pass, untimed */
            counts_read(c0);
            arm();
            if (fmi2Reset(c) != fmi2OK)
                reinit_failures++;
            INITIALISE();
            disarm();
            counts_read(c1);
            for (int j = 0; j < MALLOC_COUNTER_N; j++)
                reinit_total += c1[j] - c0[j];
            k = 0;
            passes++;
        }
        const long row = k + 1;
        const double *u = in.real_in + (size_t)row * in.n_real_in;
        for (uint32_t j = 0; j < in.n_bool_in; j++)
            bool_row[j] = in.bool_in[(size_t)row * in.n_bool_in + j] ? fmi2True : fmi2False;
        const double t = in.start_time + (double)k * in.dt;
        uint32_t *tt = timings + (size_t)i * N_CALLS;
        fmi2Status st[N_CALLS];

        counts_read(c0);
        arm();
        const uint64_t t0 = bench_now_ns();
        st[C_SET_REAL] = fmi2SetReal(c, in.vr_real_in, in.n_real_in, u);
        const uint64_t t1 = bench_now_ns();
        st[C_SET_BOOL] = fmi2SetBoolean(c, in.vr_bool_in, in.n_bool_in, bool_row);
        const uint64_t t2 = bench_now_ns();
        st[C_DO_STEP] = fmi2DoStep(c, t, in.dt, fmi2True);
        const uint64_t t3 = bench_now_ns();
        st[C_GET_REAL] = fmi2GetReal(c, in.vr_out_real, in.n_out_real, out_real);
        const uint64_t t4 = bench_now_ns();
        st[C_GET_INT] = fmi2GetInteger(c, in.vr_out_int, in.n_out_int, out_int);
        const uint64_t t5 = bench_now_ns();
        st[C_GET_BOOL] = fmi2GetBoolean(c, in.vr_out_bool, in.n_out_bool, out_bool);
        const uint64_t t6 = bench_now_ns();
        disarm();
        counts_read(c1);
        for (int j = 0; j < MALLOC_COUNTER_N; j++)
            loop_counts[j] += c1[j] - c0[j];

        tt[C_SET_REAL] = (uint32_t)(t1 - t0);
        tt[C_SET_BOOL] = (uint32_t)(t2 - t1);
        tt[C_DO_STEP] = (uint32_t)(t3 - t2);
        tt[C_GET_REAL] = (uint32_t)(t4 - t3);
        tt[C_GET_INT] = (uint32_t)(t5 - t4);
        tt[C_GET_BOOL] = (uint32_t)(t6 - t5);
        for (int j = 0; j < N_CALLS; j++) {
            if (st[j] == fmi2Warning)
                warnings++;
            else if (st[j] != fmi2OK)
                failures++;
        }
        if (passes == 1) {
            memcpy(rec_real + (size_t)row * in.n_out_real, out_real, in.n_out_real * sizeof(double));
            for (uint32_t j = 0; j < in.n_out_int; j++)
                rec_int[(size_t)row * in.n_out_int + j] = out_int[j];
            for (uint32_t j = 0; j < in.n_out_bool; j++)
                rec_bool[(size_t)row * in.n_out_bool + j] = out_bool[j];
        }
        k++;
    }
    const uint64_t wall1 = bench_now_ns();
    const long first_pass_rows = passes > 1 ? (long)in.n_rows : (k + 1);

    fmi2Terminate(c);
    fmi2FreeInstance(c);

    if (opt.timings_path) {
        FILE *f = fopen(opt.timings_path, "wb");
        if (!f || fwrite(timings, sizeof(uint32_t) * N_CALLS, (size_t)opt.n_ticks, f) != (size_t)opt.n_ticks) {
            perror(opt.timings_path);
            return 2;
        }
        fclose(f);
    }
    if (opt.outputs_path) {
        FILE *f = fopen(opt.outputs_path, "wb");
        if (!f) {
            perror(opt.outputs_path);
            return 2;
        }
        fwrite(rec_real, sizeof(double), (size_t)first_pass_rows * in.n_out_real, f);
        fwrite(rec_int, sizeof(int32_t), (size_t)first_pass_rows * in.n_out_int, f);
        fwrite(rec_bool, sizeof(int32_t), (size_t)first_pass_rows * in.n_out_bool, f);
        fclose(f);
    }

    unsigned long loop_total = 0;
    for (int j = 0; j < MALLOC_COUNTER_N; j++)
        loop_total += loop_counts[j];
    printf("{\"ticks\": %ld, \"rows\": %u, \"ticks_per_pass\": %ld, \"passes\": %ld, "
           "\"first_pass_rows\": %ld, \"dt\": %.17g, "
           "\"cpu\": %d, \"cpu_requested\": %d, \"mlock\": %d, "
           "\"timer\": {\"median_ns\": %.1f, \"p99_ns\": %.1f, \"min_ns\": %.1f, "
           "\"resolution_ns\": %d}, \"loop_wall_s\": %.6f, "
           "\"status\": {\"warnings\": %d, \"failures\": %d, \"reinit_failures\": %d, "
           "\"log_messages\": %lu, \"last_log\": \"%s\"}, "
           "\"malloc\": {\"counting\": %s, \"calibration_instantiate\": %lu, "
           "\"loop\": {\"malloc\": %lu, \"calloc\": %lu, \"realloc\": %lu, \"free\": %lu, "
           "\"memalign\": %lu}, \"loop_total\": %lu, \"reinit_total\": %lu}, "
           "\"calls\": [\"fmi2SetReal\", \"fmi2SetBoolean\", \"fmi2DoStep\", \"fmi2GetReal\", "
           "\"fmi2GetInteger\", \"fmi2GetBoolean\"]}\n",
           opt.n_ticks, in.n_rows, per_pass, passes, first_pass_rows, in.dt, cpu, opt.cpu, locked,
           timer.median, timer.p99, timer.min, timer.resolution_ns, (double)(wall1 - wall0) * 1e-9,
           warnings, failures, reinit_failures, log_count, log_json(), counting ? "true" : "false",
           calibration, loop_counts[0], loop_counts[1], loop_counts[2], loop_counts[3],
           loop_counts[4], loop_total, reinit_total);
    return 0;
}
