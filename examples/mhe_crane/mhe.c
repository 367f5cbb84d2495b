/* Moving horizon estimation of the crane (mhe.h): the Gauss-Newton step as
   an LQ problem. Interval k's cost in its local unknowns (dx_k, dw_k) is
   1/2 (dx, dw)' S_k (dx, dw) + s_k' (dx, dw): the gyro values folded with
   the sensitivities of the continuous output (thesis Alg. 5.2), the
   disturbances' prior, and the low-rate samples at node k (at node 0 also
   the arrival cost); the last node's low-rate samples are S[count]. */
#include <math.h>

#include "mhe.h"
#include "timing.h"

#define NX MHE_NX
#define NL MHE_NL
#define NW CRANE_MHE_NW
#define POINTS MHE_POINTS

/* Sensor noise of typical parts: a MEMS gyro at 250 Hz, 1 mm-class
   encoders, a camera's cable angle, the drives' set points read back; the
   disturbances are those of the scenario's plant (scenario.c),
   whose 20 ms values an interval averages over five. */
const double mhe_sigma_gyro = 0.005;
const double mhe_sigma_low[MHE_NY_LOW] = {0.002, 0.002, 0.01, 0.001, 0.001};
const double mhe_sigma_w[MHE_ND] = {0.3 / 2.2360679774997898, 0.1 / 2.2360679774997898};
const double mhe_sigma_arrival[MHE_NX] = {0.01, 0.05, 0.01, 0.05, 0.01, 0.05, 0.01, 0.01};
const int mhe_low_state[MHE_NY_LOW] = {MHE_XT, MHE_XL, MHE_PHI, MHE_UT, MHE_UL};

static int is_finite(mhe_real v)
{
    return v == v && v - v == v - v;
}

static int all_finite(const mhe_real* v, int n)
{
    mhe_real sum = 0;
    int i;
    for (i = 0; i < n; ++i) sum += v[i];
    return is_finite(sum);
}

/* 1 / sigma^2 in mhe_real. */
static void weights(mhe_real* weight, const double* sigma, int n)
{
    int i;
    for (i = 0; i < n; ++i) weight[i] = (mhe_real)(1 / (sigma[i] * sigma[i]));
}

void mhe_init(mhe* m, const mhe_real* x_guess, const mhe_real* low0)
{
    int i, k;
    weights(&m->weight_gyro, &mhe_sigma_gyro, 1);
    weights(m->weight_low, mhe_sigma_low, MHE_NY_LOW);
    weights(m->weight_w, mhe_sigma_w, MHE_ND);
    weights(m->weight_arrival, mhe_sigma_arrival, MHE_NX);
    m->count = 0;
    for (i = 0; i < NX; ++i) m->x0[i] = m->arrival[i] = m->estimate[i] = m->next_x0[i] = x_guess[i];
    for (k = 0; k < MHE_N; ++k)
        for (i = 0; i < MHE_ND; ++i) m->w[k][i] = 0;
    for (i = 0; i < MHE_NY_LOW; ++i) m->low[0][i] = low0[i];
    m->integrator_status = 0;
    crane_mhe_init(&m->integrator);
}

/* Drops the oldest interval: the window starts at its second node. */
static void shift(mhe* m)
{
    int k, i, j;
    for (i = 0; i < NX; ++i) m->x0[i] = m->arrival[i] = m->next_x0[i];
    for (k = 0; k + 1 < m->count; ++k) {
        for (i = 0; i < MHE_NC; ++i) m->u[k][i] = m->u[k + 1][i];
        for (i = 0; i < MHE_ND; ++i) m->w[k][i] = m->w[k + 1][i];
        for (j = 0; j < MHE_HIGH_RATE; ++j) m->high[k][j] = m->high[k + 1][j];
    }
    for (k = 0; k < m->count; ++k)
        for (i = 0; i < MHE_NY_LOW; ++i) m->low[k][i] = m->low[k + 1][i];
    --m->count;
}

