/* block_timing: the cost of each block of the controller tick (make bench, group 1).
 *
 *     block_timing inputs.bin [--ticks N] [--cpu C] [--timings FILE] [--no-lock]
 *
 * Built with the controller sources of fmu_src/ (not fmi2Functions.c), the generated code and
 * build/bench/src/tick_instrumented.c (bench/instrument_tick.py: a copy of controller_tick,
 * generated at bench time, with a clock read between its blocks), with the FMU's flags.
 * Replays the recorded inputs of a closed-loop walk (bench_inputs.h) into two controllers side
 * by side, tick by tick, on the same inputs:
 *
 *   A  controller_tick() of fmu_src/controller.c, timed as a whole (one interval per tick);
 *   B  bench_controller_tick(), the instrumented copy, timed block by block.
 *
 * After every tick the outputs of A and B are compared bit for bit ("copy_matches"): the
 * clock reads must not change what the tick computes. The recording is cycled when shorter
 * than N ticks, with a reset and a new tick 0 (outside the timed code).
 *
 * --timings writes uint32 ns [N][1 + N_BLOCKS]: the whole tick of A, then the blocks of B.
 * Every interval contains one clock read; its cost (timer.median_ns) is reported and is
 * subtracted by the caller. Prints one JSON object on stdout. */
#define _GNU_SOURCE
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_clock.h"
#include "bench_inputs.h"
#include "controller.h"
#include "fmu_variables.h"

#include "tick_blocks.h"
static uint64_t marks[N_BLOCKS + 1];
static int n_marks;
#define BENCH_MARK() (marks[n_marks < N_BLOCKS + 1 ? n_marks++ : N_BLOCKS] = bench_now_ns())
#include "tick_instrumented.c"

typedef struct {
    RealVariables r;
    IntegerVariables i;
    BooleanVariables b;
    ControllerState s;
} Instance;

static void set_row(Instance *m, const BenchInputs *in, long row)
{
    const double *u = in->real_in + (size_t)row * in->n_real_in;
    const int32_t *ub = in->bool_in + (size_t)row * in->n_bool_in;
    for (uint32_t j = 0; j < in->n_real_in; j++)
        *fmu_real_ptr(&m->r, fmu_find_real(in->vr_real_in[j])) = u[j];
    for (uint32_t j = 0; j < in->n_bool_in; j++)
        *fmu_boolean_ptr(&m->b, fmu_find_boolean(in->vr_bool_in[j])) = ub[j] != 0;
}

/* Start values, the recorded run's parameters, the inputs of row 0; no tick yet. */
static void start(Instance *m, const BenchInputs *in)
{
    memset(m, 0, sizeof *m);
    fmu_set_start_values(&m->r, &m->i, &m->b);
    for (uint32_t j = 0; j < in->n_par_real; j++)
        *fmu_real_ptr(&m->r, fmu_find_real(in->vr_par_real[j])) = in->par_real[j];
    for (uint32_t j = 0; j < in->n_par_int; j++)
        *fmu_integer_ptr(&m->i, fmu_find_integer(in->vr_par_int[j])) = in->par_int[j];
    for (uint32_t j = 0; j < in->n_par_bool; j++)
        *fmu_boolean_ptr(&m->b, fmu_find_boolean(in->vr_par_bool[j])) = in->par_bool[j] != 0;
    controller_reset(&m->s);
    controller_update_calculated(&m->s, &m->r, &m->b);
    set_row(m, in, 0);
}

static int same_outputs(const Instance *a, const Instance *b)
{
    return memcmp(&a->r, &b->r, sizeof a->r) == 0 && memcmp(&a->i, &b->i, sizeof a->i) == 0
        && memcmp(&a->b, &b->b, sizeof a->b) == 0;
}

static int check_variable_tables(const BenchInputs *in)
{
    for (uint32_t j = 0; j < in->n_real_in; j++)
        if (!fmu_find_real(in->vr_real_in[j]))
            return 1;
    for (uint32_t j = 0; j < in->n_bool_in; j++)
        if (!fmu_find_boolean(in->vr_bool_in[j]))
            return 1;
    for (uint32_t j = 0; j < in->n_par_real; j++)
        if (!fmu_find_real(in->vr_par_real[j]))
            return 1;
    for (uint32_t j = 0; j < in->n_par_int; j++)
        if (!fmu_find_integer(in->vr_par_int[j]))
            return 1;
    for (uint32_t j = 0; j < in->n_par_bool; j++)
        if (!fmu_find_boolean(in->vr_par_bool[j]))
            return 1;
    return 0;
}

static Instance inst_a, inst_b;

