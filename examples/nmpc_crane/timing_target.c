/* Board timing: each phase is one region of the instruction-count plugin
   (qemu/plugin/insn_count.c), in execution order after one empty region that
   measures the markers' own cost; qemu/run.py's convention. */
#include "counter.h"
#include "timing.h"

void timing_start(void)
{
    irkgen_marker_begin();
    irkgen_marker_end();
}

void timing_begin(int phase)
{
    (void)phase;
    irkgen_marker_begin();
}

void timing_end(int phase)
{
    (void)phase;
    irkgen_marker_end();
}

void timing_sample_done(void)
{
}

void timing_report(void)
{
}
