/* Timing helpers of the C benchmark programs: CLOCK_MONOTONIC in ns, the cost of the timer
 * itself, CPU pinning and memory locking. Needs _GNU_SOURCE (sched_setaffinity). */
#ifndef BENCH_CLOCK_H
#define BENCH_CLOCK_H

#include <sched.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

/* A compiler barrier: keeps the work being timed between its two clock reads. */
#define BENCH_BARRIER() __asm__ __volatile__("" ::: "memory")

static inline uint64_t bench_now_ns(void)
{
    struct timespec ts;
    BENCH_BARRIER();
    clock_gettime(CLOCK_MONOTONIC, &ts);
    BENCH_BARRIER();
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static int bench_cmp_u32(const void *a, const void *b)
{
    const uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

/* The cost of one clock read as seen by an interval measured between two consecutive reads:
 * n back-to-back pairs, sorted; median, p99 and minimum in ns. */
typedef struct {
    double median, p99, min;
    int resolution_ns;
} TimerCost;

static TimerCost bench_timer_cost(uint32_t *scratch, int n)
{
    TimerCost c;
    struct timespec res;
    for (int i = 0; i < n; i++) {
        const uint64_t a = bench_now_ns();
        const uint64_t b = bench_now_ns();
        scratch[i] = (uint32_t)(b - a);
    }
    qsort(scratch, (size_t)n, sizeof scratch[0], bench_cmp_u32);
    c.median = scratch[n / 2];
    c.p99 = scratch[(int)(0.99 * (n - 1))];
    c.min = scratch[0];
    clock_getres(CLOCK_MONOTONIC, &res);
    c.resolution_ns = (int)res.tv_nsec;
    return c;
}

/* Pin the calling thread to `cpu` (-1: leave it); returns the CPU it runs on after, or -1. */
static int bench_pin_cpu(int cpu)
{
    if (cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(cpu, &set);
        if (sched_setaffinity(0, sizeof set, &set) != 0)
            return -1;
    }
    return sched_getcpu();
}

/* Lock the pages mapped so far in RAM (no page faults in the measured loop); 1 on success.
 * Call it after every allocation: MCL_FUTURE would make later allocations fail beyond
 * RLIMIT_MEMLOCK. */
static int bench_lock_memory(void)
{
    return mlockall(MCL_CURRENT) == 0;
}

#endif
