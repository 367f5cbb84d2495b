/* One of the crane estimators of mhe_config.h on the simulated truth
   (scenario.h): an open-loop excitation of the set points swings the load
   and moves the cable for ESTIMATE_SAMPLES intervals; after each, the
   estimator takes the interval's samples and runs one Gauss-Newton
   iteration. The same file runs natively (IRKGEN_HOSTED: stdout and the exit
   status, wall-clock timing) and as firmware under QEMU (semihosting; the
   estimator's regions, mhe.h). It prints "config" (integrator steps per interval,
   gyro points per interval, averaged, window, high-rate samples per interval,
   the estimator's RAM: sizeof(mhe)), then
   per sample "sample" and the hexadecimal words of the true state, the
   estimate and the status; exit status 0 when every iteration succeeded. */
#include "mhe.h"
#include "scenario.h"
#include "semihost.h"
#include "timing.h"

#define ESTIMATE_SAMPLES 80 /* 8 s */

static mhe estimator;
static scenario truth;

/* Set-point rate pulses (duT, duL). */
static void excitation(int sample, mhe_real* u)
{
    static const signed char trolley[ESTIMATE_SAMPLES / 5] = {0, 6, 0, -6, 0, 0, 0, 0, -4, 4, 0, 0, 3, 0, -3, 0};
    static const signed char cable[ESTIMATE_SAMPLES / 5] = {0, 0, -1, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 1, 0, 0};
    u[0] = (mhe_real)trolley[sample / 5];
    u[1] = (mhe_real)cable[sample / 5];
}

int main(void)
{
    mhe_real low[MHE_NY_LOW], high[MHE_HIGH_RATE], u[MHE_NC], peak;
    mhe_real config[6];
    int sample, i, failures = 0;
    config[0] = (mhe_real)(CRANE_MHE_STEPS * MHE_CALLS);
    config[1] = (mhe_real)MHE_POINTS;
    config[2] = (mhe_real)MHE_AVERAGE;
    config[3] = (mhe_real)MHE_N;
    config[4] = (mhe_real)MHE_HIGH_RATE;
    config[5] = (mhe_real)sizeof(mhe);
    semihost_write_words("config", config, (int)sizeof config);
    scenario_start(&truth, &estimator);
    for (sample = 0; sample < ESTIMATE_SAMPLES; ++sample) {
        mhe_real line[2 * MHE_NX + 1];
        int status;
        excitation(sample, u);
        if (!scenario_interval(&truth, u, high, &peak)) {
            semihost_write("the plant integration failed\n");
            semihost_exit(2);
        }
        scenario_low(&truth, low);
        status = mhe_push(&estimator, u, high, low);
        if (status == MHE_STATUS_OK) status = mhe_estimate(&estimator);
        timing_sample_done();
        if (status != MHE_STATUS_OK) ++failures;
        for (i = 0; i < MHE_NX; ++i) {
            line[i] = truth.x[i];
            line[MHE_NX + i] = estimator.estimate[i];
        }
        line[2 * MHE_NX] = (mhe_real)status;
        semihost_write_words("sample", line, (int)sizeof line);
    }
    timing_report();
    semihost_write(failures ? "failed\n" : "ok\n");
    semihost_exit(failures ? 1 : 0);
    return 0;
}