int mhe_push(mhe* m, const mhe_real* u, const mhe_real* high, const mhe_real* low)
{
    int k, i;
    if (!all_finite(u, MHE_NC) || !all_finite(high, MHE_HIGH_RATE) || !all_finite(low, MHE_NY_LOW))
        return MHE_STATUS_BAD_INPUT;
    if (m->count == MHE_N) shift(m);
    k = m->count++;
    for (i = 0; i < MHE_NC; ++i) m->u[k][i] = u[i];
    /* The new interval's disturbances start from the last one's. */
    for (i = 0; i < MHE_ND; ++i) m->w[k][i] = k > 0 ? m->w[k - 1][i] : 0;
    for (i = 0; i < MHE_HIGH_RATE; ++i) m->high[k][i] = high[i];
    for (i = 0; i < MHE_NY_LOW; ++i) m->low[k + 1][i] = low[i];
    return MHE_STATUS_OK;
}

/* Column a of the local unknowns (x, w) in the integrator's w = (x0, u):
   the disturbances are its last controls. */
#define LOCAL_COLUMN(a) ((a) < NX ? (a) : NX + MHE_NC + (a) - NX)

/* Interval k by the integrator: G[k] = d x_{k+1} / d(x_k, w_k) and the gyro
   points with their rows in (x_k, w_k). With one call, its sensitivities
   and the output group's; with MHE_CALLS, each call's end is a gyro point,
   and its sensitivities are chained over the interval (G the chain so far).
   Returns the integrator's status. */
static int integrate_interval(mhe* m, int k)
{
    mhe_real u[CRANE_MHE_NU];
    int status, a, r;
    u[0] = m->u[k][0];
    u[1] = m->u[k][1];
    u[2] = m->w[k][0];
    u[3] = m->w[k][1];
#if MHE_CALLS == 1
    status = crane_mhe_integrate(&m->integrator, (mhe_real)(k * CRANE_MHE_HORIZON), m->x[k], u, 0, m->x[k + 1], m->dx,
                                 m->gyro[k], m->dy);
    if (status != CRANE_MHE_STATUS_OK) return status;
    for (r = 0; r < POINTS; ++r)
#pragma GCC unroll 16
        for (a = 0; a < NL; ++a) m->dgyro[k][r][a] = m->dy[r * NW + LOCAL_COLUMN(a)];
    for (r = 0; r < NX; ++r)
#pragma GCC unroll 16
        for (a = 0; a < NL; ++a) m->G[k][r][a] = m->dx[r * NW + LOCAL_COLUMN(a)];
#else
    {
        mhe_real x[NX];
        int c, q;
        for (r = 0; r < NX; ++r) {
            x[r] = m->x[k][r];
            for (a = 0; a < NL; ++a) m->G[k][r][a] = (mhe_real)(r == a);
        }
        for (c = 0; c < MHE_CALLS; ++c) {
            mhe_real next[NX][NL];
            status = crane_mhe_integrate(&m->integrator, (mhe_real)((k * MHE_CALLS + c) * CRANE_MHE_HORIZON), x, u, 0,
                                         x, m->dx);
            if (status != CRANE_MHE_STATUS_OK) return status;
            for (r = 0; r < NX; ++r)
#pragma GCC unroll 16
                for (a = 0; a < NL; ++a) {
                    mhe_real sum = a < NX ? 0 : m->dx[r * NW + LOCAL_COLUMN(a)];
#pragma GCC unroll 16
                    for (q = 0; q < NX; ++q) sum += m->dx[r * NW + q] * m->G[k][q][a];
                    next[r][a] = sum;
                }
            for (r = 0; r < NX; ++r)
                for (a = 0; a < NL; ++a) m->G[k][r][a] = next[r][a];
            m->gyro[k][c] = x[MHE_OMEGA];
            for (a = 0; a < NL; ++a) m->dgyro[k][c][a] = m->G[k][MHE_OMEGA][a];
        }
        for (r = 0; r < NX; ++r) m->x[k + 1][r] = x[r];
    }
#endif
    return CRANE_MHE_STATUS_OK;
}

/* The low-rate samples at node k into the state block of its cost. */
static void add_low(mhe* m, int k)
{
    int r;
    for (r = 0; r < MHE_NY_LOW; ++r) {
        const int state = mhe_low_state[r];
        m->S[k][state][state] += m->weight_low[r];
        m->s[k][state] += m->weight_low[r] * (m->x[k][state] - m->low[k][r]);
    }
}

/* Interval k's gyro points into its cost, S_k += c c' / sigma^2 and s_k +=
   c r / sigma^2 for each point's row c and residual r, and the
   disturbances' prior. A row of S at a time over all points, its entries in
   registers (the loops fully unrolled: constant trip counts). */
