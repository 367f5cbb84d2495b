/* Estimation-based feedback (thesis Figure 1.1): the crane NMPC of
   examples/nmpc_crane fed by the MHE of mhe.h from the multi-rate noisy
   sensors, on the disturbed plant of scenario.h, with the reference change
   of the NMPC example. The loop runs twice over CLOSED_LOOP_SAMPLES on the
   same disturbances: first with the true state fed back (the reference, not
   timed), then with the estimate (timed: per sample the NMPC's real-time
   iteration as one region, then the estimator's two, mhe.h). It
   prints "scenario" (examples/nmpc_crane/reference.h), then per
   sample "true" with the plant state, the control and the largest |phi| of
   the sample, and after the second loop "estimated" with the same and the
   estimate. Exit status 0 when every iteration of both succeeded. */
#include "mhe.h"
#include "nmpc.h"
#include "reference.h"
#include "scenario.h"
#include "semihost.h"
#include "timing.h"

#define CLOSED_LOOP_SAMPLES 80 /* 8 s */
static nmpc controller;
static mhe estimator;
static scenario truth;

/* One loop; with_estimator: the NMPC sees the MHE's estimate, else the true
   state. Returns the iterations that failed. */
static int run_loop(int with_estimator)
{
    mhe_real low[MHE_NY_LOW], high[MHE_HIGH_RATE];
    nmpc_real xref[NMPC_NX];
    int sample, i, failures = 0;
    scenario_start(&truth, &estimator);
    if (nmpc_init(&controller) != NMPC_STATUS_OK) {
        semihost_write("the model's sensitivity pattern is not nmpc_config.h's\n");
        semihost_exit(2);
    }
    for (i = 0; i < NMPC_NX; ++i) xref[i] = reference_start[i];
    timing_enable(with_estimator);
    for (sample = 0; sample < CLOSED_LOOP_SAMPLES; ++sample) {
        nmpc_real line[2 * NMPC_NX + NMPC_NU + 1], x[NMPC_NX];
        nmpc_real* u = line + NMPC_NX;
        int status;
        if (sample == REFERENCE_CHANGE)
            for (i = 0; i < NMPC_NX; ++i) xref[i] = reference_target[i];
        for (i = 0; i < NMPC_NX; ++i) {
            line[i] = truth.x[i];
            x[i] = with_estimator ? estimator.estimate[i] : truth.x[i];
            line[NMPC_NX + NMPC_NU + 1 + i] = x[i];
        }
        timing_begin(TIMING_NMPC);
        status = nmpc_rti(&controller, x, xref, u);
        timing_end(TIMING_NMPC);
        if (status != NMPC_STATUS_OK) ++failures;
        if (!scenario_interval(&truth, u, high, &line[NMPC_NX + NMPC_NU])) {
            semihost_write("the plant integration failed\n");
            semihost_exit(2);
        }
        scenario_low(&truth, low);
        if (with_estimator) {
            status = mhe_push(&estimator, u, high, low);
            if (status == MHE_STATUS_OK) status = mhe_estimate(&estimator);
            if (status != MHE_STATUS_OK) ++failures;
        }
        timing_sample_done();
        if (with_estimator)
            semihost_write_words("estimated", line, (int)sizeof line);
        else
            semihost_write_words("true", line, (int)(sizeof line - sizeof line[0] * NMPC_NX));
    }
    return failures;
}

int main(void)
{
    int failures;
    reference_print();
    failures = run_loop(0);
    failures += run_loop(1);
    timing_report();
    semihost_write(failures ? "failed\n" : "ok\n");
    semihost_exit(failures ? 1 : 0);
    return 0;
}
