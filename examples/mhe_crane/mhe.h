/* Moving horizon estimation of the overhead crane with multi-rate
   measurements (thesis chapters 1 and 5): Gauss-Newton real-time iterations
   (one per sample) over a window of MHE_N intervals, single shooting with an
   irkgen integrator, its sensitivities and the sensitivities of its
   continuous output. The unknowns are the state at the window's start and
   one disturbance vector (wT, wL) per interval; the least-squares cost is

     |x_0 - xbar|^2_P  +  sum_k |w_k|^2_Q
     + sum over the high-rate instants |omega(t) - y_gyro(t)|^2_{R_high}
     + sum over the interval ends     |h(x_k) - y_low_k|^2_{R_low}

   with xbar the arrival cost's mean: the previous window's estimate of its
   second node (P fixed: the arrival cost is the prior of a filter whose
   covariance is not propagated). C89, no allocation: the caller owns the
   mhe struct.

   The Gauss-Newton step is an LQ problem in (dx_k, dw_k) with the linearised
   dynamics dx_{k+1} = A_k dx_k + B_k dw_k (the integrator's sensitivities),
   solved by a backward Riccati recursion and a forward pass: O(MHE_N)
   instead of the O(MHE_N^2) of condensing into dz. */
#ifndef MHE_H
#define MHE_H

#include "mhe_config.h"

/* State and control indices of models/crane_mhe.irk. */
enum { MHE_XT, MHE_VT, MHE_XL, MHE_VL, MHE_PHI, MHE_OMEGA, MHE_UT, MHE_UL };

/* Status codes of mhe_estimate. */
#define MHE_STATUS_OK 0
#define MHE_STATUS_INTEGRATOR 1 /* an integrator call failed: mhe.integrator_status; the estimates are unchanged */
#define MHE_STATUS_SINGULAR 2   /* the Gauss-Newton matrix is not numerically positive definite */
#define MHE_STATUS_BAD_INPUT 3  /* a measurement or control pushed was not finite */

/* The sensors' and the disturbances' standard deviations (the scenario draws
   its noise from them, the estimator weighs by their inverse squares). */
extern const double mhe_sigma_gyro;               /* the gyro */
extern const double mhe_sigma_low[MHE_NY_LOW];    /* xT, xL, phi, uT, uL */
extern const double mhe_sigma_w[MHE_ND];          /* an interval's mean disturbance */
extern const double mhe_sigma_arrival[MHE_NX];    /* the arrival cost */
/* The states the low-rate sensors measure, in mhe_sigma_low's order. */
extern const int mhe_low_state[MHE_NY_LOW];

typedef struct mhe_ {
    /* The window's data, oldest first (mhe_push). */
    mhe_real u[MHE_N][MHE_NC];                          /* known controls of each interval */
    mhe_real high[MHE_N][MHE_HIGH_RATE];                /* gyro samples, sample j at (j + 1) / MHE_HIGH_RATE of the interval */
    mhe_real low[MHE_N + 1][MHE_NY_LOW];                /* low-rate samples at the interval ends */
    int count;                                          /* intervals in the window: it grows to MHE_N */
    /* The estimates. */
    mhe_real x0[MHE_NX];                                /* the state at the window's start */
    mhe_real w[MHE_N][MHE_ND];                          /* each interval's disturbances */
    mhe_real arrival[MHE_NX];                           /* the arrival cost's mean */
    mhe_real estimate[MHE_NX];                          /* the state at the window's end: the current one */
    mhe_real next_x0[MHE_NX];                           /* the estimate of the second node, the next window's x0 */
    /* The inverse squares of the deviations in mhe_real (mhe_init). */
    mhe_real weight_gyro, weight_low[MHE_NY_LOW], weight_w[MHE_ND], weight_arrival[MHE_NX];
    /* Workspace: the linearised window, interval k's map and cost in
       (dx_k, dw_k), then the Riccati recursion's gains. */
    mhe_real x[MHE_N + 1][MHE_NX];                      /* the simulated nodes */
    mhe_real G[MHE_N][MHE_NX][MHE_NL];                  /* interval k's map d x_{k+1} / d(x_k, w_k) = [A_k B_k] */
    mhe_real gyro[MHE_N][MHE_POINTS];                   /* the predicted gyro points */
    mhe_real dgyro[MHE_N][MHE_POINTS][MHE_NL];          /* and their rows d omega / d(x_k, w_k) */
    mhe_real dx[MHE_NX * CRANE_MHE_NW];                 /* a call's sensitivities */
#if MHE_CALLS == 1
    mhe_real dy[MHE_POINTS * CRANE_MHE_NW];             /* a call's output sensitivities */
#endif
    mhe_real S[MHE_N + 1][MHE_NL][MHE_NL];              /* interval k's Gauss-Newton block in (dx_k, dw_k), lower triangle; S[count] the last node's */
    mhe_real s[MHE_N + 1][MHE_NL];                      /* and its gradient */
    mhe_real K[MHE_N][MHE_ND][MHE_NX];                  /* dw_k = K_k dx_k + kappa_k */
    mhe_real kappa[MHE_N][MHE_ND];
    mhe_real P[MHE_NX][MHE_NX];                         /* the cost-to-go's Hessian, then its Cholesky factor */
    mhe_real p[MHE_NX];                                 /* and its gradient */
    mhe_real step[MHE_N + 1][MHE_NX];                   /* dx_k */
    crane_mhe_memory integrator;
    int integrator_status;
} mhe;

/* An empty window starting from the guess x_guess[NX] with the low-rate
   samples low0[NY_LOW] at its start. */
void mhe_init(mhe* m, const mhe_real* x_guess, const mhe_real* low0);
/* Appends an interval: its known controls u[NC], its gyro samples
   high[HIGH_RATE] and the low-rate samples at its end low[NY_LOW].
   A full window first drops its oldest interval (x0 and the arrival cost's
   mean become the last estimate of the second node). Returns
   MHE_STATUS_BAD_INPUT (and appends nothing) on a non-finite value. */
int mhe_push(mhe* m, const mhe_real* u, const mhe_real* high, const mhe_real* low);
/* One Gauss-Newton iteration over the window: mhe.estimate is then the
   current state's estimate. Returns an MHE_STATUS_ code (an integrator
   failure ends the iteration at once, the estimates unchanged). Timed
   (timing.h) as two regions: the integrator calls over the window with, for
   MHE_CALLS > 1, the chaining of their sensitivities over each interval
   (TIMING_INTEGRATION); then the folding of the gyro points into the
   intervals' costs, the Riccati recursion and the update
   (TIMING_LINEAR_ALGEBRA). */
int mhe_estimate(mhe* m);

#endif
