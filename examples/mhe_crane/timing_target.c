/* Board timing: each begin/end pair is one region of the instruction-count
   plugin (qemu/plugin/insn_count.c), in execution order after one empty
   region that measures the markers' own cost (qemu/run.py's convention). */
#include "counter.h"
#include "timing.h"

static int enabled = 1, started;

void timing_enable(int on)
{
    enabled = on;
}

void timing_begin(int phase)
{
    (void)phase;
    if (!enabled) return;
    if (!started) {
        irkgen_marker_begin();
        irkgen_marker_end();
        started = 1;
    }
    irkgen_marker_begin();
}

void timing_end(int phase)
{
    (void)phase;
    if (enabled) irkgen_marker_end();
}

void timing_sample_done(void)
{
}

void timing_report(void)
{
}
