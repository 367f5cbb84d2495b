/* Goldfarb-Idnani dual active-set QP solver (qp.h). Notation of the paper:
   n the normal and b the right-hand side of a constraint n'v >= b, J = L^-T Q
   and R with J'N = [R; 0] for the active normals N, d = J'n, the primal step
   z = J2 d2 (the columns of J past the active ones) and the dual step
   r = R^-1 d1. */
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

static QP_REAL dot(const QP_REAL* a, const QP_REAL* b, int n)
{
    QP_REAL sum = 0;
    int k;
    for (k = 0; k < n; ++k) sum += a[k] * b[k];
    return sum;
}

/* a.c and b.c over n entries, sharing the loads of c. */
static void dot2(const QP_REAL* a, const QP_REAL* b, const QP_REAL* c, int n, QP_REAL* ac, QP_REAL* bc)
{
    QP_REAL sum_a = 0, sum_b = 0;
    int k;
    for (k = 0; k < n; ++k) {
        sum_a += a[k] * c[k];
        sum_b += b[k] * c[k];
    }
    *ac = sum_a;
    *bc = sum_b;
}

/* Finiteness is checked on sums (a NaN or an infinity makes the sum
   non-finite), which costs one addition per entry read (H's lower triangle,
   g, A); the nonzero range of every row of A is found on the way. Every
   constraint's right-hand side and tolerance are set: constraint c = 2*row +
   side, row < NV the bound of v[row], otherwise the general row row - NV;
   side 0 the lower bound (n = +e or +a, b = lb), side 1 the upper one (n = -e
   or -a, b = -ub). A NaN bound is bad input, also when another pair of
   bounds contradicts. */
static int check_input(qp_solver* s, const qp_problem* p)
{
    QP_REAL sum = 0;
    int i, j, nan_bound = 0, contradicting = -1;
    for (i = 0; i < NV; ++i) {
        const QP_REAL* h = p->H + i * NV;
        for (j = 0; j <= i; ++j) sum += h[j];
        sum += p->g[i];
    }
    for (i = 0; i < QP_NA; ++i) {
        const QP_REAL* a = p->A + i * NV;
        int begin = 0, end = 0;
#pragma GCC unroll 32
        for (j = 0; j < NV; ++j) {
            sum += a[j];
            if (a[j] != 0) end = j + 1;
        }
        while (begin < end && a[begin] == 0) ++begin;
        s->row_begin[i] = begin;
        s->row_end[i] = end;
    }
    if (!is_finite(sum)) return QP_STATUS_BAD_INPUT;
    for (i = 0; i < NV + QP_NA; ++i) {
        const QP_REAL lower = i < NV ? p->lb[i] : p->lbA[i - NV];
        const QP_REAL upper = i < NV ? p->ub[i] : p->ubA[i - NV];
        nan_bound |= is_nan(lower) | is_nan(upper);
        if (lower > upper && contradicting < 0) contradicting = 2 * i;
        s->b[2 * i] = lower;
        s->b[2 * i + 1] = -upper;
        s->tolerance[2 * i] = QP_FEASIBILITY * (1 + (lower < 0 ? -lower : lower));
        s->tolerance[2 * i + 1] = QP_FEASIBILITY * (1 + (upper < 0 ? -upper : upper));
    }
    if (nan_bound) return QP_STATUS_BAD_INPUT;
    if (contradicting >= 0) {
        s->blocking = contradicting;
        return QP_STATUS_INFEASIBLE;
    }
    return QP_STATUS_OK;
}

/* The Cholesky factor L of H, in R (until invert_factor). Returns 0 when a
   pivot is not positive. */