static void fold_interval(mhe* m, int k)
{
    mhe_real residual[POINTS], weight = m->weight_gyro;
    int a, b, p, j;
    for (p = 0; p < POINTS; ++p) {
        mhe_real measured;
        if (MHE_AVERAGE) {
            /* The interval's samples averaged: one value with 1/HIGH_RATE of the variance. */
            measured = 0;
            for (j = 0; j < MHE_HIGH_RATE; ++j) measured += m->high[k][j];
            measured /= (mhe_real)MHE_HIGH_RATE;
            weight = m->weight_gyro * (mhe_real)MHE_HIGH_RATE;
        } else {
            measured = m->high[k][p];
        }
        residual[p] = weight * (m->gyro[k][p] - measured);
    }
#pragma GCC unroll 16
    for (a = 0; a < NL; ++a) {
        mhe_real row[NL], gradient = 0;
#pragma GCC unroll 16
        for (b = 0; b <= a; ++b) row[b] = 0;
        for (p = 0; p < POINTS; ++p) {
            const mhe_real* c = m->dgyro[k][p];
            const mhe_real wc = weight * c[a];
            gradient += c[a] * residual[p];
#pragma GCC unroll 16
            for (b = 0; b <= a; ++b) row[b] += wc * c[b];
        }
        m->s[k][a] += gradient;
#pragma GCC unroll 16
        for (b = 0; b <= a; ++b) m->S[k][a][b] += row[b];
    }
    for (a = 0; a < MHE_ND; ++a) {
        m->S[k][NX + a][NX + a] += m->weight_w[a];
        m->s[k][NX + a] += m->weight_w[a] * m->w[k][a];
    }
}

/* The backward Riccati recursion over the window: with the cost-to-go
   1/2 dx' P dx + p' dx of node k + 1 and G = G[k], Q = S_k + G' P G,
   q = s_k + G' p; the disturbances' minimiser dw = K dx + kappa with
   K = -Q_ww^-1 Q_wx, kappa = -Q_ww^-1 q_w, and node k's cost-to-go
   P = Q_xx + Q_xw K, p = q_x + Q_xw kappa. Returns 0 when a Q_ww (2 x 2)
   is not positive definite. */
static int backward(mhe* m)
{
    int k, a, b, r;
    for (a = 0; a < NX; ++a) {
        m->p[a] = m->s[m->count][a];
        for (b = 0; b < NX; ++b) m->P[a][b] = a >= b ? m->S[m->count][a][b] : m->S[m->count][b][a];
    }
    for (k = m->count - 1; k >= 0; --k) {
        mhe_real(*G)[NL] = m->G[k];
        mhe_real PG[NX][NL], Q[NL][NL], q[NL], det, inverse[2][2];
        for (r = 0; r < NX; ++r)
#pragma GCC unroll 16
            for (a = 0; a < NL; ++a) {
                mhe_real sum = 0;
#pragma GCC unroll 16
                for (b = 0; b < NX; ++b) sum += m->P[r][b] * G[b][a];
                PG[r][a] = sum;
            }
        for (a = 0; a < NL; ++a) {
            mhe_real sum = m->s[k][a];
#pragma GCC unroll 16
            for (r = 0; r < NX; ++r) sum += G[r][a] * m->p[r];
            q[a] = sum;
            for (b = 0; b <= a; ++b) {
                mhe_real h = m->S[k][a][b];
#pragma GCC unroll 16
                for (r = 0; r < NX; ++r) h += G[r][a] * PG[r][b];
                Q[a][b] = Q[b][a] = h;
            }
        }
        det = Q[NX][NX] * Q[NX + 1][NX + 1] - Q[NX][NX + 1] * Q[NX + 1][NX];
        if (!(Q[NX][NX] > 0) || !(det > 0)) return 0;
        inverse[0][0] = Q[NX + 1][NX + 1] / det;
        inverse[1][1] = Q[NX][NX] / det;
        inverse[0][1] = inverse[1][0] = -Q[NX][NX + 1] / det;
        for (a = 0; a < MHE_ND; ++a) {
#pragma GCC unroll 16
            for (b = 0; b < NX; ++b) m->K[k][a][b] = -(inverse[a][0] * Q[NX][b] + inverse[a][1] * Q[NX + 1][b]);
            m->kappa[k][a] = -(inverse[a][0] * q[NX] + inverse[a][1] * q[NX + 1]);
        }
        for (a = 0; a < NX; ++a) {
            m->p[a] = q[a] + Q[a][NX] * m->kappa[k][0] + Q[a][NX + 1] * m->kappa[k][1];
#pragma GCC unroll 16
            for (b = 0; b < NX; ++b) m->P[a][b] = Q[a][b] + Q[a][NX] * m->K[k][0][b] + Q[a][NX + 1] * m->K[k][1][b];
        }
    }
    return 1;
}