int main(int argc, char **argv)
{
    BenchOptions opt;
    BenchInputs in;

    if (argc < 2) {
        fprintf(stderr, "usage: %s inputs.bin [--ticks N] [--cpu C] [--timings FILE] "
                "[--no-lock]\n", argv[0]);
        return 2;
    }
    if (bench_parse_options(argc, argv, 2, 0, &opt) != 0)
        return 2;
    bench_read_inputs(argv[1], &in);
    if (check_variable_tables(&in) != 0) {
        fprintf(stderr, "the inputs file's value references are not those of this build's "
                "variable table (build/generated/fmu_variables.c)\n");
        return 2;
    }
    const long per_pass = (long)in.n_rows - 1;
    const int stride = 1 + N_BLOCKS;
    uint32_t *timings = calloc((size_t)opt.n_ticks * stride, sizeof(uint32_t));
    uint32_t *scratch = calloc(200000, sizeof(uint32_t));
    if (!timings || !scratch) {
        fprintf(stderr, "out of memory\n");
        return 2;
    }
    /* Touch every page now (calloc maps them lazily, and mlockall may be refused): no page
     * fault inside the timed loop. */
    memset(timings, 0, (size_t)opt.n_ticks * stride * sizeof(uint32_t));

    const int cpu = bench_pin_cpu(opt.cpu);
    const TimerCost timer = bench_timer_cost(scratch, 200000);

    /* tick 0 of both */
    start(&inst_a, &in);
    start(&inst_b, &in);
    controller_tick(&inst_a.s, &inst_a.r, &inst_a.i, &inst_a.b);
    n_marks = 0;
    bench_controller_tick(&inst_b.s, &inst_b.r, &inst_b.i, &inst_b.b);
    long first_mismatch = same_outputs(&inst_a, &inst_b) ? -1 : 0;
    long mismatches = first_mismatch < 0 ? 0 : 1;
    const int locked = opt.lock ? bench_lock_memory() : 0;

    long k = 0, passes = 1;
    const uint64_t wall0 = bench_now_ns();
    for (long i = 0; i < opt.n_ticks; i++) {
        if (k == per_pass) {
            start(&inst_a, &in);
            start(&inst_b, &in);
            controller_tick(&inst_a.s, &inst_a.r, &inst_a.i, &inst_a.b);
            n_marks = 0;
            bench_controller_tick(&inst_b.s, &inst_b.r, &inst_b.i, &inst_b.b);
            k = 0;
            passes++;
        }
        set_row(&inst_a, &in, k + 1);
        set_row(&inst_b, &in, k + 1);
        uint32_t *tt = timings + (size_t)i * stride;

        const uint64_t t0 = bench_now_ns();
        controller_tick(&inst_a.s, &inst_a.r, &inst_a.i, &inst_a.b);
        const uint64_t t1 = bench_now_ns();
        tt[0] = (uint32_t)(t1 - t0);

        n_marks = 0;
    bench_controller_tick(&inst_b.s, &inst_b.r, &inst_b.i, &inst_b.b);
        for (int j = 0; j < N_BLOCKS; j++)
            tt[1 + j] = (uint32_t)(marks[j + 1] - marks[j]);

        if (!same_outputs(&inst_a, &inst_b)) {
            if (first_mismatch < 0)
                first_mismatch = k + 1;
            mismatches++;
        }
        k++;
    }
    const uint64_t wall1 = bench_now_ns();

    if (opt.timings_path) {
        FILE *f = fopen(opt.timings_path, "wb");
        if (!f || fwrite(timings, sizeof(uint32_t) * stride, (size_t)opt.n_ticks, f) != (size_t)opt.n_ticks) {
            perror(opt.timings_path);
            return 2;
        }
        fclose(f);
    }
    printf("{\"ticks\": %ld, \"rows\": %u, \"ticks_per_pass\": %ld, \"passes\": %ld, "
           "\"cpu\": %d, \"cpu_requested\": %d, \"mlock\": %d, "
           "\"timer\": {\"median_ns\": %.1f, \"p99_ns\": %.1f, \"min_ns\": %.1f, "
           "\"resolution_ns\": %d}, \"loop_wall_s\": %.6f, "
           "\"copy_matches\": %s, \"first_mismatch_row\": %ld, \"mismatched_ticks\": %ld, "
           "\"columns\": [\"controller_tick\"",
           opt.n_ticks, in.n_rows, per_pass, passes, cpu, opt.cpu, locked, timer.median, timer.p99,
           timer.min, timer.resolution_ns, (double)(wall1 - wall0) * 1e-9,
           first_mismatch < 0 ? "true" : "false", first_mismatch, mismatches);
    for (int j = 0; j < N_BLOCKS; j++)
        printf(", \"%s\"", block_names[j]);
    printf("], \"kinds\": [\"controller_tick\"");
    for (int j = 0; j < N_BLOCKS; j++)
        printf(", \"%s\"", block_kinds[j]);
    printf("], \"marks_per_tick\": %d}\n", n_marks);
    return 0;
}
