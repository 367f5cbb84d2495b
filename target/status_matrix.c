/* The status matrix (docs/GENERATED_CODE.md, "Compiler flags"): every status
   scenario of the generated code, in one program that tests/contract/
   flag_matrix.py builds with each optimisation flag set, natively (semihost.c
   built with IRKGEN_HOSTED) and as firmware under QEMU, and compares with the
   -O2 build: the same status everywhere, results within the tolerance.
   Prints "<scenario> status <n>" and, on success, the bits of the results;
   the crane gl4 call sits between the instruction-count markers.
   Build with STATUS_MATRIX_SINGLE for the single-precision integrators. */
#include "counter.h"
#include "semihost.h"
#include "st_coupled_lu_integrator.h"
#include "st_coupled_qr_integrator.h"
#include "st_crane_erk4_integrator.h"
#include "st_crane_gl4_integrator.h"
#include "st_crane_hess_integrator.h"
#include "st_no_z_integrator.h"
#include "st_pendulum_integrator.h"
#include "st_smooth_out_integrator.h"
#include "st_vanderpol_integrator.h"

typedef st_crane_gl4_real real;

#ifdef STATUS_MATRIX_SINGLE
#define HUGE_INPUT 1e30f /* the product of two of them overflows */
#else
#define HUGE_INPUT 1e300
#endif

/* Caller-owned memory and outputs, static as in firmware. */
static union {
    st_crane_gl4_memory crane_gl4;
    st_crane_erk4_memory crane_erk4;
    st_coupled_lu_memory coupled_lu;
    st_coupled_qr_memory coupled_qr;
    st_vanderpol_memory vanderpol;
    st_pendulum_memory pendulum;
    st_no_z_memory no_z;
    st_smooth_out_memory smooth_out;
    st_crane_hess_memory crane_hess;
} mem;
static real x[ST_CRANE_GL4_NX], dx[ST_CRANE_GL4_NX * ST_CRANE_GL4_NW];
static real z[ST_PENDULUM_NZ], dz[ST_PENDULUM_NZ * ST_PENDULUM_NW];
static real y[ST_SMOOTH_OUT_bad_POINTS * ST_SMOOTH_OUT_bad_NY];
static real dy[ST_SMOOTH_OUT_bad_POINTS * ST_SMOOTH_OUT_bad_NY * ST_SMOOTH_OUT_NW];

static const real crane_x0[ST_CRANE_GL4_NX] = {0.5, 0.1, 0.7, -0.1, 0.5, -0.07, 0.2, -0.3};
static const real crane_u[ST_CRANE_GL4_NU] = {0.1, -0.2};

/* "<scenario> <field> ...": the status, or the bits of n results on success */
static void report(const char* scenario, const char* field, int status, const real* v, int n)
{
    if (v != 0 && status != 0) return;
    semihost_write(scenario);
    if (v == 0)
        semihost_write_count(field, (unsigned long)status);
    else
        semihost_write_words(field, v, n * (int)sizeof(real));
}

static void report_ode(const char* scenario, int status, int nx, int nw)
{
    report(scenario, " status", status, 0, 0);
    report(scenario, " x", status, x, nx);
    report(scenario, " dx", status, dx, nx * nw);
}

static void crane_gl4(const char* scenario, real t0, const real* x0, const real* u)
{
    int status;
    irkgen_marker_begin();
    status = st_crane_gl4_integrate(&mem.crane_gl4, t0, x0, u, 0, x, dx);
    irkgen_marker_end();
    report_ode(scenario, status, ST_CRANE_GL4_NX, ST_CRANE_GL4_NW);
}

static void crane_inputs(void)
{
    real x0[ST_CRANE_GL4_NX], u[ST_CRANE_GL4_NU];
    volatile real zero = 0; /* NaN and infinity computed at run time, whatever the flags */
    int i;
    /* An empty region first: its count is the markers' own overhead. */
    irkgen_marker_begin();
    irkgen_marker_end();
    crane_gl4("crane_gl4.nominal", 0, crane_x0, crane_u);
    for (i = 0; i < ST_CRANE_GL4_NX; ++i) x0[i] = crane_x0[i];
    for (i = 0; i < ST_CRANE_GL4_NU; ++i) u[i] = crane_u[i];
    x0[2] = zero / zero;
    crane_gl4("crane_gl4.nan_x0", 0, x0, u);
    x0[2] = crane_x0[2];
    u[1] = -1 / zero;
    crane_gl4("crane_gl4.minus_inf_u", 0, x0, u);
    u[1] = crane_u[1];
    crane_gl4("crane_gl4.nan_t0", zero / zero, x0, u);
    /* the cable's speed and angular rate: their product in der(omega) overflows */
    x0[3] = HUGE_INPUT;
    x0[5] = HUGE_INPUT;
    crane_gl4("crane_gl4.huge", 0, x0, u);
}

static void crane_erk4(void)
{
    real x0[ST_CRANE_ERK4_NX];
    int i;
    for (i = 0; i < ST_CRANE_ERK4_NX; ++i) x0[i] = crane_x0[i];
    report_ode("crane_erk4.nominal", st_crane_erk4_integrate(&mem.crane_erk4, 0, x0, crane_u, 0, x, dx),
               ST_CRANE_ERK4_NX, ST_CRANE_ERK4_NW);
    /* 1/xL with xL = 0: the model itself divides by zero */
    x0[2] = 0;
    x0[3] = 0;
    report_ode("crane_erk4.zero_cable", st_crane_erk4_integrate(&mem.crane_erk4, 0, x0, crane_u, 0, x, dx),
               ST_CRANE_ERK4_NX, ST_CRANE_ERK4_NW);
}

