/* Tests of the QP solver (qp.h) at the example's sizes and precision, each
   solution checked against the optimality conditions of the QP, not against
   the solver's own figures:
     stationarity   |H v + g - y_bounds - A' y_rows| <= tol (1 + |H| + |g|)
     primal         lb - tol <= v <= ub + tol, lbA - tol <= A v <= ubA + tol
     dual           y > 0 only at a lower side, y < 0 only at an upper side
                    (complementarity: a nonzero multiplier's side is active)
   on random strictly convex problems with bounds and general rows, some at
   the NMPC's condensed structure (lower block triangular rows), on
   degenerate ones (duplicated rows, a vertex with more active constraints
   than unknowns, equal bounds) and on infeasible, non-convex and non-finite
   ones, which must return their status. A solve stopped by its iteration
   limit (qp_problem.max_iterations) must return its last iterate within
   the bounds after exactly that many changes; the changes add the
   farthest violated constraint (in distance, not slack) first, with
   qp_problem.rows_first the violated rows before the bounds. Prints one line per group and exits
   nonzero on the first failure. */
#include <math.h>
#include <stdio.h>

#include "qp.h"

#define NV QP_NV
#define NA QP_NA

static qp_problem problem;
static qp_solver solver;
static unsigned long seed = 12345;
static double point[NV]; /* a point that random_problem's constraints admit */
static int failures;

/* Uniform in [-1, 1) from a 32-bit linear congruential generator. */
static double uniform(void)
{
    seed = (seed * 1103515245UL + 12345UL) & 0xffffffffUL;
    return (double)(seed >> 8) / 8388608.0 - 1.0;
}

static double tolerance(void)
{
    return sizeof(QP_REAL) == sizeof(float) ? 2e-3 : 1e-8;
}

/* H = M'M / NV + shift I, g, A random; bounds around a random point so that
   some are active at the solution and the problem is feasible. */
static void random_problem(double shift, int structured, double bound_scale)
{
    double M[NV][NV];
    int i, j, k;
    for (i = 0; i < NV; ++i)
        for (j = 0; j < NV; ++j) M[i][j] = uniform();
    for (i = 0; i < NV; ++i)
        for (j = 0; j < NV; ++j) {
            double sum = i == j ? shift : 0;
            for (k = 0; k < NV; ++k) sum += M[k][i] * M[k][j] / NV;
            problem.H[i * NV + j] = (QP_REAL)sum;
        }
    for (i = 0; i < NV; ++i) {
        point[i] = 0.5 * uniform();
        problem.g[i] = (QP_REAL)(3 * uniform());
        problem.lb[i] = (QP_REAL)(point[i] - bound_scale * (0.1 + fabs(uniform())));
        problem.ub[i] = (QP_REAL)(point[i] + bound_scale * (0.1 + fabs(uniform())));
    }
    for (i = 0; i < NA; ++i) {
        double value = 0;
        for (j = 0; j < NV; ++j) {
            /* The NMPC's rows: node i/2 depends on the controls up to it. */
            const double a = structured && j >= 2 * (i / 2 + 1) ? 0 : uniform();
            problem.A[i * NV + j] = (QP_REAL)a;
            value += a * point[j];
        }
        problem.lbA[i] = (QP_REAL)(value - bound_scale * (0.05 + fabs(uniform())));
        problem.ubA[i] = (QP_REAL)(value + bound_scale * (0.05 + fabs(uniform())));
    }
}

static double max_abs(const QP_REAL* v, int n)
{
    double m = 0;
    int i;
    for (i = 0; i < n; ++i)
        if (fabs((double)v[i]) > m) m = fabs((double)v[i]);
    return m;
}

/* The optimality conditions at solver.v with solver.multiplier; returns the
   number of constraints active at the solution. */
