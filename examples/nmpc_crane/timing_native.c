/* Native timing: CLOCK_MONOTONIC around each phase; every sample's phase
   keeps its fastest time over the TIMING_REPEATS identical runs, and the
   report prints the mean and the largest over the samples, in microseconds:
     timing <phase> mean_us <mean> max_us <max> */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>

#include "timing.h"

#define MAX_SAMPLES 1000

static const char* const phase_name[TIMING_PHASES] = {"integration", "condensing", "qp", "rest"};
static double best[MAX_SAMPLES][TIMING_PHASES];
static struct timespec started;
static int sample, samples, runs;

static double seconds(const struct timespec* t)
{
    return (double)t->tv_sec + 1e-9 * (double)t->tv_nsec;
}

void timing_start(void)
{
    sample = 0;
    ++runs;
}

void timing_begin(int phase)
{
    (void)phase;
    clock_gettime(CLOCK_MONOTONIC, &started);
}

void timing_end(int phase)
{
    struct timespec now;
    double elapsed;
    clock_gettime(CLOCK_MONOTONIC, &now);
    elapsed = seconds(&now) - seconds(&started);
    if (sample >= MAX_SAMPLES) return;
    if (runs == 1 || elapsed < best[sample][phase]) best[sample][phase] = elapsed;
}

void timing_sample_done(void)
{
    ++sample;
    if (sample > samples) samples = sample;
}

void timing_report(void)
{
    int phase, k;
    if (samples > MAX_SAMPLES) samples = MAX_SAMPLES;
    for (phase = 0; phase < TIMING_PHASES; ++phase) {
        double sum = 0, largest = 0;
        for (k = 0; k < samples; ++k) {
            sum += best[k][phase];
            if (best[k][phase] > largest) largest = best[k][phase];
        }
        printf("timing %s mean_us %.3f max_us %.3f\n", phase_name[phase], 1e6 * sum / (samples ? samples : 1),
               1e6 * largest);
    }
    printf("timing runs %d samples %d\n", runs, samples);
}
