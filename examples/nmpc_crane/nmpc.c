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
#define NB NMPC_REACHED
#if NMPC_NU != 2
#error "the shared rows are those of the crane's two controls"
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
   non-finite entry counts as a nonzero. Returns 0 when the pattern does not
   have nmpc_config.h's sizes. */
static int sensitivity_pattern(nmpc* c)
{
    unsigned char depends[NX][NW];
    nmpc_real jac[NX * NW], x[NX], u[NU];
    int point, r, l, k, i, b, shared = 0;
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
    /* Each control's reached rows, the shared ones first. */
    for (r = 0; r < NX; ++r)
        if (depends[r][NX] && depends[r][NX + 1]) {
            if (shared == NMPC_SHARED) return 0;
            for (i = 0; i < NU; ++i) c->reached[i][shared] = r;
            ++shared;
        }
    if (shared != NMPC_SHARED) return 0;
    for (i = 0; i < NU; ++i) {
        int count = shared;
        for (r = 0; r < NX; ++r)
            if (depends[r][NX + i] && !depends[r][NX + 1 - i]) {
                if (count == NB) return 0;
                c->reached[i][count++] = r;
            }
        if (count != NB) return 0;
    }
    for (b = 0; b < NMPC_NBX; ++b)
        for (i = 0; i < NU; ++i) {
            c->bound_position[b][i] = -1;
            for (k = 0; k < NB; ++k)
                if (c->reached[i][k] == bounded_state[b]) c->bound_position[b][i] = k;
        }
    for (i = 0; i < NU; ++i)
        for (k = 0; k < NB; ++k) {
            c->weight[0][i][k] = nmpc_weight_Q[c->reached[i][k]];
            c->weight[1][i][k] = nmpc_weight_P[c->reached[i][k]];
        }
    return 1;
}