static int check_optimal(const char* name)
{
    const double tol = tolerance();
    const double scale = 1 + max_abs(problem.H, NV * NV) + max_abs(problem.g, NV);
    double residual[NV];
    int i, j, active = 0, ok = 1;
    for (i = 0; i < NV; ++i) {
        residual[i] = (double)problem.g[i] - (double)solver.multiplier[i];
        for (j = 0; j < NV; ++j) residual[i] += (double)problem.H[i * NV + j] * (double)solver.v[j];
    }
    for (i = 0; i < NA; ++i)
        for (j = 0; j < NV; ++j) residual[j] -= (double)problem.A[i * NV + j] * (double)solver.multiplier[NV + i];
    for (i = 0; i < NV; ++i)
        if (fabs(residual[i]) > tol * scale) {
            printf("FAIL %s: stationarity residual %g in row %d\n", name, residual[i], i);
            ok = 0;
        }
    for (i = 0; i < NV + NA; ++i) {
        double value = 0, lower, upper, y = (double)solver.multiplier[i];
        if (i < NV) {
            value = (double)solver.v[i];
            lower = (double)problem.lb[i];
            upper = (double)problem.ub[i];
        } else {
            for (j = 0; j < NV; ++j) value += (double)problem.A[(i - NV) * NV + j] * (double)solver.v[j];
            lower = (double)problem.lbA[i - NV];
            upper = (double)problem.ubA[i - NV];
        }
        if (value < lower - tol * (1 + fabs(lower)) || value > upper + tol * (1 + fabs(upper))) {
            printf("FAIL %s: constraint %d at %g outside [%g, %g]\n", name, i, value, lower, upper);
            ok = 0;
        }
        if ((y > 0 && fabs(value - lower) > tol * (1 + fabs(lower))) ||
            (y < 0 && fabs(value - upper) > tol * (1 + fabs(upper)))) {
            printf("FAIL %s: multiplier %g of constraint %d, which is not at that side (%g in [%g, %g])\n", name, y,
                   i, value, lower, upper);
            ok = 0;
        }
        if (y != 0) ++active;
    }
    if (!ok) ++failures;
    return active;
}

/* Returns 1 when the status is the expected one. */
static int expect_status(const char* name, int expected)
{
    const int status = qp_solve(&solver, &problem);
    if (status != expected) {
        printf("FAIL %s: status %d, expected %d\n", name, status, expected);
        ++failures;
        return 0;
    }
    printf("ok %s: status %d, %d active-set changes\n", name, status, solver.iterations);
    return 1;
}

/* preferred: 0 none, 1 random constraints preferred, 2 the active set of
   the problem solved just before (a warm start from a different problem). */
static void random_group(const char* name, int count, double shift, int structured, double bound_scale,
                         int preferred)
{
    int n, c, most_active = 0, most_iterations = 0, solved = 0;
    for (n = 0; n < count; ++n) {
        int status, active;
        random_problem(shift, structured, bound_scale);
        for (c = 0; c < QP_NC; ++c)
            problem.preferred[c] = (unsigned char)(preferred == 1 ? uniform() > 0.5 : preferred == 2 && solver.is_active[c]);
        status = qp_solve(&solver, &problem);
        if (status != QP_STATUS_OK) {
            printf("FAIL %s: problem %d returned status %d\n", name, n, status);
            ++failures;
            continue;
        }
        ++solved;
        active = check_optimal(name);
        if (active > most_active) most_active = active;
        if (solver.iterations > most_iterations) most_iterations = solver.iterations;
    }
    printf("ok %s: %d of %d optimal, up to %d active constraints, up to %d active-set changes\n", name, solved,
           count, most_active, most_iterations);
}

static void unconstrained(void)
{
    int i;
    random_problem(1, 0, 1);
    for (i = 0; i < QP_NC; ++i) problem.preferred[i] = 0;
    for (i = 0; i < NV; ++i) {
        problem.lb[i] = -QP_INFINITY;
        problem.ub[i] = QP_INFINITY;
    }
    for (i = 0; i < NA; ++i) {
        problem.lbA[i] = -QP_INFINITY;
        problem.ubA[i] = QP_INFINITY;
    }
    if (expect_status("unconstrained", QP_STATUS_OK) && check_optimal("unconstrained") != 0) {
        printf("FAIL unconstrained: a multiplier of an absent constraint is nonzero\n");
        ++failures;
    }
}

/* Duplicated rows, rows equal to bounds, and equal bounds: the solver must
   not add a constraint that depends on the active ones. */