/* gl2, h = 1/8: I - h/2 [k c; c k] is zero at k = 16, c = 0 (LU pivot search, QR
   reflection), in every rounding: h/2 k = 1 exactly. (At h = 0.1 and k = 20, a fused
   multiply-add leaves 1 - 0.05f*20 = 1.5e-8 instead of 0: a matrix singular only in
   exact arithmetic need not be singular in floating point.) */
static void coupled(void)
{
    static const real x0[2] = {1, 0.5}, stable[2] = {-3, 0.5}, singular[2] = {16, 0};
    report_ode("coupled_lu.stable", st_coupled_lu_integrate(&mem.coupled_lu, 0, x0, 0, stable, x, dx), 2, 4);
    report_ode("coupled_lu.singular", st_coupled_lu_integrate(&mem.coupled_lu, 0, x0, 0, singular, x, dx), 2, 4);
    report_ode("coupled_qr.stable", st_coupled_qr_integrate(&mem.coupled_qr, 0, x0, 0, stable, x, dx), 2, 4);
    report_ode("coupled_qr.singular", st_coupled_qr_integrate(&mem.coupled_qr, 0, x0, 0, singular, x, dx), 2, 4);
}

/* The stiff Van der Pol over 5 s in 50 gl4 steps: the Newton iterations diverge */
static void vanderpol(void)
{
    static const real x0[2] = {2, 0};
    report_ode("vanderpol.diverging", st_vanderpol_integrate(&mem.vanderpol, 0, x0, 0, 0, x, dx), 2, 2);
}

static void report_dae(const char* scenario, int status, int nx, int nz, int nw)
{
    report_ode(scenario, status, nx, nw);
    report(scenario, " z", status, z, nz);
    report(scenario, " dz", status, dz, nz * nw);
}

static void pendulum(void)
{
    static const real x0[6] = {1, -5, 1, 0.1, -0.5, 0.1}, u[1] = {0};
    real z0[5] = {-1.5, -0.3, -0.3, -3, 19};
    volatile real zero = 0;
    report_dae("pendulum.nominal", st_pendulum_integrate(&mem.pendulum, 0, x0, z0, u, 0, x, dx, z, dz), 6, 5,
               ST_PENDULUM_NW);
    z0[3] = zero / zero; /* only a guess, but a NaN guess is a broken caller */
    report_dae("pendulum.nan_z0", st_pendulum_integrate(&mem.pendulum, 0, x0, z0, u, 0, x, dx, z, dz), 6, 5,
               ST_PENDULUM_NW);
}

/* 0 = w^2 + 1: dg/dw = 2w vanishes at w = 0; from w = 0.7 no iteration reaches a root */
static void no_consistent_z(void)
{
    static const real x0[1] = {1}, singular[1] = {0}, guess[1] = {0.7};
    report_dae("no_z.singular", st_no_z_integrate(&mem.no_z, 0, x0, singular, 0, 0, x, dx, z, dz), 1, 1, 1);
    report_dae("no_z.inconsistent", st_no_z_integrate(&mem.no_z, 0, x0, guess, 0, 0, x, dx, z, dz), 1, 1, 1);
}

/* The output group sqrt(x1 - 10) is NaN at every point */
static void nan_output(void)
{
    static const real x0[3] = {0.8, -0.3, 0.1}, u[1] = {0.5}, p[1] = {2};
    int status = st_smooth_out_integrate(&mem.smooth_out, 0, x0, u, p, x, dx, y, dy);
    report_ode("smooth_out.nan_output", status, 3, ST_SMOOTH_OUT_NW);
}

/* --sens adjoint --hessian: the sweep's adj and hess, and a NaN seed */
static void crane_hessian(void)
{
    volatile real zero = 0;
    int i, status;
    for (i = 0; i < ST_CRANE_HESS_NX; ++i) mem.crane_hess.lambda[i] = (real)1 / (real)(1 + i);
    status = st_crane_hess_integrate(&mem.crane_hess, 0, crane_x0, crane_u, 0, x, dx);
    report_ode("crane_hess.nominal", status, ST_CRANE_HESS_NX, ST_CRANE_HESS_NW);
    report("crane_hess.nominal", " adj", status, mem.crane_hess.adj, ST_CRANE_HESS_NW);
    report("crane_hess.nominal", " hess", status, mem.crane_hess.hess, ST_CRANE_HESS_HESS_SIZE);
    mem.crane_hess.lambda[3] = zero / zero;
    report_ode("crane_hess.nan_seed", st_crane_hess_integrate(&mem.crane_hess, 0, crane_x0, crane_u, 0, x, dx),
               ST_CRANE_HESS_NX, ST_CRANE_HESS_NW);
}

int main(void)
{
    semihost_write("status matrix\n");
    crane_inputs();
    crane_erk4();
    coupled();
    vanderpol();
    pendulum();
    no_consistent_z();
    nan_output();
    crane_hessian();
    semihost_write("done\n");
    return 0;
}
