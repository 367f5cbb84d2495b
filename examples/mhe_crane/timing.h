/* Timing of the estimator's phases and the controller: natively wall-clock
   time (timing_native.c), on a board the instruction counts of the QEMU
   plugin's marked regions (timing_target.c, one region per begin/end pair,
   in execution order). timing_enable(0) stops both, e.g. for a reference run
   that is not measured. */
#ifndef TIMING_H
#define TIMING_H

enum { TIMING_INTEGRATION, TIMING_LINEAR_ALGEBRA, TIMING_NMPC, TIMING_PHASES };

void timing_enable(int on);
void timing_begin(int phase);
void timing_end(int phase);
/* After each sample. */
void timing_sample_done(void);
/* Prints "timing PHASE mean_us" lines natively (the runner reads a board's
   figures from the plugin). */
void timing_report(void);

#endif