static void degenerate(void)
{
    int i, j;
    random_problem(0.5, 0, 0.2);
    for (j = 0; j < NV; ++j) {
        problem.A[1 * NV + j] = problem.A[0 * NV + j];         /* row 1 = row 0 */
        problem.A[2 * NV + j] = (QP_REAL)(j == 3 ? 1 : 0);     /* row 2 = v[3] */
    }
    problem.lbA[1] = problem.lbA[0];
    problem.ubA[1] = problem.ubA[0];
    problem.lbA[2] = problem.lb[3];
    problem.ubA[2] = problem.ub[3];
    problem.lb[5] = problem.ub[5] = (QP_REAL)point[5]; /* an equality through its bounds, kept feasible */
    problem.g[3] = (QP_REAL)50;                    /* pushes v[3] to its lower bound: two constraints there */
    if (expect_status("degenerate", QP_STATUS_OK)) check_optimal("degenerate");
    /* The same with the duplicated rows and the equality preferred. */
    for (i = 0; i < QP_NC; ++i) problem.preferred[i] = 0;
    for (i = 0; i < 2; ++i) {
        problem.preferred[2 * (NV + 0) + i] = problem.preferred[2 * (NV + 1) + i] = 1;
        problem.preferred[2 * (NV + 2) + i] = problem.preferred[2 * 5 + i] = 1;
    }
    if (expect_status("degenerate, dependent constraints preferred", QP_STATUS_OK))
        check_optimal("degenerate, dependent constraints preferred");
    for (i = 0; i < QP_NC; ++i) problem.preferred[i] = 0;
    /* More constraints active at the vertex than unknowns: every general row
       through the same point as the bounds. */
    random_problem(0.5, 0, 1);
    for (i = 0; i < NV; ++i) {
        problem.lb[i] = 0;
        problem.ub[i] = 1;
        problem.g[i] = (QP_REAL)(10 + i);
    }
    for (i = 0; i < NA; ++i) {
        for (j = 0; j < NV; ++j) problem.A[i * NV + j] = (QP_REAL)(0.5 + 0.5 * fabs(uniform()));
        problem.lbA[i] = 0;
        problem.ubA[i] = QP_INFINITY;
    }
    if (expect_status("degenerate vertex", QP_STATUS_OK)) check_optimal("degenerate vertex");
}

/* The run-time iteration limit on random problems, rows first: every limit
   below the changes a solve needs returns QP_STATUS_MAX_ITERATIONS after
   exactly that many with v within the bounds; a limit at the changes needed
   returns the solution itself. */
static void iteration_limit(void)
{
    static QP_REAL solution[NV];
    int n, limit, i, status, checked = 0, ok = 1;
    for (n = 0; n < 20; ++n) {
        int needed;
        random_problem(0.1, 1, 0.05);
        for (i = 0; i < QP_NC; ++i) problem.preferred[i] = 0;
        problem.max_iterations = 0;
        problem.rows_first = 1;
        status = qp_solve(&solver, &problem);
        if (status != QP_STATUS_OK) {
            printf("FAIL iteration limit: problem %d returned status %d without a limit\n", n, status);
            ok = 0;
            continue;
        }
        check_optimal("rows first, no limit");
        needed = solver.iterations;
        for (i = 0; i < NV; ++i) solution[i] = solver.v[i];
        for (limit = 1; limit <= needed; ++limit) {
            int expected;
            problem.max_iterations = limit;
            status = qp_solve(&solver, &problem);
            expected = limit < needed ? QP_STATUS_MAX_ITERATIONS : QP_STATUS_OK;
            if (status != expected || solver.iterations != limit) {
                printf("FAIL iteration limit %d of %d: status %d after %d changes\n", limit, needed, status,
                       solver.iterations);
                ok = 0;
            }
            for (i = 0; i < NV; ++i)
                if (limit < needed ? !(solver.v[i] >= problem.lb[i] && solver.v[i] <= problem.ub[i])
                                   : solver.v[i] != solution[i]) {
                    printf("FAIL iteration limit %d of %d: v[%d] = %g\n", limit, needed, i, (double)solver.v[i]);
                    ok = 0;
                }
            ++checked;
        }
    }
    problem.max_iterations = 0;
    problem.rows_first = 0;
    if (!ok) ++failures;
    printf("%s iteration limit: %d limited solves\n", ok ? "ok" : "FAIL", checked);
}

/* The order of the changes: at v = -H^-1 g = (10, ..., 10), every bound
   |v| <= 3 (distance 7) and the rows 1000 v0 <= 5000 (slack 5000, distance
   5) and v1 <= 1 (slack 9, distance 9) are violated. The first change adds
   the second row, the farthest; the second the first row with rows_first,
   otherwise the bound of v0 (the first of the farthest, v1 now being 1). */
