/* QP_STATUS_MAX_ITERATIONS: qp.c compiled with an iteration limit of 2 (see
   CMakeLists.txt) on a problem whose unconstrained minimum violates all its
   bounds, which takes at least QP_NV changes. */
#include <stdio.h>

#include "qp.h"

static qp_problem problem;
static qp_solver solver;

int main(void)
{
    int i, status;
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
    status = qp_solve(&solver, &problem);
    printf("%s iteration limit %d: status %d after %d changes\n", status == QP_STATUS_MAX_ITERATIONS ? "ok" : "FAIL",
           QP_MAX_ITERATIONS, status, solver.iterations);
    return status == QP_STATUS_MAX_ITERATIONS ? 0 : 1;
}
