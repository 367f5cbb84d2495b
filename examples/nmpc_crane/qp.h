/* Dense strictly convex QP solver for small problems with sizes fixed at build
   time (C89, no allocation, no recursion):

     minimise    1/2 v'Hv + g'v       over v in R^QP_NV
     subject to  lb  <= v   <= ub     (bounds)
                 lbA <= A v <= ubA    (QP_NA general rows, A row-major)

   The method is the dual active-set method of Goldfarb and Idnani (Math.
   Programming 27, 1983): start at the unconstrained minimum -H^-1 g, add the
   most violated constraint (the preferred ones first: a warm start; the
   violation measured as the distance to the constraint's hyperplane, so that
   a row's scaling does not decide), drop constraints whose multiplier would
   turn negative. It works in the range
   space of the active normals N: with the Cholesky factor H = L L', it keeps
   V = L^-1 N and the triangular R with R'R = V'V (a column appended per
   added constraint, Givens rotations of R per dropped one), so that every
   step is two triangular solves with L and O(q QP_NV) more for q active
   constraints, after the one Cholesky. A bound at or beyond +-QP_INFINITY is
   absent.

   The including project supplies qp_config.h with QP_REAL (float or double),
   QP_NV, QP_NA and QP_SQRT (sqrt or sqrtf). */
#ifndef QP_H
#define QP_H

#include "qp_config.h"

#define QP_INFINITY ((QP_REAL)1e30)
/* Constraints: 2 per bound pair, 2 per general row (lower and upper side). */
#define QP_NC (2 * (QP_NV + QP_NA))
/* Every active-set change adds or drops one constraint; a solve that needs
   more changes than this, or than its problem's max_iterations, returns
   QP_STATUS_MAX_ITERATIONS (the bound on a solve's time). qp_config.h may
   set its own. */
#ifndef QP_MAX_ITERATIONS
#define QP_MAX_ITERATIONS (4 * QP_NC)
#endif

/* Status codes of qp_solve. */
#define QP_STATUS_OK 0
#define QP_STATUS_INFEASIBLE 1     /* the constraints admit no point: the violated one is in qp_solver.blocking */
#define QP_STATUS_MAX_ITERATIONS 2 /* the iteration limit reached: qp_solver.v is the last iterate within the bounds (qp_solve) */
#define QP_STATUS_NOT_CONVEX 3     /* H is not numerically positive definite (a Cholesky pivot <= 0) */
#define QP_STATUS_BAD_INPUT 4      /* a NaN in H, g or a bound, or an infinite value in H, g or A (or values whose sum overflows); g and A are checked after H's factorisation */

typedef struct qp_problem_ {
    QP_REAL H[QP_NV * QP_NV]; /* symmetric, row-major; only the lower triangle is read */
    QP_REAL g[QP_NV];
    QP_REAL lb[QP_NV];
    QP_REAL ub[QP_NV];
    QP_REAL A[QP_NA * QP_NV]; /* A[i*QP_NV + j] */
    QP_REAL lbA[QP_NA];
    QP_REAL ubA[QP_NA];
    /* Constraints (2*row + side, rows: the bounds, then A) to add first when
       they are violated, e.g. the active set of the previous problem of a
       sequence: any order of adding violated constraints keeps the method
       exact, and a good guess saves the active-set changes of constraints
       that are added and dropped again. All zero: most violated first. */
    unsigned char preferred[QP_NC];
    /* Active-set changes allowed (a deadline's share); 0, or more than
       QP_MAX_ITERATIONS: QP_MAX_ITERATIONS. */
    int max_iterations;
    /* Nonzero: add violated general rows before violated bounds (after the
       preferred constraints). For solves that may stop at max_iterations:
       their iterate is clipped into the bounds, which no row can be, so the
       changes the limit allows go to the constraints clipping cannot keep.
       Zero: the farthest violated constraint first, which usually needs
       fewer changes to the minimiser. */
    unsigned char rows_first;
} qp_problem;

typedef struct qp_solver_ {
    /* Results. */
    QP_REAL v[QP_NV];               /* the minimiser */
    QP_REAL multiplier[QP_NV + QP_NA]; /* y with H v + g = y[0..NV) + A' y[NV..): > 0 at a lower side, < 0 at an upper side */
    int iterations;                 /* active-set changes of the last solve */
    int active_count;               /* constraints active at the solution */
    int blocking;                   /* QP_STATUS_INFEASIBLE: the constraint that could not be added (2*row + side) */
    /* Workspace. */
    QP_REAL L[QP_NV * QP_NV];       /* Cholesky factor of H, lower triangular, row-major */
    QP_REAL V[QP_NV * QP_NV];       /* column k = L^-1 n_k for active constraint k: V[k*QP_NV + i] */
    QP_REAL R[QP_NV * QP_NV];       /* upper triangular, R'R = V'V, column k for active constraint k: R[i*QP_NV + k] */
    QP_REAL R_diagonal_inverse[QP_NV]; /* 1 / R[k][k] */
    QP_REAL Av[QP_NA];              /* A v at the current v */
    QP_REAL diagonal_inverse[QP_NV]; /* 1 / L[i][i] */
    QP_REAL y[QP_NV];               /* L^-1 n of the constraint being added */
    QP_REAL d[QP_NV];               /* R^-T V'y: the new column of R above its diagonal */
    QP_REAL e_norm;                 /* |y - V R^-1 d|: the new column's diagonal */
    QP_REAL z[QP_NV];               /* primal step direction */
    QP_REAL r[QP_NV + 1];           /* dual step direction of the active multipliers */
    QP_REAL u[QP_NV + 1];           /* active multipliers, the candidate's last */
    int active[QP_NV + 1];          /* constraint index (2*row + side) of each active constraint */
    QP_REAL b[QP_NC];               /* right-hand side of each constraint n'v >= b */
    QP_REAL lowest[QP_NV + QP_NA];  /* row i's lower side is violated below lowest[i] = lb - QP_FEASIBILITY (1 + |lb|) */
    QP_REAL highest[QP_NV + QP_NA]; /* and its upper side above highest[i] = ub + QP_FEASIBILITY (1 + |ub|) */
    QP_REAL row_scale[QP_NA];       /* 1 / |a_i|: a general row's violation in distance from its hyperplane */
    unsigned char is_active[QP_NC];
} qp_solver;

/* Solves the problem; the results are in s. Returns a QP_STATUS_ code; s->v
   is the minimiser for QP_STATUS_OK. At QP_STATUS_MAX_ITERATIONS it is the
   last iterate, the minimiser subject to the constraints active then
   (s->active, s->multiplier), clipped into lb..ub: every bound holds, a
   general row not yet added may not (qp_problem.rows_first). */
int qp_solve(qp_solver* s, const qp_problem* p);

#endif
