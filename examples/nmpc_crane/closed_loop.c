/* Closed loop of the crane NMPC: the plant (a separate fine-step irkgen
   integrator of the same model, plant_integrator.h) is simulated over
   CLOSED_LOOP_SAMPLES samples; at every sample the controller runs one
   real-time iteration from the plant's state and applies the first control
   for one sample time. At sample REFERENCE_CHANGE the load's reference moves.

   The same file runs natively (IRKGEN_HOSTED: stdout, exit status, wall-clock
   timing in timing_native.c) and as firmware under QEMU (semihosting,
   instruction counts of the phases through the plugin's markers in
   timing_target.c). It first prints the scenario (reference_print), then for
   every sample one line: "sample" and the hexadecimal words of the plant
   state at its start, the control applied,
   the largest |phi| the plant reached within the sample (after each of its
   PLANT_CALLS calls) and the number of constraints active in the QP, after
   "qp_limit" and the sample's number when its QP stopped at its iteration
   limit (nmpc.h). The loop
   runs TIMING_REPEATS times (natively, for the minimum time of every phase;
   the runs are identical) and prints the first. Exit status 0 when every
   real-time iteration returned OK. */
#include "nmpc.h"
#include "plant_integrator.h"
#include "reference.h"
#include "semihost.h"
#include "timing.h"

#define CLOSED_LOOP_SAMPLES 80   /* 8 s */
#define PLANT_CALLS 10           /* plant calls per sample, PLANT_HORIZON each */

static nmpc controller;
static plant_memory plant;

static nmpc_real absolute(nmpc_real v)
{
    return v < 0 ? -v : v;
}

/* One sample of the plant with control u held; returns 0 on failure. */
static int simulate_plant(nmpc_real t0, nmpc_real* x, const nmpc_real* u, nmpc_real* phi_peak)
{
    int call;
    *phi_peak = absolute(x[NMPC_PHI]);
    for (call = 0; call < PLANT_CALLS; ++call) {
        if (plant_integrate(&plant, t0 + (nmpc_real)call * (nmpc_real)PLANT_HORIZON, x, u, 0, x, 0) !=
            PLANT_STATUS_OK)
            return 0;
        if (absolute(x[NMPC_PHI]) > *phi_peak) *phi_peak = absolute(x[NMPC_PHI]);
    }
    return 1;
}

/* Returns the number of real-time iterations that failed. */
static int run_closed_loop(int print)
{
    nmpc_real x[NMPC_NX], xref[NMPC_NX];
    int sample, failures = 0, i;
    for (i = 0; i < NMPC_NX; ++i) x[i] = xref[i] = reference_start[i];
    if (nmpc_init(&controller) != NMPC_STATUS_OK) {
        semihost_write("the model's sensitivity pattern is not nmpc_config.h's\n");
        semihost_exit(2);
    }
    plant_init(&plant);
    timing_start();
    for (sample = 0; sample < CLOSED_LOOP_SAMPLES; ++sample) {
        nmpc_real line[NMPC_NX + NMPC_NU + 2];
        nmpc_real* u = line + NMPC_NX;
        int status;
        if (sample == REFERENCE_CHANGE)
            for (i = 0; i < NMPC_NX; ++i) xref[i] = reference_target[i];
        for (i = 0; i < NMPC_NX; ++i) line[i] = x[i];
        /* Every phase is timed, also when an earlier one failed: the runner
           reads the regions in groups of four. */
        timing_begin(TIMING_INTEGRATION);
        status = nmpc_simulate(&controller, x);
        timing_end(TIMING_INTEGRATION);
        timing_begin(TIMING_CONDENSING);
        if (status == NMPC_STATUS_OK) nmpc_condense(&controller, xref);
        timing_end(TIMING_CONDENSING);
        timing_begin(TIMING_QP);
        if (status == NMPC_STATUS_OK) status = nmpc_solve_qp(&controller);
        timing_end(TIMING_QP);
        timing_begin(TIMING_REST);
        nmpc_apply_and_shift(&controller, status == NMPC_STATUS_OK, u);
        timing_end(TIMING_REST);
        line[NMPC_NX + NMPC_NU + 1] = (nmpc_real)(status == NMPC_STATUS_OK ? controller.solver.active_count : -1);
        if (status != NMPC_STATUS_OK) {
            if (print) semihost_write_count("rti_status", (unsigned long)status);
            ++failures;
        } else if (print && controller.qp_status == QP_STATUS_MAX_ITERATIONS) {
            semihost_write_count("qp_limit", (unsigned long)sample);
        }
        if (!simulate_plant((nmpc_real)sample * (nmpc_real)NMPC_SAMPLE_TIME, x, u, &line[NMPC_NX + NMPC_NU])) {
            semihost_write("the plant integration failed\n");
            semihost_exit(2);
        }
        if (print) semihost_write_words("sample", line, (int)sizeof line);
        timing_sample_done();
    }
    return failures;
}

int main(void)
{
    int repeat, failures = 0;
    reference_print();
    for (repeat = 0; repeat < TIMING_REPEATS; ++repeat) failures = run_closed_loop(repeat == 0);
    timing_report();
    semihost_write(failures ? "failed\n" : "ok\n");
    semihost_exit(failures ? 1 : 0);
    return 0;
}
