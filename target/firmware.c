/* Test and benchmark firmware: runs one generated integrator on the test
   vector built into flash (inputs and the native build's results, from
   tests/qemu/make_vectors.c.in), reports the results bit-exactly, the
   instruction count between markers and the stack high-water mark, and exits
   0 only if the results agree with the native build within the vector's
   tolerance. firmware_config.h names the integrator (TEST_ macros) and includes its vector. */
#include "counter.h"
#include "firmware_config.h"
#include "semihost.h"

unsigned long irkgen_stack_high_water(void);

static TEST_MEMORY memory;
static TEST_REAL x_end[TEST_NX];
static TEST_REAL dx_end[TEST_NX * TEST_NW];
#if TEST_NZ > 0
static TEST_REAL z_end[TEST_NZ];
static TEST_REAL dz_end[TEST_NZ * TEST_NW];
#endif

static TEST_REAL magnitude(TEST_REAL v)
{
    return v < 0 ? -v : v;
}

/* The larger of two differences; NaN when either is. */
static TEST_REAL larger(TEST_REAL a, TEST_REAL b)
{
    return a > b || a != a ? a : b;
}

/* max |a_i - b_i| / max(|b_i|, floor) over n values */
static TEST_REAL max_relative_difference(const TEST_REAL* a, const TEST_REAL* b, int n, TEST_REAL floor)
{
    TEST_REAL worst = 0;
    int i;
    for (i = 0; i < n; ++i) {
        TEST_REAL scale = magnitude(b[i]) > floor ? magnitude(b[i]) : floor;
        worst = larger(worst, magnitude(a[i] - b[i]) / scale);
    }
    return worst;
}

#if TEST_SENSITIVITIES || defined(TEST_ADJOINT)
/* ... relative to the largest |b_j|: sensitivities, whose structural zeros stay zero */
static TEST_REAL difference_to_largest(const TEST_REAL* a, const TEST_REAL* b, int n)
{
    TEST_REAL largest = 0;
    int i;
    for (i = 0; i < n; ++i)
        if (magnitude(b[i]) > largest) largest = magnitude(b[i]);
    return max_relative_difference(a, b, n, largest);
}
#endif

/* The bits of each value, exactly and without printf. */
static void write_reals(const char* label, const TEST_REAL* v, int n)
{
    semihost_write_words(label, v, n * (int)sizeof(TEST_REAL));
}

int main(void)
{
    int status, ok;
    unsigned long ticks;
    TEST_REAL error_x, error_dx = 0;

    semihost_write("firmware " TEST_NAME "\n");
    TEST_INIT(&memory);
#ifdef TEST_ADJOINT
    {   /* the seed of --sens adjoint */
        int i;
        for (i = 0; i < TEST_NX; ++i) memory.lambda[i] = test_lambda[i];
    }
#endif
    /* An empty region first: its count is the markers' own overhead. */
    irkgen_marker_begin();
    irkgen_marker_end();
    counter_start();
    irkgen_marker_begin();
#if TEST_NZ > 0
    status = TEST_INTEGRATE(&memory, test_t0, test_x0, test_z0, test_u, test_p, x_end, dx_end, z_end, dz_end);
#else
    status = TEST_INTEGRATE(&memory, test_t0, test_x0, test_u, test_p, x_end, dx_end);
#endif
    irkgen_marker_end();
    ticks = counter_read();
    semihost_write_count("status", (unsigned long)status);
    if (status != 0) return 1;
    write_reals("x", x_end, TEST_NX);
    write_reals("dx", dx_end, TEST_NX * TEST_NW);
#if TEST_NZ > 0
    write_reals("z", z_end, TEST_NZ);
    write_reals("dz", dz_end, TEST_NZ * TEST_NW);
#endif
#ifdef TEST_ADJOINT
    write_reals("adj", memory.adj, TEST_NW);
#endif
#ifdef TEST_HESSIAN
    write_reals("hess", memory.hess, TEST_HESS_SIZE);
#endif
    semihost_write_count("ticks", ticks);
    semihost_write_count("stack_bytes", irkgen_stack_high_water());

    error_x = max_relative_difference(x_end, test_expected_x, TEST_NX, (TEST_REAL)1e-30);
#if TEST_NZ > 0
    error_x = larger(error_x, max_relative_difference(z_end, test_expected_z, TEST_NZ, (TEST_REAL)1e-30));
#endif
#if TEST_SENSITIVITIES
    error_dx = difference_to_largest(dx_end, test_expected_dx, TEST_NX * TEST_NW);
#if TEST_NZ > 0
    error_dx = larger(error_dx, difference_to_largest(dz_end, test_expected_dz, TEST_NZ * TEST_NW));
#endif
#endif
#ifdef TEST_ADJOINT
    error_dx = larger(error_dx, difference_to_largest(memory.adj, test_expected_adj, TEST_NW));
#endif
#ifdef TEST_HESSIAN
    error_dx = larger(error_dx, difference_to_largest(memory.hess, test_expected_hess, TEST_HESS_SIZE));
#endif
    write_reals("error_x", &error_x, 1);
    write_reals("error_dx", &error_dx, 1);
    ok = error_x <= test_tolerance && error_dx <= test_tolerance;
    semihost_write(ok ? "agree\n" : "DISAGREE with the native build\n");
    return ok ? 0 : 1;
}
