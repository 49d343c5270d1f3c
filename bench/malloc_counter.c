/* malloc_counter: an LD_PRELOAD shim that counts the heap calls a program makes while it is
 * "armed".
 *
 * Build and run:
 *     gcc -O2 -shared -fPIC -o libmalloc_counter.so bench/malloc_counter.c
 *     LD_PRELOAD=$PWD/libmalloc_counter.so ./my_driver
 *
 * Arming is per thread: only the calls of a thread between its malloc_counter_arm() and
 * malloc_counter_disarm() are counted, so a host's other threads (and the caller's own work
 * outside the window) do not count. The program finds the functions with
 * dlsym(RTLD_DEFAULT, "malloc_counter_arm") (C) or ctypes.CDLL(None).malloc_counter_arm
 * (Python); without the preload they are absent and the program can say so.
 *
 *     void malloc_counter_arm(void);      start counting calls of this thread
 *     void malloc_counter_disarm(void);   stop counting
 *     void malloc_counter_reset(void);    zero the counts
 *     void malloc_counter_read(unsigned long counts[MALLOC_COUNTER_N]);
 *         counts: malloc, calloc, realloc (and reallocarray), free (non-NULL pointers),
 *         memalign (memalign, posix_memalign, aligned_alloc, valloc, pvalloc)
 *     unsigned long malloc_counter_total(void);   sum of the five
 *
 * Setting MALLOC_COUNTER_ARM_AT_START=1 arms the main thread at load time (to count a whole
 * program); MALLOC_COUNTER_REPORT=1 prints the counts to stderr at exit.
 *
 * The shim forwards to glibc's __libc_malloc & co., so it needs no dlsym and cannot recurse.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#define MALLOC_COUNTER_N 5
enum { C_MALLOC, C_CALLOC, C_REALLOC, C_FREE, C_MEMALIGN };

extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t size);
extern void __libc_free(void *p);
extern void *__libc_memalign(size_t alignment, size_t size);
extern void *__libc_valloc(size_t size);
extern void *__libc_pvalloc(size_t size);

static __thread int armed __attribute__((tls_model("initial-exec")));
static unsigned long counts[MALLOC_COUNTER_N];

#define EXPORT __attribute__((visibility("default")))

static void count(int which)
{
    if (armed)
        __atomic_add_fetch(&counts[which], 1ul, __ATOMIC_RELAXED);
}

EXPORT void malloc_counter_arm(void) { armed = 1; }
EXPORT void malloc_counter_disarm(void) { armed = 0; }

EXPORT void malloc_counter_reset(void)
{
    int i;
    for (i = 0; i < MALLOC_COUNTER_N; ++i)
        __atomic_store_n(&counts[i], 0ul, __ATOMIC_RELAXED);
}

EXPORT void malloc_counter_read(unsigned long out[MALLOC_COUNTER_N])
{
    int i;
    for (i = 0; i < MALLOC_COUNTER_N; ++i)
        out[i] = __atomic_load_n(&counts[i], __ATOMIC_RELAXED);
}

EXPORT unsigned long malloc_counter_total(void)
{
    unsigned long c[MALLOC_COUNTER_N], total = 0;
    int i;
    malloc_counter_read(c);
    for (i = 0; i < MALLOC_COUNTER_N; ++i)
        total += c[i];
    return total;
}

EXPORT void *malloc(size_t size)
{
    count(C_MALLOC);
    return __libc_malloc(size);
}

EXPORT void *calloc(size_t n, size_t size)
{
    count(C_CALLOC);
    return __libc_calloc(n, size);
}

EXPORT void *realloc(void *p, size_t size)
{
    count(C_REALLOC);
    return __libc_realloc(p, size);
}

EXPORT void *reallocarray(void *p, size_t n, size_t size)
{
    if (size != 0 && n > SIZE_MAX / size) {
        errno = ENOMEM;
        return NULL;
    }
    count(C_REALLOC);
    return __libc_realloc(p, n * size);
}

EXPORT void free(void *p)
{
    if (p)
        count(C_FREE);
    __libc_free(p);
}

EXPORT void *memalign(size_t alignment, size_t size)
{
    count(C_MEMALIGN);
    return __libc_memalign(alignment, size);
}

EXPORT void *aligned_alloc(size_t alignment, size_t size)
{
    count(C_MEMALIGN);
    return __libc_memalign(alignment, size);
}

EXPORT int posix_memalign(void **out, size_t alignment, size_t size)
{
    void *p;
    if (alignment < sizeof(void *) || (alignment & (alignment - 1)) != 0)
        return EINVAL;
    count(C_MEMALIGN);
    p = __libc_memalign(alignment, size);
    if (!p && size != 0)
        return ENOMEM;
    *out = p;
    return 0;
}

EXPORT void *valloc(size_t size)
{
    count(C_MEMALIGN);
    return __libc_valloc(size);
}

EXPORT void *pvalloc(size_t size)
{
    count(C_MEMALIGN);
    return __libc_pvalloc(size);
}

static void report(void)
{
    unsigned long c[MALLOC_COUNTER_N];
    char line[160];
    int n;
    malloc_counter_read(c);
    n = snprintf(line, sizeof line,
                 "malloc_counter: malloc %lu calloc %lu realloc %lu free %lu memalign %lu\n",
                 c[C_MALLOC], c[C_CALLOC], c[C_REALLOC], c[C_FREE], c[C_MEMALIGN]);
    if (n > 0 && write(2, line, (size_t)n) < 0) {
        /* nothing to do */
    }
}

__attribute__((constructor)) static void malloc_counter_init(void)
{
    const char *arm = getenv("MALLOC_COUNTER_ARM_AT_START");
    const char *rep = getenv("MALLOC_COUNTER_REPORT");
    if (arm && arm[0] == '1')
        armed = 1;
    if (rep && rep[0] == '1')
        atexit(report);
}
