/* Real-time iteration of the crane NMPC (nmpc.h). With x_{m+1} = F(x_m, w_m)
   the integrator's map over one sample, A_m = dF/dx and B_m = dF/dw its
   sensitivities, the Gauss-Newton QP in the increments dw of the controls is

     min  1/2 sum_{n=1..N} |xbar_n + sum_{j<n} G_{n,j} dw_j - xref|^2_{W_n}
          + 1/2 sum_j |w_j + dw_j|^2_R
     s.t. bounds on w + dw, bounds on uT and phi at the nodes 1..N

   with G_{j+1,j} = B_j and G_{n+1,j} = A_n G_{n,j} (condensing of single
   shooting), W_n = Q and W_N = P. */
#include "nmpc.h"

#define NX NMPC_NX
#define NU NMPC_NU
#define NW CRANE_NW
#define N NMPC_N
#if NMPC_NU != 2
#error "the Hessian's cross terms are written for the crane's two controls"
#endif

/* Tracking weights of eq. 6.11 (diagonal): the trolley and cable positions
   and the cable angle dominate, the velocities damp; the controls' own
   states and rates are nearly free. */
const nmpc_real nmpc_weight_Q[NMPC_NX] = {10, 1, 10, 1, 10, 1, 1e-3, 1e-3};
const nmpc_real nmpc_weight_P[NMPC_NX] = {10, 1, 10, 1, 10, 1, 1e-3, 1e-3};
const nmpc_real nmpc_weight_R[NMPC_NU] = {1e-3, 1e-3};
/* The bounded states, in the order of the QP's general rows at every node. */
static const int bounded_state[NMPC_NBX] = {NMPC_UT, NMPC_PHI};
static const nmpc_real state_max[NMPC_NBX] = {(nmpc_real)NMPC_UT_MAX, (nmpc_real)(NMPC_PHI_MAX - NMPC_PHI_BACKOFF)};

static int is_finite(nmpc_real v)
{
    return v == v && v - v == v - v;
}

/* The pattern of the discrete map's control sensitivities contains that of
   the flow: x_end[r] depends on u[i] when r is reached, in the dependency
   graph of f (df_r/dx_l != 0), from a state that f makes depend on u[i]
   directly. The Jacobian is evaluated at two generic points; a structural
   nonzero that vanished at both would need an exact cancellation at both. A
   non-finite entry counts as a nonzero. */
static void sensitivity_pattern(nmpc* c)
{
    unsigned char depends[NX][NW];
    nmpc_real jac[NX * NW], x[NX], u[NU];
    int point, r, l, k, i, b;
    for (r = 0; r < NX; ++r)
        for (l = 0; l < NW; ++l) depends[r][l] = (unsigned char)(l == r);
    for (point = 0; point < 2; ++point) {
        for (i = 0; i < NX; ++i) x[i] = point ? (nmpc_real)(1.3 - 0.071 * i) : (nmpc_real)(0.5 + 0.137 * i);
        for (i = 0; i < NU; ++i) u[i] = point ? (nmpc_real)(0.7 - 0.113 * i) : (nmpc_real)(0.3 + 0.191 * i);
        crane_rhs_jacobian((nmpc_real)0.25, x, u, 0, jac);
        for (r = 0; r < NX; ++r)
            for (l = 0; l < NW; ++l)
                if (jac[r * NW + l] != 0) depends[r][l] = 1;
    }
    /* Transitive closure over the states (Warshall). */
    for (k = 0; k < NX; ++k)
        for (r = 0; r < NX; ++r)
            if (depends[r][k])
                for (l = 0; l < NW; ++l)
                    if (depends[k][l]) depends[r][l] = 1;
    for (i = 0; i < NU; ++i) {
        c->b_count[i] = 0;
        for (r = 0; r < NX; ++r)
            if (depends[r][NX + i]) c->b_row[i][c->b_count[i]++] = r;
    }
    c->common_count = 0;
    for (r = 0; r < NX; ++r)
        if (depends[r][NX] && depends[r][NX + 1]) {
            for (i = 0; i < NU; ++i)
                for (k = 0; k < c->b_count[i]; ++k)
                    if (c->b_row[i][k] == r) c->common_position[i][c->common_count] = k;
            ++c->common_count;
        }
    for (b = 0; b < NMPC_NBX; ++b)
        for (i = 0; i < NU; ++i) {
            c->bound_position[b][i] = -1;
            for (k = 0; k < c->b_count[i]; ++k)
                if (c->b_row[i][k] == bounded_state[b]) c->bound_position[b][i] = k;
        }
}

