/* Tests of the real-time iteration (nmpc.h): every failure returns its
   status and still writes a finite control, the previous plan's; and the
   condensed QP is the Gauss-Newton QP of the OCP, checked against central
   differences of the simulated trajectory: the gradient against the cost's
   derivative, the Hessian against J'WJ + R and the state-bound rows against
   the rows of J, with J = d x_{1..N} / d w by differences (double precision
   only). Exits nonzero when a check fails. */
#include <math.h>
#include <stdio.h>

#include "nmpc.h"

static nmpc controller;
static int failures;

static void expect(int ok, const char* what)
{
    printf("%s %s\n", ok ? "ok" : "FAIL", what);
    if (!ok) ++failures;
}

static int finite_controls(const nmpc_real* u)
{
    int i;
    for (i = 0; i < NMPC_NU; ++i)
        if (!(u[i] == u[i]) || u[i] - u[i] != 0) return 0;
    return 1;
}

#define NY (NMPC_N * NMPC_NX)

static double larger(double a, double b)
{
    return a > b ? a : b;
}

static double jacobian[NY][NMPC_NV]; /* d x_n[r] / d w_j at [(n-1)*NX + r][j] */
static double cost_derivative[NMPC_NV];

static double cost(const nmpc_real* xref)
{
    double sum = 0;
    int n, r;
    for (n = 1; n <= NMPC_N; ++n)
        for (r = 0; r < NMPC_NX; ++r) {
            const double e = controller.x[n * NMPC_NX + r] - xref[r];
            sum += 0.5 * (n == NMPC_N ? nmpc_weight_P : nmpc_weight_Q)[r] * e * e;
        }
    for (n = 0; n < NMPC_NV; ++n) sum += 0.5 * nmpc_weight_R[n % NMPC_NU] * controller.w[n] * controller.w[n];
    return sum;
}

/* Central differences with step h of the trajectory and of the cost. */
static void differences(const nmpc_real* x, const nmpc_real* xref, double h)
{
    static double minus[NY];
    int j, k;
    for (j = 0; j < NMPC_NV; ++j) {
        const nmpc_real saved = controller.w[j];
        double cost_minus;
        controller.w[j] = saved - h;
        nmpc_simulate(&controller, x);
        for (k = 0; k < NY; ++k) minus[k] = controller.x[NMPC_NX + k];
        cost_minus = cost(xref);
        controller.w[j] = saved + h;
        nmpc_simulate(&controller, x);
        for (k = 0; k < NY; ++k) jacobian[k][j] = (controller.x[NMPC_NX + k] - minus[k]) / (2 * h);
        cost_derivative[j] = (cost(xref) - cost_minus) / (2 * h);
        controller.w[j] = saved;
    }
}

static void check_condensing(const nmpc_real* x, const nmpc_real* xref)
{
    double gradient = 0, hessian = 0, rows = 0, scale = 0;
    int i, j, k, b;
    differences(x, xref, 1e-6);
    nmpc_simulate(&controller, x);
    nmpc_condense(&controller, xref);
    for (i = 0; i < NMPC_NV; ++i) {
        gradient = larger(gradient, fabs(cost_derivative[i] - controller.qp.g[i]));
        for (j = 0; j <= i; ++j) {
            double h = i == j ? nmpc_weight_R[i % NMPC_NU] : 0;
            for (k = 0; k < NY; ++k)
                h += (k / NMPC_NX == NMPC_N - 1 ? nmpc_weight_P : nmpc_weight_Q)[k % NMPC_NX] * jacobian[k][i] *
                     jacobian[k][j];
            hessian = larger(hessian, fabs(h - controller.qp.H[i * NMPC_NV + j]));
            scale = larger(scale, fabs(h));
        }
    }
    for (k = 0; k < NMPC_N; ++k)
        for (b = 0; b < NMPC_NBX; ++b) {
            const int state = b == 0 ? NMPC_UT : NMPC_PHI;
            for (j = 0; j < NMPC_NV; ++j)
                rows = larger(rows, fabs(jacobian[k * NMPC_NX + state][j] -
                                       controller.qp.A[(k * NMPC_NBX + b) * NMPC_NV + j]));
        }
    printf("against differences: gradient %.2g, Hessian %.2g (of %.2g), bound rows %.2g\n", gradient, hessian, scale,
           rows);
    expect(gradient < 1e-6, "the QP's gradient is the cost's derivative along the controls");
    expect(hessian < 1e-6 * scale, "the QP's Hessian is J'WJ + R");
    expect(rows < 1e-6, "the QP's bound rows are the rows of J of uT and phi");
}

