/* Goldfarb-Idnani dual active-set QP solver (qp.h), in range-space form.
   Notation of the paper: n the normal and b the right-hand side of a
   constraint n'v >= b, N the active normals, the primal step z and the dual
   step r. With H = L L', the paper's J = L^-T Q and R (J'N = [R; 0]) give
   V = L^-1 N = Q [R; 0]: this solver keeps V and R (R'R = V'V) instead of
   J, so that J never has to be formed (n^3/6 multiply-adds) nor rotated;
   the paper's d = J'n and z = J2 d2 come from y = L^-1 n as d1 = R^-T V'y
   and z = L^-T (y - V R^-1 d1). */
#include <math.h>

#include "qp.h"

/* A constraint is violated when n'v - b < -QP_FEASIBILITY * (1 + |b|). */
#define QP_FEASIBILITY ((QP_REAL)(sizeof(QP_REAL) == sizeof(float) ? 1e-6 : 1e-12))
/* n is taken as dependent on the active normals when |d2|^2 <= this * |d|^2. */
#define QP_DEPENDENT ((QP_REAL)(sizeof(QP_REAL) == sizeof(float) ? 1e-10 : 1e-24))

#define NV QP_NV

static int is_nan(QP_REAL x)
{
    return x != x;
}

static int is_finite(QP_REAL x)
{
    return x == x && x - x == x - x;
}

/* n'v - b at the current v (b from qp_solver.b: an absent bound's +-1e30 or
   beyond keeps its slack huge and positive, so it is never violated). */
static QP_REAL slack(const qp_solver* s, int c)
{
    const int row = c / 2;
    const QP_REAL value = row < NV ? s->v[row] : s->Av[row - NV];
    return (c % 2 ? -value : value) - s->b[c];
}

/* Every constraint's right-hand side and the thresholds of its violation:
   constraint c = 2*row + side, row < NV the bound of v[row], otherwise the
   general row row - NV; side 0 the lower bound (n = +e or +a, b = lb), side 1
   the upper one (n = -e or -a, b = -ub). A NaN bound is bad input, also when
   another pair of bounds contradicts. H, g and A are checked on the way
   (qp_solve): a NaN or an infinity in H's lower triangle fails the
   factorisation (a NaN, or an infinite square, reaches a later pivot) or
   makes L's diagonal infinite, and v = -H^-1 g and A v are finite only for
   a finite g and A. */
static int check_bounds(qp_solver* s, const qp_problem* p)
{
    int i, nan_bound = 0, contradicting = -1;
    for (i = 0; i < NV + QP_NA; ++i) {
        const QP_REAL lower = i < NV ? p->lb[i] : p->lbA[i - NV];
        const QP_REAL upper = i < NV ? p->ub[i] : p->ubA[i - NV];
        nan_bound |= is_nan(lower) | is_nan(upper);
        if (lower > upper && contradicting < 0) contradicting = 2 * i;
        s->b[2 * i] = lower;
        s->b[2 * i + 1] = -upper;
        s->lowest[i] = lower - QP_FEASIBILITY * (1 + (lower < 0 ? -lower : lower));
        s->highest[i] = upper + QP_FEASIBILITY * (1 + (upper < 0 ? -upper : upper));
    }
    if (nan_bound) return QP_STATUS_BAD_INPUT;
    if (contradicting >= 0) {
        s->blocking = contradicting;
        return QP_STATUS_INFEASIBLE;
    }
    return QP_STATUS_OK;
}

/* After a failed factorisation: QP_STATUS_BAD_INPUT when H's lower triangle
   or g holds a NaN or an infinity (a sum of them is then not finite), else
   QP_STATUS_NOT_CONVEX. */
static int factorisation_failure(const qp_problem* p)
{
    QP_REAL sum = 0;
    int i, j;
    for (i = 0; i < NV; ++i) {
        for (j = 0; j <= i; ++j) sum += p->H[i * NV + j];
        sum += p->g[i];
    }
    return is_finite(sum) ? QP_STATUS_NOT_CONVEX : QP_STATUS_BAD_INPUT;
}

