/* Real-time iteration NMPC of the overhead crane (thesis section 6.8, eq.
   6.11): least-squares tracking over NMPC_N intervals of one sample time,
   single shooting with an irkgen integrator and its sensitivities, condensed
   to a dense QP in the control increments, solved by qp.h. One call of
   nmpc_rti per sample is one Gauss-Newton iteration (Diehl's real-time
   iteration); its four phases are separate functions so that callers can
   time them. C89, no allocation: the caller owns the nmpc struct. */
#ifndef NMPC_H
#define NMPC_H

#include "nmpc_config.h"
#include "qp.h"

/* State and control indices of models/crane.irk. */
enum { NMPC_XT, NMPC_VT, NMPC_XL, NMPC_VL, NMPC_PHI, NMPC_OMEGA, NMPC_UT, NMPC_UL };
enum { NMPC_DUT, NMPC_DUL };

/* Status codes of nmpc_rti (and of its phases). */
#define NMPC_STATUS_OK 0
#define NMPC_STATUS_INTEGRATOR 1 /* an integrator call failed: nmpc.integrator_status; the controls are unchanged */
#define NMPC_STATUS_QP 2         /* the QP failed: nmpc.qp_status; the controls are unchanged */
/* A QP that reaches its iteration limit (nmpc.qp_iterations) is not a failure: nmpc.qp_status is
   QP_STATUS_MAX_ITERATIONS, and the controls move by the QP's last iterate
   clipped into the bounds (qp_solve): every bound on w + dw holds, and so do
   the rows of uT and phi the QP added, which it adds before its bounds
   (qp_problem.rows_first); a row it had not reached is the plan's, revised
   at the next sample. */
#define NMPC_STATUS_BAD_INPUT 3  /* the measured state or the reference is not finite */
#define NMPC_STATUS_PATTERN 4    /* nmpc_init: the model's sensitivities do not have the pattern of nmpc_config.h */

/* The OCP's bounds (thesis eq. 6.11), chosen so that they become active in
   the example's reference change. */
#define NMPC_DU_MAX 10.0   /* |duT|, |duL|: rate of the velocity set points */
#define NMPC_UT_MAX 8.0    /* |uT|: the trolley's velocity set point (the acceleration input) */
#define NMPC_PHI_MAX 0.05 /* |phi|: the cable angle, rad */
/* The OCP bounds phi at its nodes only, on the model's one-step-per-sample
   prediction, linearised once per sample (RTI): between the nodes and through
   that error the plant's angle overshoots a bound the OCP keeps by up to
   3e-4 rad in the example. The OCP therefore keeps |phi| <= NMPC_PHI_MAX -
   NMPC_PHI_BACKOFF, so that the plant stays within NMPC_PHI_MAX. */
#define NMPC_PHI_BACKOFF 0.001

/* The OCP's diagonal weights: stage cost 1/2 |x - xref|^2_Q + 1/2 |w|^2_R at
   the nodes 1..N-1 and the controls, 1/2 |x_N - xref|^2_P at the end. */
extern const nmpc_real nmpc_weight_Q[NMPC_NX];
extern const nmpc_real nmpc_weight_P[NMPC_NX];
extern const nmpc_real nmpc_weight_R[NMPC_NU];

typedef struct nmpc_ {
    nmpc_real w[NMPC_NV];                                /* controls of the horizon, w[k*NU + i] */
    nmpc_real x[(NMPC_N + 1) * NMPC_NX];                 /* simulated states at the nodes, x[k*NX + i] */
    nmpc_real dx[NMPC_N * NMPC_NX * CRANE_NW];           /* interval k: d x_{k+1}/d(x_k, w_k), row-major NX x NW */
    /* Condensing works on compressed, stacked columns. Column i of B = dF/du
       can be nonzero only in the NMPC_REACHED rows reached[i] (its pattern,
       from the model's Jacobian in nmpc_init), and so can column i of every
       G_{m+1,j} = d x_{m+1} / d w_j. The NMPC_SHARED rows that both controls
       reach come first, in the same order for both. The column of control i
       at interval j over all later nodes, d x_{m+1}[reached[i][k]] / d w_j[i]
       for m >= j, is one contiguous vector:
       G[((i*N + j)*N + m - j)*NMPC_REACHED + k]. A Hessian entry is then one
       dot product of two such vectors, one of them weighted by W (WG), over
       the first NMPC_SHARED entries of every node for two different
       controls. */
    nmpc_real G[NMPC_NU * NMPC_N * NMPC_N * NMPC_REACHED];
    nmpc_real WG[NMPC_NU * NMPC_N * NMPC_N * NMPC_REACHED];
    nmpc_real weight[2][NMPC_NU][NMPC_REACHED];          /* Q (nodes 1..N-1), P (node N) of the reached rows */
    int reached[NMPC_NU][NMPC_REACHED];
    /* Position of each bounded state in each compressed column, or -1. */
    int bound_position[NMPC_NBX][NMPC_NU];
    qp_problem qp;
    qp_solver solver;
    int qp_iterations;                                   /* the QP's active-set changes per sample (nmpc_init: NMPC_QP_ITERATIONS) */
    crane_memory integrator;
    int integrator_status;
    int qp_status;
} nmpc;

/* Zero controls over the horizon; the sensitivities' pattern. Returns
   NMPC_STATUS_OK, or NMPC_STATUS_PATTERN when the model's is not the one
   nmpc_config.h was sized for (then the controller must not be used). */
int nmpc_init(nmpc* c);
/* Phase 1: integrates the horizon from x0 with the current controls, with the
   sensitivities of every interval. */
int nmpc_simulate(nmpc* c, const nmpc_real* x0);
/* Phase 2: condensing; the QP's Hessian, gradient and constraints in the
   increments of w for the reference state xref. */
void nmpc_condense(nmpc* c, const nmpc_real* xref);
/* Phase 3: the QP. */
int nmpc_solve_qp(nmpc* c);
/* Phase 4: w += the QP's increment (when qp_ok), writes the first control
   to u0 and shifts the horizon by one sample for the next iteration. */
void nmpc_apply_and_shift(nmpc* c, int qp_ok, nmpc_real* u0);
/* One real-time iteration: the four phases. u0 receives the control to apply
   now, also on a nonzero status (then the previous plan's, shifted). */
int nmpc_rti(nmpc* c, const nmpc_real* x0, const nmpc_real* xref, nmpc_real* u0);

#endif