int nmpc_init(nmpc* c)
{
    int i;
    for (i = 0; i < NMPC_NV; ++i) c->w[i] = 0;
    /* Entries of the constraint rows past their node are never written again. */
    for (i = 0; i < NMPC_NA * NMPC_NV; ++i) c->qp.A[i] = 0;
    for (i = 0; i < QP_NC; ++i) c->solver.is_active[i] = 0;
    c->integrator_status = 0;
    c->qp_status = 0;
    c->qp_iterations = NMPC_QP_ITERATIONS;
    crane_init(&c->integrator);
    return sensitivity_pattern(c) ? NMPC_STATUS_OK : NMPC_STATUS_PATTERN;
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
static nmpc_real* stacked(nmpc_real* base, int i, int j, int m)
{
    return base + ((i * N + j) * N + m - j) * NB;
}

/* The loops over NB, NMPC_SHARED or NX entries have fixed trip counts; fully
   unrolled (at most 8), their entries stay in registers. */

/* The G columns, forward: G_{j+1,j} = B_j, G_{m+1,j} = A_m G_{m,j} with A_m
   gathered on the reached rows (the pattern is closed under A_m), and W G
   from the same registers. */
static void condense_states(nmpc* c)
{
    int m, j, i, r, l;
    for (m = 0; m < N; ++m) {
        const nmpc_real* dx = c->dx + m * NX * NW;
        for (i = 0; i < NU; ++i) {
            const int* rows = c->reached[i];
            nmpc_real A[NB][NB], W[NB];
            nmpc_real* B = stacked(c->G, i, m, m);
            nmpc_real* WB = stacked(c->WG, i, m, m);
#pragma GCC unroll 8
            for (r = 0; r < NB; ++r) {
                const nmpc_real* row = dx + rows[r] * NW;
                W[r] = c->weight[m == N - 1][i][r];
                B[r] = row[NX + i];
                WB[r] = W[r] * B[r];
#pragma GCC unroll 8
                for (l = 0; l < NB; ++l) A[r][l] = row[rows[l]];
            }
            for (j = 0; j < m; ++j) {
                const nmpc_real* in = stacked(c->G, i, j, m - 1);
                nmpc_real* out = stacked(c->G, i, j, m);
                nmpc_real* WG = stacked(c->WG, i, j, m);
#pragma GCC unroll 8
                for (r = 0; r < NB; ++r) {
                    nmpc_real sum = A[r][0] * in[0];
#pragma GCC unroll 8
                    for (l = 1; l < NB; ++l) sum += A[r][l] * in[l];
                    out[r] = sum;
                    WG[r] = W[r] * sum;
                }
            }
        }
    }
}

/* Hessian, lower triangle: H[(i,a), (j,b)] = sum over the nodes m+1 > i >= j
   of G_{m+1,i}[:,a]' W G_{m+1,j}[:,b] (one dot product of stacked columns
   from node i+1 on, over the shared rows when b != a), plus R on the
   diagonal. The columns of interval i's two controls are read once for the
   eight products with the columns of two intervals j, j+1 (for an odd
   count, the last interval's twice). */
static void condense_hessian(nmpc* c)
{
    int i, j, m, k;
    for (i = 0; i < N; ++i) {
        nmpc_real* H0 = c->qp.H + i * NU * NMPC_NV;
        nmpc_real* H1 = H0 + NMPC_NV;
        for (j = 0; j <= i; j += 2) {
            const int next = j < i ? j + 1 : j;
            const nmpc_real* g0 = stacked(c->G, 0, i, i);
            const nmpc_real* g1 = stacked(c->G, 1, i, i);
            const nmpc_real* w0 = stacked(c->WG, 0, j, i);
            const nmpc_real* w1 = stacked(c->WG, 1, j, i);
            const nmpc_real* w0_next = stacked(c->WG, 0, next, i);
            const nmpc_real* w1_next = stacked(c->WG, 1, next, i);
            nmpc_real h00 = 0, h01 = 0, h10 = 0, h11 = 0, h00_next = 0, h01_next = 0, h10_next = 0, h11_next = 0;
            for (m = i; m < N; ++m, g0 += NB, g1 += NB, w0 += NB, w1 += NB, w0_next += NB, w1_next += NB) {
#pragma GCC unroll 8
                for (k = 0; k < NB; ++k) {
                    h00 += g0[k] * w0[k];
                    h00_next += g0[k] * w0_next[k];
                    h11 += g1[k] * w1[k];
                    h11_next += g1[k] * w1_next[k];
                }
#pragma GCC unroll 8
                for (k = 0; k < NMPC_SHARED; ++k) {
                    h01 += g0[k] * w1[k];
                    h01_next += g0[k] * w1_next[k];
                    h10 += g1[k] * w0[k];
                    h10_next += g1[k] * w0_next[k];
                }
            }
            H0[j * NU] = h00;
            H0[j * NU + 1] = h01;
            H1[j * NU] = h10;
            H1[j * NU + 1] = h11;
            H0[next * NU] = h00_next;
            H0[next * NU + 1] = h01_next;
            H1[next * NU] = h10_next;
            H1[next * NU + 1] = h11_next;
        }
        H0[i * NU] += nmpc_weight_R[0];
        H1[i * NU + 1] += nmpc_weight_R[1];
    }
}

/* Gradient: lambda_n = W_n (xbar_n - xref) + A_n' lambda_{n+1}, g_i = B_i' lambda_{i+1} + R w_i
   (lambda in a local array, which no store through c can alias). */
static void condense_gradient(nmpc* c, const nmpc_real* xref)
{
    nmpc_real lambda[NX];
    int i, r, l, a, k;
#pragma GCC unroll 8
    for (r = 0; r < NX; ++r) lambda[r] = nmpc_weight_P[r] * (c->x[N * NX + r] - xref[r]);
    for (i = N - 1; i >= 0; --i) {
        const nmpc_real* dx = c->dx + i * NX * NW;
        const nmpc_real* x = c->x + i * NX;
        nmpc_real now[NX];
        for (a = 0; a < NU; ++a) {
            const nmpc_real* B = stacked(c->G, a, i, i);
            nmpc_real sum = nmpc_weight_R[a] * c->w[i * NU + a];
#pragma GCC unroll 8
            for (k = 0; k < NB; ++k) sum += B[k] * lambda[c->reached[a][k]];
            c->qp.g[i * NU + a] = sum;
        }
        if (i == 0) break;
#pragma GCC unroll 8
        for (l = 0; l < NX; ++l) {
            nmpc_real sum = nmpc_weight_Q[l] * (x[l] - xref[l]);
#pragma GCC unroll 8
            for (r = 0; r < NX; ++r) sum += dx[r * NW + l] * lambda[r];
            now[l] = sum;
        }
#pragma GCC unroll 8
        for (l = 0; l < NX; ++l) lambda[l] = now[l];
    }
}

/* Bounds on w + dw, and the rows of G for the bounded states at every node
   (the entries past node m, and those of a control that does not reach the
   state, stay zero from nmpc_init). The previous QP's active set, shifted by
   one interval like the controls, is the QP's preferred set (its last
   interval keeps its own). */
static void condense_constraints(nmpc* c)
{
    const int bounds = 2 * NMPC_NV, rows = 2 * NMPC_NA; /* constraints of each kind */
    const unsigned char* active = c->solver.is_active;
    int m, j, b, i, k;
    for (k = 0; k < bounds; ++k) c->qp.preferred[k] = active[k + 2 * NU < bounds ? k + 2 * NU : k];
    for (k = 0; k < rows; ++k)
        c->qp.preferred[bounds + k] = active[bounds + (k + 2 * NMPC_NBX < rows ? k + 2 * NMPC_NBX : k)];
    c->qp.max_iterations = c->qp_iterations;
    c->qp.rows_first = 1;
    for (i = 0; i < NMPC_NV; ++i) {
        c->qp.lb[i] = -(nmpc_real)NMPC_DU_MAX - c->w[i];
        c->qp.ub[i] = (nmpc_real)NMPC_DU_MAX - c->w[i];
    }
    for (m = 0; m < N; ++m)
        for (b = 0; b < NMPC_NBX; ++b) {
            const int row = m * NMPC_NBX + b;
            const nmpc_real value = c->x[(m + 1) * NX + bounded_state[b]];
            nmpc_real* A = c->qp.A + row * NMPC_NV;
            for (i = 0; i < NU; ++i) {
                /* G_{m+1,j} of control i (consecutive j are (N - 1) NB apart);
                   a control that does not reach the state keeps the zeros of
                   nmpc_init */
                const int position = c->bound_position[b][i];
                const nmpc_real* G;
                if (position < 0) continue;
                G = stacked(c->G, i, 0, m) + position;
                for (j = 0; j <= m; ++j, G += (N - 1) * NB) A[j * NU + i] = *G;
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
    return c->qp_status == QP_STATUS_OK || c->qp_status == QP_STATUS_MAX_ITERATIONS ? NMPC_STATUS_OK : NMPC_STATUS_QP;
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