/* dx_0 = -P^-1 p by Cholesky (P = L L' in place), then the forward pass
   dw_k = K_k dx_k + kappa_k, dx_{k+1} = G_k (dx_k, dw_k). Returns 0 when P
   is not positive definite. */
static int forward(mhe* m)
{
    mhe_real* d = m->step[0];
    int i, j, k, r;
    for (j = 0; j < NX; ++j) {
        mhe_real pivot = m->P[j][j];
        for (k = 0; k < j; ++k) pivot -= m->P[j][k] * m->P[j][k];
        if (!(pivot > 0)) return 0;
        m->P[j][j] = (mhe_real)MHE_SQRT(pivot);
        for (i = j + 1; i < NX; ++i) {
            mhe_real sum = m->P[i][j];
            for (k = 0; k < j; ++k) sum -= m->P[i][k] * m->P[j][k];
            m->P[i][j] = sum / m->P[j][j];
        }
    }
    for (i = 0; i < NX; ++i) {
        mhe_real sum = -m->p[i];
        for (k = 0; k < i; ++k) sum -= m->P[i][k] * d[k];
        d[i] = sum / m->P[i][i];
    }
    for (i = NX - 1; i >= 0; --i) {
        mhe_real sum = d[i];
        for (k = i + 1; k < NX; ++k) sum -= m->P[k][i] * d[k];
        d[i] = sum / m->P[i][i];
    }
    for (k = 0; k < m->count; ++k) {
        mhe_real local[NL];
        for (j = 0; j < NX; ++j) local[j] = m->step[k][j];
        for (i = 0; i < MHE_ND; ++i) {
            mhe_real sum = m->kappa[k][i];
#pragma GCC unroll 16
            for (j = 0; j < NX; ++j) sum += m->K[k][i][j] * local[j];
            local[NX + i] = sum;
            m->w[k][i] += sum;
        }
        for (r = 0; r < NX; ++r) {
            mhe_real sum = 0;
#pragma GCC unroll 16
            for (j = 0; j < NL; ++j) sum += m->G[k][r][j] * local[j];
            m->step[k + 1][r] = sum;
        }
    }
    return 1;
}

int mhe_estimate(mhe* m)
{
    int k, i, a, b;
    for (k = 0; k <= m->count; ++k)
        for (a = 0; a < NL; ++a) {
            m->s[k][a] = 0;
            for (b = 0; b < NL; ++b) m->S[k][a][b] = 0;
        }
    for (i = 0; i < NX; ++i) {
        m->x[0][i] = m->x0[i];
        m->S[0][i][i] += m->weight_arrival[i];
        m->s[0][i] += m->weight_arrival[i] * (m->x0[i] - m->arrival[i]);
    }
    timing_begin(TIMING_INTEGRATION);
    for (k = 0; k < m->count; ++k) {
        m->integrator_status = integrate_interval(m, k);
        if (m->integrator_status != CRANE_MHE_STATUS_OK) break;
    }
    timing_end(TIMING_INTEGRATION);
    timing_begin(TIMING_LINEAR_ALGEBRA);
    if (m->integrator_status != CRANE_MHE_STATUS_OK) {
        timing_end(TIMING_LINEAR_ALGEBRA);
        return MHE_STATUS_INTEGRATOR;
    }
    add_low(m, 0);
    for (k = 0; k < m->count; ++k) {
        fold_interval(m, k);
        add_low(m, k + 1);
    }
    if (!backward(m) || !forward(m)) {
        timing_end(TIMING_LINEAR_ALGEBRA);
        return MHE_STATUS_SINGULAR;
    }
    for (i = 0; i < NX; ++i) {
        m->x0[i] += m->step[0][i];
        m->estimate[i] = m->x[m->count][i] + m->step[m->count][i];
        m->next_x0[i] = m->x[m->count > 0][i] + m->step[m->count > 0][i];
    }
    timing_end(TIMING_LINEAR_ALGEBRA);
    return MHE_STATUS_OK;
}
