/* The recorded inputs of a closed-loop walk, as bench/record.py writes them for the C
 * benchmark programs (bench/fmu_replay.c, bench/block_timing.c). Native byte order.
 *
 *   char     magic[8]        "HRP4CIN1"
 *   uint32   n_rows          row 0: the inputs of the initialisation (tick 0), row k: doStep k
 *   uint32   n_real_in, n_bool_in
 *   uint32   n_par_real, n_par_int, n_par_bool
 *   uint32   n_out_real, n_out_int, n_out_bool
 *   uint32   reserved
 *   double   dt, start_time
 *   char     guid[64]        NUL-terminated
 *   uint32   vr_real_in[n_real_in], vr_bool_in[n_bool_in]
 *   uint32   vr_par_real[n_par_real];  double  par_real[n_par_real]
 *   uint32   vr_par_int[n_par_int];    int32   par_int[n_par_int]
 *   uint32   vr_par_bool[n_par_bool];  int32   par_bool[n_par_bool]
 *   uint32   vr_out_real[n_out_real], vr_out_int[n_out_int], vr_out_bool[n_out_bool]
 *   double   real_in[n_rows][n_real_in]
 *   int32    bool_in[n_rows][n_bool_in]
 *
 * Everything is read once into malloc'ed arrays before any measurement starts. */
#ifndef BENCH_INPUTS_H
#define BENCH_INPUTS_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    uint32_t n_rows, n_real_in, n_bool_in, n_par_real, n_par_int, n_par_bool;
    uint32_t n_out_real, n_out_int, n_out_bool;
    double dt, start_time;
    char guid[64];
    uint32_t *vr_real_in, *vr_bool_in;
    uint32_t *vr_par_real, *vr_par_int, *vr_par_bool;
    double *par_real;
    int32_t *par_int, *par_bool;
    uint32_t *vr_out_real, *vr_out_int, *vr_out_bool;
    double *real_in;      /* [n_rows][n_real_in] */
    int32_t *bool_in;     /* [n_rows][n_bool_in] */
} BenchInputs;

/* The options both programs take after their positional arguments. */
typedef struct {
    long n_ticks;                /* --ticks N (default 100,000) */
    int cpu;                     /* --cpu C (default -1: the one bench_pin_cpu picks) */
    int lock;                    /* mlockall, unless --no-lock */
    const char *timings_path;    /* --timings FILE */
    const char *outputs_path;    /* --outputs FILE, where `with_outputs` */
} BenchOptions;

/* Parse argv[first..]: 0, or 2 with a message on stderr (the programs' exit code). */
static int bench_parse_options(int argc, char **argv, int first, int with_outputs,
                               BenchOptions *o)
{
    o->n_ticks = 100000;
    o->cpu = -1;
    o->lock = 1;
    o->timings_path = o->outputs_path = NULL;
    for (int a = first; a < argc; a++) {
        if (!strcmp(argv[a], "--ticks") && a + 1 < argc)
            o->n_ticks = atol(argv[++a]);
        else if (!strcmp(argv[a], "--cpu") && a + 1 < argc)
            o->cpu = atoi(argv[++a]);
        else if (!strcmp(argv[a], "--timings") && a + 1 < argc)
            o->timings_path = argv[++a];
        else if (with_outputs && !strcmp(argv[a], "--outputs") && a + 1 < argc)
            o->outputs_path = argv[++a];
        else if (!strcmp(argv[a], "--no-lock"))
            o->lock = 0;
        else {
            fprintf(stderr, "unknown argument %s\n", argv[a]);
            return 2;
        }
    }
    if (o->n_ticks < 1) {
        fprintf(stderr, "--ticks must be positive\n");
        return 2;
    }
    return 0;
}

static void *bench_read_array(FILE *f, size_t n, size_t size, const char *what)
{
    void *p = calloc(n ? n : 1, size);
    if (!p || fread(p, size, n, f) != n) {
        fprintf(stderr, "inputs file: cannot read %s\n", what);
        exit(2);
    }
    return p;
}

static void bench_read_inputs(const char *path, BenchInputs *in)
{
    FILE *f = fopen(path, "rb");
    char magic[8];
    uint32_t hdr[10];
    if (!f) {
        perror(path);
        exit(2);
    }
    if (fread(magic, 1, 8, f) != 8 || memcmp(magic, "HRP4CIN1", 8) != 0) {
        fprintf(stderr, "%s: not a bench inputs file\n", path);
        exit(2);
    }
    if (fread(hdr, sizeof hdr[0], 10, f) != 10 || fread(&in->dt, sizeof(double), 1, f) != 1
        || fread(&in->start_time, sizeof(double), 1, f) != 1 || fread(in->guid, 1, 64, f) != 64) {
        fprintf(stderr, "%s: truncated header\n", path);
        exit(2);
    }
    in->guid[63] = '\0';
    in->n_rows = hdr[0];
    in->n_real_in = hdr[1];
    in->n_bool_in = hdr[2];
    in->n_par_real = hdr[3];
    in->n_par_int = hdr[4];
    in->n_par_bool = hdr[5];
    in->n_out_real = hdr[6];
    in->n_out_int = hdr[7];
    in->n_out_bool = hdr[8];
    if (in->n_rows < 2) {
        fprintf(stderr, "%s: needs at least 2 rows\n", path);
        exit(2);
    }
    in->vr_real_in = bench_read_array(f, in->n_real_in, 4, "vr_real_in");
    in->vr_bool_in = bench_read_array(f, in->n_bool_in, 4, "vr_bool_in");
    in->vr_par_real = bench_read_array(f, in->n_par_real, 4, "vr_par_real");
    in->par_real = bench_read_array(f, in->n_par_real, 8, "par_real");
    in->vr_par_int = bench_read_array(f, in->n_par_int, 4, "vr_par_int");
    in->par_int = bench_read_array(f, in->n_par_int, 4, "par_int");
    in->vr_par_bool = bench_read_array(f, in->n_par_bool, 4, "vr_par_bool");
    in->par_bool = bench_read_array(f, in->n_par_bool, 4, "par_bool");
    in->vr_out_real = bench_read_array(f, in->n_out_real, 4, "vr_out_real");
    in->vr_out_int = bench_read_array(f, in->n_out_int, 4, "vr_out_int");
    in->vr_out_bool = bench_read_array(f, in->n_out_bool, 4, "vr_out_bool");
    in->real_in = bench_read_array(f, (size_t)in->n_rows * in->n_real_in, 8, "real_in");
    in->bool_in = bench_read_array(f, (size_t)in->n_rows * in->n_bool_in, 4, "bool_in");
    fclose(f);
}

#endif
