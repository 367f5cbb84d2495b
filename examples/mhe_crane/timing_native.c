/* Native timing: wall-clock time of each phase (CLOCK_MONOTONIC), summed over
   the samples; timing_report prints the mean per sample. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>

#include "timing.h"

static const char* const names[TIMING_PHASES] = {"integration", "linear_algebra", "nmpc"};
static double total[TIMING_PHASES], start;
static int enabled = 1;
static long samples;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

void timing_enable(int on)
{
    enabled = on;
}

void timing_begin(int phase)
{
    (void)phase;
    if (enabled) start = now();
}

void timing_end(int phase)
{
    if (enabled) total[phase] += now() - start;
}

void timing_sample_done(void)
{
    if (enabled) ++samples;
}

void timing_report(void)
{
    int p;
    for (p = 0; p < TIMING_PHASES; ++p)
        printf("timing %s mean_us %.3f\n", names[p], samples ? 1e6 * total[p] / samples : 0.0);
}