/* The Cholesky factor L of H, a column at a time. Returns 0 when a pivot is
   not positive. Every loop has a trip count fixed at build time: fully
   unrolled, the factorisation is straight-line code without loop overhead or
   indexing (for QP_NV = 20 about 21 KB of Thumb-2 and on the Cortex-M4F 7.6k
   estimated cycles, against 12.6k for loops over four rows at a time). */
static int factorise(qp_solver* s, const qp_problem* p)
{
    QP_REAL* L = s->L;
    int i, j, k;
#pragma GCC unroll 32
    for (j = 0; j < NV; ++j) {
        const QP_REAL* Lj = L + j * NV;
        QP_REAL pivot = p->H[j * NV + j], inverse;
#pragma GCC unroll 32
        for (k = 0; k < j; ++k) pivot -= Lj[k] * Lj[k];
        if (!(pivot > 0)) return 0;
        L[j * NV + j] = QP_SQRT(pivot);
        inverse = s->diagonal_inverse[j] = 1 / L[j * NV + j];
#pragma GCC unroll 32
        for (i = j + 1; i < NV; ++i) {
            const QP_REAL* Li = L + i * NV;
            QP_REAL sum = p->H[i * NV + j];
#pragma GCC unroll 32
            for (k = 0; k < j; ++k) sum -= Li[k] * Lj[k];
            L[i * NV + j] = sum * inverse;
        }
    }
    return 1;
}

/* Av += t * A step, a column of A at a time (the sums of all rows stay in
   registers). */
static void update_Av(qp_solver* s, const qp_problem* p, const QP_REAL* step, QP_REAL t)
{
    QP_REAL sum[QP_NA];
    int i, j;
#pragma GCC unroll 32
    for (i = 0; i < QP_NA; ++i) sum[i] = 0;
    for (j = 0; j < NV; ++j) {
        const QP_REAL* a = p->A + j;
        const QP_REAL x = step[j];
#pragma GCC unroll 32
        for (i = 0; i < QP_NA; ++i) sum[i] += a[i * NV] * x;
    }
#pragma GCC unroll 32
    for (i = 0; i < QP_NA; ++i) s->Av[i] += t * sum[i];
}

/* x = L^-1 x in place, by forward substitution. */
static void forward_substitute(const qp_solver* s, QP_REAL* x)
{
    const QP_REAL* L = s->L;
    int i, k;
#pragma GCC unroll 32
    for (i = 0; i < NV; ++i) {
        QP_REAL sum = x[i];
#pragma GCC unroll 32
        for (k = 0; k < i; ++k) sum -= L[i * NV + k] * x[k];
        x[i] = sum * s->diagonal_inverse[i];
    }
}

/* x = L^-T x in place, by back substitution. */
static void back_substitute(const qp_solver* s, QP_REAL* x)
{
    const QP_REAL* L = s->L;
    int i, k;
#pragma GCC unroll 32
    for (i = NV - 1; i >= 0; --i) {
        QP_REAL sum = x[i];
#pragma GCC unroll 32
        for (k = i + 1; k < NV; ++k) sum -= L[k * NV + i] * x[k];
        x[i] = sum * s->diagonal_inverse[i];
    }
}

/* A v at the current v. */
static void evaluate_Av(qp_solver* s, const qp_problem* p)
{
    int i;
    for (i = 0; i < QP_NA; ++i) s->Av[i] = 0;
    update_Av(s, p, s->v, 1);
}

/* v = -H^-1 g, the unconstrained minimum: L y = -g, then L' v = y. */
static void unconstrained_minimum(qp_solver* s, const qp_problem* p)
{
    int i;
    for (i = 0; i < NV; ++i) s->v[i] = -p->g[i];
    forward_substitute(s, s->v);
    back_substitute(s, s->v);
    evaluate_Av(s, p);
}

/* 1 / |a_i| of every general row (1 for a zero row, which is never violated
   beyond its tolerance unless its bounds exclude 0: check_bounds'
   contradiction or an infeasible row the method finds). */
static void row_scales(qp_solver* s, const qp_problem* p)
{
    int i, j;
    for (i = 0; i < QP_NA; ++i) {
        const QP_REAL* a = p->A + i * NV;
        QP_REAL norm2 = 0;
#pragma GCC unroll 32
        for (j = 0; j < NV; ++j) norm2 += a[j] * a[j];
        s->row_scale[i] = norm2 > 0 ? 1 / QP_SQRT(norm2) : 1;
    }
}

