/* Tests of the estimator (mhe.h), natively in double precision: the
   Gauss-Newton step of mhe_estimate (fold, low-rate samples, arrival cost,
   Riccati recursion) against the dense normal equations of the window's
   weighted residuals, whose Jacobian is taken by central differences of a
   re-simulation written here; and the failure paths, which must return
   their status and leave the window and the estimates as they were. Exits
   nonzero when a check fails. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mhe.h"
#include "scenario.h"

#define NX MHE_NX
#define NZ (MHE_NX + MHE_N * MHE_ND)
#define NR (NX + MHE_N * (MHE_ND + MHE_HIGH_RATE + MHE_NY_LOW) + MHE_NY_LOW) /* residuals of a full window */

static mhe estimator, before;
static scenario truth;
static crane_mhe_memory integrator;
static int failures;

static void expect(int ok, const char* what)
{
    printf("%s %s\n", ok ? "ok" : "FAIL", what);
    if (!ok) ++failures;
}

/* The weighted residuals of the window m at the unknowns z = (x0, w_0, ...),
   in mhe.h's cost: arrival, then per interval the disturbances, its gyro
   samples and the low-rate samples at its end; the low-rate samples at the
   start last. Returns the count, or -1 when the integrator failed. */
static int residuals(const mhe* m, const double* z, double* r)
{
    double x[NX];
    crane_mhe_real xs[NX], xe[NX], u[CRANE_MHE_NU], dx[NX * CRANE_MHE_NW], y[MHE_POINTS],
        dy[MHE_POINTS * CRANE_MHE_NW];
    int n = 0, k, i, j;
    for (i = 0; i < NX; ++i) {
        x[i] = z[i];
        r[n++] = (z[i] - m->arrival[i]) / mhe_sigma_arrival[i];
    }
    for (k = 0; k < m->count; ++k) {
        for (i = 0; i < NX; ++i) xs[i] = x[i];
        u[0] = m->u[k][0];
        u[1] = m->u[k][1];
        for (i = 0; i < MHE_ND; ++i) {
            u[MHE_NC + i] = z[NX + k * MHE_ND + i];
            r[n++] = u[MHE_NC + i] / mhe_sigma_w[i];
        }
        if (crane_mhe_integrate(&integrator, 0.1 * k, xs, u, 0, xe, dx, y, dy) != CRANE_MHE_STATUS_OK) return -1;
        for (j = 0; j < MHE_HIGH_RATE; ++j) r[n++] = (y[j] - m->high[k][j]) / mhe_sigma_gyro;
        for (i = 0; i < NX; ++i) x[i] = xe[i];
        for (i = 0; i < MHE_NY_LOW; ++i) r[n++] = (x[mhe_low_state[i]] - m->low[k + 1][i]) / mhe_sigma_low[i];
    }
    for (i = 0; i < MHE_NY_LOW; ++i) r[n++] = (z[mhe_low_state[i]] - m->low[0][i]) / mhe_sigma_low[i];
    return n;
}

/* The Gauss-Newton step -(J'J)^-1 J'r at z by dense Cholesky, J by central
   differences with step h. Returns 0 on a failure. */
static int dense_step(const mhe* m, const double* z, double* step)
{
    static double J[NR][NZ], plus[NR], minus[NR], r[NR], H[NZ][NZ];
    double zz[NZ], g[NZ];
    const int nz = NX + m->count * MHE_ND;
    int nr = 0, i, j, k;
    for (j = 0; j < nz; ++j) {
        const double h = 1e-6 * (1 + fabs(z[j]));
        for (i = 0; i < nz; ++i) zz[i] = z[i];
        zz[j] = z[j] + h;
        nr = residuals(m, zz, plus);
        zz[j] = z[j] - h;
        if (nr < 0 || residuals(m, zz, minus) != nr) return 0;
        for (i = 0; i < nr; ++i) J[i][j] = (plus[i] - minus[i]) / (2 * h);
    }
    if (residuals(m, z, r) != nr) return 0;
    for (i = 0; i < nz; ++i) {
        g[i] = 0;
        for (k = 0; k < nr; ++k) g[i] += J[k][i] * r[k];
        for (j = 0; j <= i; ++j) {
            H[i][j] = 0;
            for (k = 0; k < nr; ++k) H[i][j] += J[k][i] * J[k][j];
        }
    }
    for (j = 0; j < nz; ++j) {
        for (k = 0; k < j; ++k) H[j][j] -= H[j][k] * H[j][k];
        if (!(H[j][j] > 0)) return 0;
        H[j][j] = sqrt(H[j][j]);
        for (i = j + 1; i < nz; ++i) {
            for (k = 0; k < j; ++k) H[i][j] -= H[i][k] * H[j][k];
            H[i][j] /= H[j][j];
        }
    }
    for (i = 0; i < nz; ++i) {
        double sum = -g[i];
        for (k = 0; k < i; ++k) sum -= H[i][k] * step[k];
        step[i] = sum / H[i][i];
    }
    for (i = nz - 1; i >= 0; --i) {
        double sum = step[i];
        for (k = i + 1; k < nz; ++k) sum -= H[k][i] * step[k];
        step[i] = sum / H[i][i];
    }
    return 1;
}