static int factorise(qp_solver* s, const qp_problem* p)
{
    QP_REAL* L = s->R;
    int i, j;
    for (j = 0; j < NV; ++j) {
        const QP_REAL* Lj = L + j * NV;
        const QP_REAL pivot = p->H[j * NV + j] - dot(Lj, Lj, j);
        if (!(pivot > 0)) return 0;
        L[j * NV + j] = QP_SQRT(pivot);
        s->diagonal_inverse[j] = 1 / L[j * NV + j];
        for (i = j + 1; i + 1 < NV; i += 2) {
            QP_REAL first, second;
            dot2(L + i * NV, L + (i + 1) * NV, Lj, j, &first, &second);
            L[i * NV + j] = (p->H[i * NV + j] - first) * s->diagonal_inverse[j];
            L[(i + 1) * NV + j] = (p->H[(i + 1) * NV + j] - second) * s->diagonal_inverse[j];
        }
        if (i < NV) L[i * NV + j] = (p->H[i * NV + j] - dot(L + i * NV, Lj, j)) * s->diagonal_inverse[j];
    }
    return 1;
}

/* J = L^-T, row k of J = column k of L^-1 by forward substitution of e_k;
   only needed once a constraint is to be added. R is free afterwards. Rows
   k and k+1 are substituted together over the entries from k (row k+1 has a
   zero there), sharing the loads of L. */
static void invert_factor(qp_solver* s)
{
    const QP_REAL* L = s->R;
    const QP_REAL* inverse = s->diagonal_inverse;
    int i, k;
    for (k = 0; k + 1 < NV; k += 2) {
        QP_REAL* Jk = s->J + k * NV;
        QP_REAL* Jnext = Jk + NV;
        for (i = 0; i < k; ++i) Jk[i] = Jnext[i] = 0;
        Jk[k] = inverse[k];
        Jk[k + 1] = -L[(k + 1) * NV + k] * Jk[k] * inverse[k + 1];
        Jnext[k] = 0;
        Jnext[k + 1] = inverse[k + 1];
        for (i = k + 2; i < NV; ++i) {
            QP_REAL first, second;
            dot2(Jk + k, Jnext + k, L + i * NV + k, i - k, &first, &second);
            Jk[i] = -first * inverse[i];
            Jnext[i] = -second * inverse[i];
        }
    }
    if (k < NV) {
        for (i = 0; i < k; ++i) s->J[k * NV + i] = 0;
        s->J[k * NV + k] = inverse[k];
    }
}

/* Av += t * A step, over each row's nonzero range. */
static void update_Av(qp_solver* s, const qp_problem* p, const QP_REAL* step, QP_REAL t)
{
    int i;
    for (i = 0; i < QP_NA; ++i) {
        const int begin = s->row_begin[i];
        if (s->row_end[i] > begin)
            s->Av[i] += t * dot(p->A + i * NV + begin, step + begin, s->row_end[i] - begin);
    }
}

/* v = -H^-1 g, the unconstrained minimum: L y = -g, then L' v = y. */
static void unconstrained_minimum(qp_solver* s, const qp_problem* p)
{
    const QP_REAL* L = s->R;
    int i, k;
    for (i = 0; i < NV; ++i) s->d[i] = (-p->g[i] - dot(L + i * NV, s->d, i)) * s->diagonal_inverse[i];
    for (i = NV - 1; i >= 0; --i) {
        QP_REAL sum = s->d[i];
        for (k = i + 1; k < NV; ++k) sum -= L[k * NV + i] * s->v[k];
        s->v[i] = sum * s->diagonal_inverse[i];
    }
    for (i = 0; i < QP_NA; ++i) s->Av[i] = 0;
    update_Av(s, p, s->v, 1);
}

/* Makes constraint c (slack value, violated beyond its tolerance) the
   candidate of most_violated when it is inactive and comes first: preferred
   ones before the others, then the most negative slack. */
static void compare_violated(const qp_solver* s, const qp_problem* p, int c, QP_REAL value,
                             int* worst, QP_REAL* worst_value, int* worst_preferred)
{
    const int preferred = p->preferred[c] != 0;
    if (!s->is_active[c] &&
        (preferred > *worst_preferred || (preferred == *worst_preferred && value < *worst_value))) {
        *worst = c;
        *worst_value = value;
        *worst_preferred = preferred;
    }
}

