/* Timing of the real-time iteration's phases (thesis Table 6.10): natively
   wall-clock time (timing_native.c), on a board the instruction counts of the
   QEMU plugin's marked regions (timing_target.c). */
#ifndef TIMING_H
#define TIMING_H

enum { TIMING_INTEGRATION, TIMING_CONDENSING, TIMING_QP, TIMING_REST, TIMING_PHASES };

#ifndef TIMING_REPEATS
#define TIMING_REPEATS 1 /* closed-loop runs; the report takes each sample's fastest */
#endif

/* Before each run of the closed loop. */
void timing_start(void);
void timing_begin(int phase);
void timing_end(int phase);
/* After each sample. */
void timing_sample_done(void);
/* Prints the figures (natively; on a board the runner reads the plugin's). */
void timing_report(void);

#endif