/* The candidate of most_violated so far: constraint c, its rank in the order
   of compare_violated and its distance, the slack over |n| (negative). */
typedef struct candidate_ {
    int c;
    int rank;
    QP_REAL distance;
} candidate;

/* Constraint c, violated at its distance (beyond its tolerance), becomes the
   candidate when it is inactive and comes first: preferred ones first, then
   (qp_problem.rows_first) general rows before bounds, then the farthest from
   its hyperplane. */
static void compare_violated(const qp_solver* s, const qp_problem* p, int c, QP_REAL distance, candidate* worst)
{
    const int rank = 2 * (p->preferred[c] != 0) + (p->rows_first && c >= 2 * NV);
    if (!s->is_active[c] && (rank > worst->rank || (rank == worst->rank && distance < worst->distance))) {
        worst->c = c;
        worst->rank = rank;
        worst->distance = distance;
    }
}

/* The rows first..first+count-1 with their values (n'v, a'v) and 1 / |n|
   (scale; 0: 1): compare_violated of each side violated beyond its
   tolerance. Both sides of a row violated would need lb > ub, which
   check_bounds returned as QP_STATUS_INFEASIBLE: the upper side is tested
   only when the lower one holds. */
static void scan_rows(const qp_solver* s, const qp_problem* p, int first, int count, const QP_REAL* values,
                      const QP_REAL* scale, candidate* worst)
{
    int i;
    for (i = 0; i < count; ++i) {
        const int row = first + i;
        const QP_REAL value = values[i];
        if (value < s->lowest[row])
            compare_violated(s, p, 2 * row, (value - s->b[2 * row]) * (scale ? scale[i] : 1), worst);
        else if (value > s->highest[row])
            compare_violated(s, p, 2 * row + 1, (-value - s->b[2 * row + 1]) * (scale ? scale[i] : 1), worst);
    }
}

/* The inactive constraint farthest from its hyperplane (slack / |n|) among
   those violated beyond their tolerance, in the order of compare_violated,
   or -1. The distance, unlike the slack, does not favour a row for its
   scale: in the NMPC's QP the rows of the slowly moved state uT have small
   normals, and picking by slack left them to the last changes. */
static int most_violated(const qp_solver* s, const qp_problem* p)
{
    candidate worst;
    worst.c = -1;
    worst.rank = 0;
    worst.distance = 0;
    scan_rows(s, p, 0, NV, s->v, 0, &worst);
    scan_rows(s, p, NV, QP_NA, s->Av, s->row_scale, &worst);
    return worst.c;
}

/* The loops over the QP_NV entries of a column of V have a fixed trip count;
   fully unrolled, the vector they combine the columns with stays in
   registers. */

/* y = L^-1 n for constraint c; returns |y|^2. */
static QP_REAL map_normal(qp_solver* s, const qp_problem* p, int c)
{
    const int row = c / 2;
    const QP_REAL sign = c % 2 ? -1 : 1;
    QP_REAL* y = s->y;
    QP_REAL norm2 = 0;
    int i;
#pragma GCC unroll 32
    for (i = 0; i < NV; ++i) y[i] = row < NV ? (QP_REAL)(i == row) * sign : sign * p->A[(row - NV) * NV + i];
    forward_substitute(s, y);
#pragma GCC unroll 32
    for (i = 0; i < NV; ++i) norm2 += y[i] * y[i];
    return norm2;
}

/* With q active constraints, splits x = V w + e with e orthogonal to the
   columns of V: w = R^-1 R^-T V'x (R'R = V'V), e = x - V w. Accumulates w
   into r and R^-T V'x into d. Returns |e|^2. */
