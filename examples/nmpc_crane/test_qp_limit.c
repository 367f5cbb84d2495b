/* QP_STATUS_MAX_ITERATIONS: qp.c compiled with an iteration limit of 2 (see
   CMakeLists.txt) on a problem whose unconstrained minimum violates all its
   bounds, which takes at least QP_NV changes; the problem asks for more
   (max_iterations), which the build's limit caps. The result is the last
   iterate within the bounds. */
#include <stdio.h>

#include "qp.h"

static qp_problem problem;
static qp_solver solver;

int main(void)
{
    int i, status, ok, within = 1;
    for (i = 0; i < QP_NV; ++i) {
        problem.H[i * QP_NV + i] = 1;
        problem.g[i] = -10;
        problem.lb[i] = -1;
        problem.ub[i] = 1;
    }
    for (i = 0; i < QP_NA; ++i) {
        problem.lbA[i] = -QP_INFINITY;
        problem.ubA[i] = QP_INFINITY;
    }
    problem.max_iterations = 10;
    status = qp_solve(&solver, &problem);
    for (i = 0; i < QP_NV; ++i)
        if (!(solver.v[i] >= problem.lb[i] && solver.v[i] <= problem.ub[i])) within = 0;
    ok = status == QP_STATUS_MAX_ITERATIONS && solver.iterations == QP_MAX_ITERATIONS && within;
    printf("%s iteration limit %d: status %d after %d changes, %s the bounds\n", ok ? "ok" : "FAIL",
           QP_MAX_ITERATIONS, status, solver.iterations, within ? "within" : "outside");
    return ok ? 0 : 1;
}