/* Runs the scenario for samples intervals with the open-loop excitation of
   estimate.c's start (a trolley pulse), estimating after each. */
static void run_window(int samples)
{
    mhe_real high[MHE_HIGH_RATE], low[MHE_NY_LOW], u[MHE_NC], peak;
    int sample;
    scenario_start(&truth, &estimator);
    for (sample = 0; sample < samples; ++sample) {
        u[0] = (mhe_real)(sample >= 5 && sample < 10 ? 6 : 0);
        u[1] = (mhe_real)(sample >= 10 && sample < 15 ? -1 : 0);
        scenario_interval(&truth, u, high, &peak);
        scenario_low(&truth, low);
        mhe_push(&estimator, u, high, low);
        if (sample + 1 < samples) mhe_estimate(&estimator);
    }
}

static void check_step(void)
{
    double z[NZ], step[NZ], largest = 0, difference = 0;
    int i, k, ok;
    run_window(MHE_N + 4);
    before = estimator;
    for (i = 0; i < NX; ++i) z[i] = estimator.x0[i];
    for (k = 0; k < estimator.count; ++k)
        for (i = 0; i < MHE_ND; ++i) z[NX + k * MHE_ND + i] = estimator.w[k][i];
    crane_mhe_init(&integrator);
    ok = dense_step(&estimator, z, step) && mhe_estimate(&estimator) == MHE_STATUS_OK;
    for (i = 0; ok && i < NX + estimator.count * MHE_ND; ++i) {
        const double mine = i < NX ? estimator.x0[i] - before.x0[i]
                                   : estimator.w[(i - NX) / MHE_ND][(i - NX) % MHE_ND] -
                                         before.w[(i - NX) / MHE_ND][(i - NX) % MHE_ND];
        if (fabs(step[i]) > largest) largest = fabs(step[i]);
        if (fabs(mine - step[i]) > difference) difference = fabs(mine - step[i]);
    }
    printf("Gauss-Newton step: largest %.3g, largest difference from the dense normal equations %.3g\n", largest,
           difference);
    expect(ok && estimator.count == MHE_N && difference <= 1e-7 * largest,
           "mhe_estimate's step is the dense Gauss-Newton step of the full window's residuals");
}

static void check_failures(void)
{
    const mhe_real zero = 0;
    mhe_real high[MHE_HIGH_RATE], low[MHE_NY_LOW], u[MHE_NC] = {0, 0};
    int i;
    run_window(3);
    for (i = 0; i < MHE_HIGH_RATE; ++i) high[i] = 0;
    for (i = 0; i < MHE_NY_LOW; ++i) low[i] = estimator.low[estimator.count][i];
    before = estimator;
    high[7] = zero / zero;
    expect(mhe_push(&estimator, u, high, low) == MHE_STATUS_BAD_INPUT && estimator.count == before.count,
           "a NaN gyro sample returns MHE_STATUS_BAD_INPUT and appends nothing");
    high[7] = 0;
    low[2] = 1 / zero;
    expect(mhe_push(&estimator, u, high, low) == MHE_STATUS_BAD_INPUT && estimator.count == before.count,
           "an infinite low-rate sample returns MHE_STATUS_BAD_INPUT");
    /* A cable of zero length makes the model's 1/xL infinite. */
    estimator.x0[MHE_XL] = 0;
    before = estimator;
    expect(mhe_estimate(&estimator) == MHE_STATUS_INTEGRATOR && estimator.integrator_status != 0,
           "a zero cable length fails in the integrator: MHE_STATUS_INTEGRATOR");
    expect(memcmp(estimator.x0, before.x0, sizeof before.x0) == 0 &&
               memcmp(estimator.w, before.w, sizeof before.w) == 0 &&
               memcmp(estimator.estimate, before.estimate, sizeof before.estimate) == 0,
           "... and leaves the estimates as they were");
}

int main(void)
{
    check_step();
    check_failures();
    return failures ? 1 : 0;
}