void nmpc_init(nmpc* c)
{
    int i;
    for (i = 0; i < NMPC_NV; ++i) c->w[i] = 0;
    /* Entries of the constraint rows past their node are never written again. */
    for (i = 0; i < NMPC_NA * NMPC_NV; ++i) c->qp.A[i] = 0;
    for (i = 0; i < QP_NC; ++i) c->solver.is_active[i] = 0;
    c->integrator_status = 0;
    c->qp_status = 0;
    crane_init(&c->integrator);
    sensitivity_pattern(c);
}

int nmpc_simulate(nmpc* c, const nmpc_real* x0)
{
    int m, i;
    for (i = 0; i < NX; ++i) {
        if (!is_finite(x0[i])) return NMPC_STATUS_BAD_INPUT;
        c->x[i] = x0[i];
    }
    for (m = 0; m < N; ++m) {
        c->integrator_status = crane_integrate(&c->integrator, (nmpc_real)m * (nmpc_real)NMPC_SAMPLE_TIME,
                                               c->x + m * NX, c->w + m * NU, 0, c->x + (m + 1) * NX,
                                               c->dx + m * NX * NW);
        if (c->integrator_status != CRANE_STATUS_OK) return NMPC_STATUS_INTEGRATOR;
    }
    return NMPC_STATUS_OK;
}

/* Column i of interval j's controls at node m+1, compressed (nmpc.h). */
static nmpc_real* stacked(nmpc_real* base, const nmpc* c, int i, int j, int m)
{
    return base + (i * N + j) * N * NX + (m - j) * c->b_count[i];
}

static nmpc_real dot(const nmpc_real* a, const nmpc_real* b, int n)
{
    nmpc_real sum = 0;
    int k;
    for (k = 0; k < n; ++k) sum += a[k] * b[k];
    return sum;
}

/* The G columns, forward: G_{j+1,j} = B_j, G_{m+1,j} = A_m G_{m,j} with the
   gathered A_i; then W G, and the common rows for the cross terms. */
static void condense_states(nmpc* c)
{
    int m, j, i, r, l, k;
    for (m = 0; m < N; ++m) {
        const nmpc_real* dx = c->dx + m * NX * NW;
        for (i = 0; i < NU; ++i) {
            const int n = c->b_count[i];
            const int* rows = c->b_row[i];
            nmpc_real* B = stacked(c->G, c, i, m, m);
            for (r = 0; r < n; ++r) {
                B[r] = dx[rows[r] * NW + NX + i];
                for (l = 0; l < n; ++l) c->Ai[r * n + l] = dx[rows[r] * NW + rows[l]];
            }
            for (j = 0; j < m; ++j) {
                nmpc_real* out = stacked(c->G, c, i, j, m);
                const nmpc_real* in = out - n;
                for (r = 0; r < n; ++r) out[r] = dot(c->Ai + r * n, in, n);
            }
        }
    }
    for (i = 0; i < NU; ++i)
        for (j = 0; j < N; ++j) {
            const int n = c->b_count[i];
            const nmpc_real* G = stacked(c->G, c, i, j, j);
            nmpc_real* WG = stacked(c->WG, c, i, j, j);
            nmpc_real* C = c->C + (i * N + j) * N * NX;
            nmpc_real* WC = c->WC + (i * N + j) * N * NX;
            for (m = j; m < N; ++m, G += n, WG += n) {
                const nmpc_real* W = m == N - 1 ? nmpc_weight_P : nmpc_weight_Q;
                for (k = 0; k < n; ++k) WG[k] = W[c->b_row[i][k]] * G[k];
                for (k = 0; k < c->common_count; ++k) {
                    *C++ = G[c->common_position[i][k]];
                    *WC++ = WG[c->common_position[i][k]];
                }
            }
        }
}

/* Hessian, lower triangle: H[(i,a), (j,b)] = sum over the nodes m+1 > i >= j
   of G_{m+1,i}[:,a]' W G_{m+1,j}[:,b] (one dot product of stacked columns
   from node i+1 on), plus R on the diagonal. */
static void condense_hessian(nmpc* c)
{
    int i, j, a, b;
    const int cc = c->common_count;
    for (i = 0; i < N; ++i)
        for (a = 0; a < NU; ++a) {
            nmpc_real* H = c->qp.H + (i * NU + a) * NMPC_NV;
            for (j = 0; j <= i; ++j)
                for (b = 0; b < NU; ++b) {
                    if (a == b)
                        H[j * NU + b] = dot(stacked(c->G, c, a, i, i), stacked(c->WG, c, a, j, i),
                                            (N - i) * c->b_count[a]);
                    else
                        H[j * NU + b] = dot(c->C + (a * N + i) * N * NX, c->WC + (b * N + j) * N * NX + (i - j) * cc,
                                            (N - i) * cc);
                }
            H[i * NU + a] += nmpc_weight_R[a];
        }
}