int main(void)
{
    const nmpc_real zero = 0;
    nmpc_real x[NMPC_NX] = {0, 0, 0.7, 0, 0, 0, 0, 0};
    nmpc_real xref[NMPC_NX] = {1, 0, 0.5, 0, 0, 0, 0, 0};
    nmpc_real u[NMPC_NU], planned[NMPC_NU];
    static nmpc saved;
    int status, i;

    expect(nmpc_init(&controller) == NMPC_STATUS_OK, "the crane's sensitivities have nmpc_config.h's pattern");
    status = nmpc_rti(&controller, x, xref, u);
    expect(status == NMPC_STATUS_OK, "an RTI from rest succeeds");
    planned[0] = controller.w[0];
    planned[1] = controller.w[1];

    x[NMPC_PHI] = zero / zero;
    status = nmpc_rti(&controller, x, xref, u);
    expect(status == NMPC_STATUS_BAD_INPUT, "a NaN state returns NMPC_STATUS_BAD_INPUT");
    expect(finite_controls(u) && u[0] == planned[0] && u[1] == planned[1],
           "... and applies the previous plan's next control");

    /* The cable angle far beyond its bound cannot come back within one
       interval: the state bounds make the QP infeasible, which a QP without
       an iteration limit finds, ... */
    x[NMPC_PHI] = 0.5;
    saved = controller;
    controller.qp_iterations = QP_MAX_ITERATIONS;
    planned[0] = controller.w[0];
    planned[1] = controller.w[1];
    status = nmpc_rti(&controller, x, xref, u);
    expect(status == NMPC_STATUS_QP && controller.qp_status == QP_STATUS_INFEASIBLE,
           "an angle of 0.5 rad makes the QP infeasible: NMPC_STATUS_QP");
    expect(finite_controls(u) && u[0] == planned[0] && u[1] == planned[1], "... and applies the previous plan");
    /* ... while NMPC_QP_ITERATIONS ends the QP before: the controls move by
       its last iterate, within their bounds. */
    controller = saved;
    status = nmpc_rti(&controller, x, xref, u);
    expect(status == NMPC_STATUS_OK && controller.qp_status == QP_STATUS_MAX_ITERATIONS &&
               controller.solver.iterations == NMPC_QP_ITERATIONS,
           "with NMPC_QP_ITERATIONS, the QP stops at its limit: NMPC_STATUS_OK, QP_STATUS_MAX_ITERATIONS");
    expect(finite_controls(u) && fabs(u[0]) <= NMPC_DU_MAX && fabs(u[1]) <= NMPC_DU_MAX && u[0] != planned[0],
           "... and applies a new control within its bounds");

    /* A cable of zero length makes the model's 1/xL infinite. */
    x[NMPC_PHI] = 0;
    x[NMPC_XL] = 0;
    status = nmpc_rti(&controller, x, xref, u);
    expect(status == NMPC_STATUS_INTEGRATOR && controller.integrator_status != 0,
           "a zero cable length fails in the integrator: NMPC_STATUS_INTEGRATOR");
    expect(finite_controls(u), "... with a finite control");

    x[NMPC_XL] = 0.7;
    (void)nmpc_init(&controller);
    for (i = 0; i < NMPC_NV; ++i) controller.w[i] = (nmpc_real)(0.3 * sin(1.7 * i));
    if (sizeof(nmpc_real) == sizeof(double)) check_condensing(x, xref);
    return failures ? 1 : 0;
}