static QP_REAL split(qp_solver* s, int q, QP_REAL* x)
{
    QP_REAL e[NV], t[NV + 1], norm2 = 0;
    int i, k;
#pragma GCC unroll 32
    for (i = 0; i < NV; ++i) e[i] = x[i];
    for (k = 0; k < q; ++k) {
        const QP_REAL* Vk = s->V + k * NV;
        QP_REAL sum = 0;
#pragma GCC unroll 32
        for (i = 0; i < NV; ++i) sum += Vk[i] * e[i];
        for (i = 0; i < k; ++i) sum -= s->R[i * NV + k] * t[i];
        t[k] = sum * s->R_diagonal_inverse[k];
        s->d[k] += t[k];
    }
    for (k = q - 1; k >= 0; --k) {
        QP_REAL sum = t[k];
        for (i = k + 1; i < q; ++i) sum -= s->R[k * NV + i] * t[i];
        t[k] = sum * s->R_diagonal_inverse[k];
        s->r[k] += t[k];
    }
    for (k = 0; k < q; ++k) {
        const QP_REAL* Vk = s->V + k * NV;
        const QP_REAL w = t[k];
#pragma GCC unroll 32
        for (i = 0; i < NV; ++i) e[i] -= w * Vk[i];
    }
#pragma GCC unroll 32
    for (i = 0; i < NV; ++i) {
        norm2 += e[i] * e[i];
        x[i] = e[i];
    }
    return norm2;
}

/* The step directions for the candidate with y = L^-1 n: the dual one r =
   R^-1 d1 with d1 = R^-T V'y (GI's d = J'n, first q entries) and the primal
   one z = L^-T e = H^-1 (n - N r), e = y - V r; returns |e|^2 (GI's |d2|^2
   = z'n). e is orthogonalised against V twice when the first pass cancels
   more than half of |y|^2 (Kahan's "twice is enough"). */
static QP_REAL directions(qp_solver* s, int q, QP_REAL y_norm2)
{
    QP_REAL norm2;
    int i;
    for (i = 0; i < q; ++i) s->d[i] = s->r[i] = 0;
#pragma GCC unroll 32
    for (i = 0; i < NV; ++i) s->z[i] = s->y[i];
    norm2 = split(s, q, s->z);
    if (q > 0 && norm2 < (QP_REAL)0.5 * y_norm2) norm2 = split(s, q, s->z);
    s->e_norm = QP_SQRT(norm2);
    back_substitute(s, s->z);
    return norm2;
}

/* Adds constraint c as the q-th active one: y becomes column q of V, and
   column q of R is (d1, |e|), so that R'R = V'V still holds. */
static void add_constraint(qp_solver* s, int q, int c)
{
    int i;
#pragma GCC unroll 32
    for (i = 0; i < NV; ++i) s->V[q * NV + i] = s->y[i];
    for (i = 0; i < q; ++i) s->R[i * NV + q] = s->d[i];
    s->R[q * NV + q] = s->e_norm;
    s->R_diagonal_inverse[q] = 1 / s->e_norm;
    s->active[q] = c;
    s->is_active[c] = 1;
}

/* A Givens rotation (c, s) with c a + s b = h, -s a + c b = 0. */
static void givens(QP_REAL a, QP_REAL b, QP_REAL* c, QP_REAL* s)
{
    const QP_REAL h = QP_SQRT(a * a + b * b);
    *c = a / h;
    *s = b / h;
}

/* Drops active constraint l of q (the candidate's multiplier at u[q] moves
   down with the others): removes column l of V and of R, and restores R to
   triangular form with rotations of rows l..q-2 (V needs none: only R'R =
   V'V is kept). */
static void drop_constraint(qp_solver* s, int q, int l)
{
    int i, j, k;
    s->is_active[s->active[l]] = 0;
    for (k = l; k < q - 1; ++k) {
        for (i = 0; i <= k + 1; ++i) s->R[i * NV + k] = s->R[i * NV + k + 1];
#pragma GCC unroll 32
        for (i = 0; i < NV; ++i) s->V[k * NV + i] = s->V[(k + 1) * NV + i];
        s->active[k] = s->active[k + 1];
        s->u[k] = s->u[k + 1];
    }
    s->u[q - 1] = s->u[q];
    for (j = l; j < q - 1; ++j) {
        QP_REAL cs, sn;
        const QP_REAL below = s->R[(j + 1) * NV + j];
        if (below == 0) continue;
        givens(s->R[j * NV + j], below, &cs, &sn);
        for (k = j; k < q - 1; ++k) {
            const QP_REAL a = s->R[j * NV + k], b = s->R[(j + 1) * NV + k];
            s->R[j * NV + k] = cs * a + sn * b;
            s->R[(j + 1) * NV + k] = -sn * a + cs * b;
        }
    }
    for (j = l; j < q - 1; ++j) s->R_diagonal_inverse[j] = 1 / s->R[j * NV + j];
}