/* The inactive constraint with the most negative slack among those violated
   beyond their tolerance, preferred ones (qp_problem.preferred) first, or -1.
   Both sides of a row violated would need lb > ub, which check_input
   returned as QP_STATUS_INFEASIBLE: the upper side is tested only when the
   lower one holds. */
static int most_violated(const qp_solver* s, const qp_problem* p)
{
    int row, worst = -1, worst_preferred = 0;
    QP_REAL worst_value = 0;
    for (row = 0; row < NV + QP_NA; ++row) {
        const int c = 2 * row;
        const QP_REAL value = row < NV ? s->v[row] : s->Av[row - NV];
        const QP_REAL lower = value - s->b[c], upper = -value - s->b[c + 1];
        if (lower < -s->tolerance[c])
            compare_violated(s, p, c, lower, &worst, &worst_value, &worst_preferred);
        else if (upper < -s->tolerance[c + 1])
            compare_violated(s, p, c + 1, upper, &worst, &worst_value, &worst_preferred);
    }
    return worst;
}

/* The loops over the QP_NV entries of a row of J have a fixed trip count;
   fully unrolled, the vector they combine the rows with stays in registers.
   They run over whole rows, with zeros in the entries before the active
   count q, which costs fewer cycles on a small core than loops from q. */

/* d = J'n for constraint c: a row of J for a bound, else the rows of J
   combined over the nonzeros of the row of A. */
static void project_normal(qp_solver* s, const qp_problem* p, int c)
{
    const int row = c / 2;
    const QP_REAL sign = c % 2 ? -1 : 1;
    QP_REAL d[NV];
    int i, k;
    if (row < NV) {
        for (k = 0; k < NV; ++k) s->d[k] = sign * s->J[row * NV + k];
        return;
    }
#pragma GCC unroll 32
    for (k = 0; k < NV; ++k) d[k] = 0;
    for (i = s->row_begin[row - NV]; i < s->row_end[row - NV]; ++i) {
        const QP_REAL a = sign * p->A[(row - NV) * NV + i];
        const QP_REAL* Ji = s->J + i * NV;
#pragma GCC unroll 32
        for (k = 0; k < NV; ++k) d[k] += a * Ji[k];
    }
#pragma GCC unroll 32
    for (k = 0; k < NV; ++k) s->d[k] = d[k];
}

/* z = J2 d2 with q active constraints; returns |d2|^2 (= z'n). */
static QP_REAL primal_direction(qp_solver* s, int q)
{
    QP_REAL d2[NV], norm2 = 0;
    int i, k;
#pragma GCC unroll 32
    for (k = 0; k < NV; ++k) {
        d2[k] = k < q ? 0 : s->d[k];
        norm2 += d2[k] * d2[k];
    }
    for (i = 0; i < NV; ++i) {
        const QP_REAL* Ji = s->J + i * NV;
        QP_REAL sum = 0;
#pragma GCC unroll 32
        for (k = 0; k < NV; ++k) sum += Ji[k] * d2[k];
        s->z[i] = sum;
    }
    return norm2;
}

/* r = R^-1 d1 by back substitution. */
static void dual_direction(qp_solver* s, int q)
{
    int i, k;
    for (k = q - 1; k >= 0; --k) {
        QP_REAL sum = s->d[k];
        for (i = k + 1; i < q; ++i) sum -= s->R[k * NV + i] * s->r[i];
        s->r[k] = sum / s->R[k * NV + k];
    }
}

/* A Givens rotation (c, s) with c a + s b = h, -s a + c b = 0. */
static void givens(QP_REAL a, QP_REAL b, QP_REAL* c, QP_REAL* s)
{
    const QP_REAL h = QP_SQRT(a * a + b * b);
    *c = a / h;
    *s = b / h;
}