/* Gradient: lambda_n = W_n (xbar_n - xref) + A_n' lambda_{n+1}, g_i = B_i' lambda_{i+1} + R w_i. */
static void condense_gradient(nmpc* c, const nmpc_real* xref)
{
    nmpc_real* next = c->lambda[0];
    nmpc_real* now = c->lambda[1];
    int i, r, l, a, k;
    for (r = 0; r < NX; ++r) next[r] = nmpc_weight_P[r] * (c->x[N * NX + r] - xref[r]);
    for (i = N - 1; i >= 0; --i) {
        const nmpc_real* dx = c->dx + i * NX * NW;
        const nmpc_real* x = c->x + i * NX;
        nmpc_real* swap;
        for (a = 0; a < NU; ++a) {
            const nmpc_real* B = stacked(c->G, c, a, i, i);
            nmpc_real sum = nmpc_weight_R[a] * c->w[i * NU + a];
            for (k = 0; k < c->b_count[a]; ++k) sum += B[k] * next[c->b_row[a][k]];
            c->qp.g[i * NU + a] = sum;
        }
        if (i == 0) break;
        for (l = 0; l < NX; ++l) now[l] = nmpc_weight_Q[l] * (x[l] - xref[l]);
        for (r = 0; r < NX; ++r)
            for (l = 0; l < NX; ++l) now[l] += dx[r * NW + l] * next[r];
        swap = next;
        next = now;
        now = swap;
    }
}

/* Bounds on w + dw, and the rows of G for the bounded states at every node
   (the entries past node m stay zero from nmpc_init). The previous QP's
   active set, shifted by one interval like the controls, is the QP's
   preferred set (its last interval keeps its own). */
static void condense_constraints(nmpc* c)
{
    int m, j, b, i, k;
    for (k = 0; k < QP_NC; ++k) {
        const int row = k / 2, per_interval = row < NMPC_NV ? NU : NMPC_NBX;
        const int base = row < NMPC_NV ? 0 : NMPC_NV;
        const int next = (row - base) / per_interval < N - 1 ? k + 2 * per_interval : k;
        c->qp.preferred[k] = c->solver.is_active[next];
    }
    for (i = 0; i < NMPC_NV; ++i) {
        c->qp.lb[i] = -(nmpc_real)NMPC_DU_MAX - c->w[i];
        c->qp.ub[i] = (nmpc_real)NMPC_DU_MAX - c->w[i];
    }
    for (m = 0; m < N; ++m)
        for (b = 0; b < NMPC_NBX; ++b) {
            const int row = m * NMPC_NBX + b;
            const nmpc_real value = c->x[(m + 1) * NX + bounded_state[b]];
            nmpc_real* A = c->qp.A + row * NMPC_NV;
            for (j = 0; j <= m; ++j)
                for (i = 0; i < NU; ++i) {
                    const int k = c->bound_position[b][i];
                    A[j * NU + i] = k < 0 ? 0 : stacked(c->G, c, i, j, m)[k];
                }
            c->qp.lbA[row] = -state_max[b] - value;
            c->qp.ubA[row] = state_max[b] - value;
        }
}

void nmpc_condense(nmpc* c, const nmpc_real* xref)
{
    condense_states(c);
    condense_hessian(c);
    condense_gradient(c, xref);
    condense_constraints(c);
}

int nmpc_solve_qp(nmpc* c)
{
    c->qp_status = qp_solve(&c->solver, &c->qp);
    return c->qp_status == QP_STATUS_OK ? NMPC_STATUS_OK : NMPC_STATUS_QP;
}

void nmpc_apply_and_shift(nmpc* c, int qp_ok, nmpc_real* u0)
{
    int i;
    if (qp_ok)
        for (i = 0; i < NMPC_NV; ++i) c->w[i] += c->solver.v[i];
    for (i = 0; i < NU; ++i) u0[i] = c->w[i];
    for (i = 0; i < NMPC_NV - NU; ++i) c->w[i] = c->w[i + NU];
}

int nmpc_rti(nmpc* c, const nmpc_real* x0, const nmpc_real* xref, nmpc_real* u0)
{
    int i, status;
    for (i = 0; i < NX; ++i)
        if (!is_finite(xref[i])) {
            nmpc_apply_and_shift(c, 0, u0);
            return NMPC_STATUS_BAD_INPUT;
        }
    status = nmpc_simulate(c, x0);
    if (status == NMPC_STATUS_OK) {
        nmpc_condense(c, xref);
        status = nmpc_solve_qp(c);
    }
    nmpc_apply_and_shift(c, status == NMPC_STATUS_OK, u0);
    return status;
}