static void write_multipliers(qp_solver* s, int q)
{
    int i;
    for (i = 0; i < NV + QP_NA; ++i) s->multiplier[i] = 0;
    for (i = 0; i < q; ++i) {
        const int c = s->active[i];
        s->multiplier[c / 2] = c % 2 ? -s->u[i] : s->u[i];
    }
    s->active_count = q;
}

/* The iterate at the iteration limit, clipped into the bounds (qp_solve). */
static void clip_into_bounds(qp_solver* s, const qp_problem* p)
{
    int i;
    for (i = 0; i < NV; ++i) {
        if (s->v[i] < p->lb[i]) s->v[i] = p->lb[i];
        if (s->v[i] > p->ub[i]) s->v[i] = p->ub[i];
    }
}

int qp_solve(qp_solver* s, const qp_problem* p)
{
    const int limit = p->max_iterations > 0 && p->max_iterations < QP_MAX_ITERATIONS ? p->max_iterations
                                                                                      : QP_MAX_ITERATIONS;
    QP_REAL sum = 0;
    int q = 0, c, k, evaluated = 1;
    const int status = check_bounds(s, p);
    s->iterations = 0;
    s->active_count = 0;
    s->blocking = -1;
    if (status != QP_STATUS_OK) return status;
    if (!factorise(s, p)) return factorisation_failure(p);
    unconstrained_minimum(s, p);
    /* An infinite diagonal of H makes L's infinite, a non-finite entry of g
       v non-finite, one of A its row's A v (0 * inf is NaN). */
    for (k = 0; k < NV; ++k) sum += s->L[k * NV + k] + s->v[k];
    for (k = 0; k < QP_NA; ++k) sum += s->Av[k];
    if (!is_finite(sum)) return QP_STATUS_BAD_INPUT;
    row_scales(s, p);
    for (c = 0; c < QP_NC; ++c) s->is_active[c] = 0;
    for (;;) {
        QP_REAL y_norm2;
        c = most_violated(s, p);
        if (c < 0) {
            /* A v, updated step by step, drifts by the steps' roundings (in
               single precision beyond the feasibility tolerance after a few
               dozen steps): evaluated afresh when no constraint seems
               violated, it may show one that still is. */
            if (evaluated) break;
            evaluate_Av(s, p);
            evaluated = 1;
            continue;
        }
        evaluated = 0;
        y_norm2 = map_normal(s, p, c);
        s->u[q] = 0;
        for (;;) {
            QP_REAL e_norm2, partial = QP_INFINITY, full = QP_INFINITY, t;
            int drop = -1;
            if (s->iterations == limit) {
                clip_into_bounds(s, p);
                write_multipliers(s, q);
                return QP_STATUS_MAX_ITERATIONS;
            }
            ++s->iterations;
            e_norm2 = directions(s, q, y_norm2);
            for (k = 0; k < q; ++k)
                if (s->r[k] > 0 && s->u[k] / s->r[k] < partial) {
                    partial = s->u[k] / s->r[k];
                    drop = k;
                }
            if (e_norm2 > QP_DEPENDENT * y_norm2) full = -slack(s, c) / e_norm2;
            if (drop < 0 && full >= QP_INFINITY) {
                s->blocking = c;
                write_multipliers(s, q);
                return QP_STATUS_INFEASIBLE;
            }
            t = full < partial ? full : partial;
            if (full < QP_INFINITY) {
                for (k = 0; k < NV; ++k) s->v[k] += t * s->z[k];
                update_Av(s, p, s->z, t);
            }
            for (k = 0; k < q; ++k) s->u[k] -= t * s->r[k];
            s->u[q] += t;
            if (full <= partial) {
                add_constraint(s, q, c);
                ++q;
                break;
            }
            drop_constraint(s, q, drop);
            --q;
        }
    }
    write_multipliers(s, q);
    return QP_STATUS_OK;
}