/* Columns j and j+1 of J rotated by (c, s). */
static void rotate_J(qp_solver* s, int j, QP_REAL c, QP_REAL sn)
{
    int i;
#pragma GCC unroll 32
    for (i = 0; i < NV; ++i) {
        const QP_REAL a = s->J[i * NV + j], b = s->J[i * NV + j + 1];
        s->J[i * NV + j] = c * a + sn * b;
        s->J[i * NV + j + 1] = -sn * a + c * b;
    }
}

/* Adds constraint c as the q-th active one: a Householder reflection P of
   the columns q.. of J maps d[q..NV) to (-sigma, 0, ...), |sigma| = |d2|,
   and d[0..q] becomes column q of R. P = I - beta w w' with w = d2 +
   sigma e_q, beta = 1 / (sigma w_q); row i of J needs J2[i] w = z[i] +
   sigma J[i][q] with the primal step z = J2 d2 of this same J. */
static void add_constraint(qp_solver* s, int q, int c, QP_REAL d2_norm2)
{
    QP_REAL w[NV], sigma = QP_SQRT(d2_norm2), beta;
    int i, k;
    if (s->d[q] < 0) sigma = -sigma;
#pragma GCC unroll 32
    for (k = 0; k < NV; ++k) w[k] = k < q ? 0 : s->d[k];
    w[q] += sigma;
    beta = 1 / (sigma * w[q]);
    for (i = 0; i < NV; ++i) {
        QP_REAL* Ji = s->J + i * NV;
        const QP_REAL scale = beta * (s->z[i] + sigma * Ji[q]);
#pragma GCC unroll 32
        for (k = 0; k < NV; ++k) Ji[k] -= scale * w[k];
    }
    for (i = 0; i < q; ++i) s->R[i * NV + q] = s->d[i];
    s->R[q * NV + q] = -sigma;
    s->active[q] = c;
    s->is_active[c] = 1;
}

/* Drops active constraint l of q (the candidate's multiplier at u[q] moves
   down with the others) and restores R to triangular form with rotations of
   rows l..q-2, applied to the same columns of J. */
static void drop_constraint(qp_solver* s, int q, int l)
{
    int i, j, k;
    s->is_active[s->active[l]] = 0;
    for (k = l; k < q - 1; ++k) {
        for (i = 0; i <= k + 1; ++i) s->R[i * NV + k] = s->R[i * NV + k + 1];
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
        rotate_J(s, j, cs, sn);
    }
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

int qp_solve(qp_solver* s, const qp_problem* p)
{
    int q = 0, c, k;
    const int status = check_input(s, p);
    s->iterations = 0;
    s->active_count = 0;
    s->blocking = -1;
    if (status != QP_STATUS_OK) return status;
    if (!factorise(s, p)) return QP_STATUS_NOT_CONVEX;
    unconstrained_minimum(s, p);
    for (c = 0; c < QP_NC; ++c) s->is_active[c] = 0;
    while ((c = most_violated(s, p)) >= 0) {
        if (q == 0 && s->iterations == 0) invert_factor(s);
        s->u[q] = 0;
        for (;;) {
            QP_REAL d_norm2 = 0, z_norm2, partial = QP_INFINITY, full = QP_INFINITY, t;
            int drop = -1;
            if (++s->iterations > QP_MAX_ITERATIONS) return QP_STATUS_MAX_ITERATIONS;
            project_normal(s, p, c);
            for (k = 0; k < NV; ++k) d_norm2 += s->d[k] * s->d[k];
            z_norm2 = primal_direction(s, q);
            dual_direction(s, q);
            for (k = 0; k < q; ++k)
                if (s->r[k] > 0 && s->u[k] / s->r[k] < partial) {
                    partial = s->u[k] / s->r[k];
                    drop = k;
                }
            if (z_norm2 > QP_DEPENDENT * d_norm2) full = -slack(s, c) / z_norm2;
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
                add_constraint(s, q, c, z_norm2);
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