static void change_order(void)
{
    int i, j, rows_first, ok;
    for (i = 0; i < NV; ++i) {
        for (j = 0; j < NV; ++j) problem.H[i * NV + j] = (QP_REAL)(i == j);
        problem.g[i] = -10;
        problem.lb[i] = -3;
        problem.ub[i] = 3;
    }
    for (i = 0; i < NA; ++i) {
        for (j = 0; j < NV; ++j) problem.A[i * NV + j] = 0;
        problem.lbA[i] = -QP_INFINITY;
        problem.ubA[i] = QP_INFINITY;
    }
    for (i = 0; i < QP_NC; ++i) problem.preferred[i] = 0;
    problem.A[0 * NV + 0] = 1000;
    problem.ubA[0] = 5000;
    problem.A[1 * NV + 1] = 1;
    problem.ubA[1] = 1;
    problem.max_iterations = 2;
    for (rows_first = 0; rows_first < 2; ++rows_first) {
        const int second = rows_first ? 2 * (NV + 0) + 1 : 1;
        problem.rows_first = (unsigned char)rows_first;
        ok = qp_solve(&solver, &problem) == QP_STATUS_MAX_ITERATIONS && solver.active_count == 2 &&
             solver.active[0] == 2 * (NV + 1) + 1 && solver.active[1] == second;
        if (!ok) ++failures;
        printf("%s change order, rows_first %d: the farthest first (added %d, %d; expected %d, %d)\n",
               ok ? "ok" : "FAIL", rows_first, solver.active[0], solver.active[1], 2 * (NV + 1) + 1, second);
    }
    problem.max_iterations = 0;
    problem.rows_first = 0;
}

static void infeasible(void)
{
    int j;
    random_problem(1, 0, 1);
    problem.lb[4] = (QP_REAL)1;
    problem.ub[4] = (QP_REAL)0.5;
    expect_status("lb > ub", QP_STATUS_INFEASIBLE);
    /* Two rows that cannot both hold: v0 + v1 >= 5 and v0 + v1 <= 1. */
    random_problem(1, 0, 1);
    for (j = 0; j < NV; ++j) {
        problem.A[0 * NV + j] = problem.A[1 * NV + j] = (QP_REAL)(j < 2 ? 1 : 0);
    }
    problem.lbA[0] = 5;
    problem.ubA[0] = QP_INFINITY;
    problem.lbA[1] = -QP_INFINITY;
    problem.ubA[1] = 1;
    expect_status("contradicting rows", QP_STATUS_INFEASIBLE);
    /* A row outside the box: v0 + ... + v3 >= 10 with |v| <= 1. */
    random_problem(1, 0, 1);
    for (j = 0; j < NV; ++j) {
        problem.lb[j] = -1;
        problem.ub[j] = 1;
        problem.A[0 * NV + j] = (QP_REAL)(j < 4 ? 1 : 0);
    }
    problem.lbA[0] = 10;
    problem.ubA[0] = QP_INFINITY;
    expect_status("row outside the box", QP_STATUS_INFEASIBLE);
}

static void bad_input(void)
{
    const QP_REAL zero = 0;
    random_problem(1, 0, 1);
    problem.H[0] = -1; /* indefinite */
    problem.H[1] = problem.H[NV] = 0;
    expect_status("indefinite H", QP_STATUS_NOT_CONVEX);
    random_problem(1, 0, 1);
    problem.H[5 * NV + 2] = zero / zero;
    expect_status("NaN in H's lower triangle", QP_STATUS_BAD_INPUT);
    random_problem(1, 0, 1);
    problem.H[2 * NV + 5] = zero / zero;
    expect_status("NaN in H's upper triangle, which is not read", QP_STATUS_OK);
    random_problem(1, 0, 1);
    problem.H[4 * NV + 4] = 1 / zero;
    expect_status("infinity on H's diagonal", QP_STATUS_BAD_INPUT);
    random_problem(1, 0, 1);
    problem.H[6 * NV + 1] = 1 / zero;
    expect_status("infinity in H's lower triangle", QP_STATUS_BAD_INPUT);
    random_problem(1, 0, 1);
    problem.g[7] = zero / zero;
    expect_status("NaN in g", QP_STATUS_BAD_INPUT);
    random_problem(1, 0, 1);
    problem.A[3 * NV + 2] = 1 / zero;
    expect_status("infinity in A", QP_STATUS_BAD_INPUT);
    random_problem(1, 0, 1);
    problem.ubA[2] = zero / zero;
    expect_status("NaN bound", QP_STATUS_BAD_INPUT);
    problem.lb[0] = 1;
    problem.ub[0] = -1;
    expect_status("NaN bound beside contradicting bounds", QP_STATUS_BAD_INPUT);
}

int main(void)
{
    random_group("random, well conditioned", 200, 1, 0, 1, 0);
    random_group("random, tight bounds", 200, 0.1, 0, 0.05, 0);
    random_group("random, condensed NMPC structure", 200, 0.01, 1, 0.2, 0);
    random_group("random, random constraints preferred", 200, 0.1, 1, 0.05, 1);
    random_group("random, the previous problem's active set preferred", 200, 0.1, 1, 0.05, 2);
    unconstrained();
    iteration_limit();
    change_order();
    degenerate();
    infeasible();
    bad_input();
    if (failures) printf("%d FAILURES\n", failures);
    return failures ? 1 : 0;
}
