#include "reference.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <cvodes/cvodes.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>

#include "ode_callbacks.h"

namespace irkgen_test {
namespace {

// dS_j/dt = df/dx S_j + df/dw_j (the last term only for w = u, p).
int sensitivity_rhs(int ns, realtype t, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot, void* data, N_Vector,
                    N_Vector) {
  auto* d = static_cast<OdeUserData*>(data);
  const int nx = d->problem->nx, nw = d->problem->nw();
  d->problem->jacobian(t, N_VGetArrayPointer(y), d->u, d->p, d->jac.data());
  for (int j = 0; j < ns; ++j) {
    const double* s = N_VGetArrayPointer(yS[j]);
    double* out = N_VGetArrayPointer(ySdot[j]);
    for (int i = 0; i < nx; ++i) {
      double v = j >= nx ? d->jac[static_cast<std::size_t>(i * nw + j)] : 0.0;
      for (int k = 0; k < nx; ++k) v += d->jac[static_cast<std::size_t>(i * nw + k)] * s[k];
      out[i] = v;
    }
  }
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODES: ") + what + " failed with flag " + std::to_string(flag));
}

}  // namespace

// Every SUNDIALS object of one solver.
struct CvodesSolver::State {
  State(const OdeProblem& p, const ReferenceOptions& o)
      : problem(p), options(o), data{&problem, nullptr, nullptr, std::vector<double>(static_cast<std::size_t>(p.nx * p.nw()))} {
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = N_VNew_Serial(p.nx, ctx);
    N_VConst(0.0, y);
    mem = CVodeCreate(CV_BDF, ctx);
    A = SUNDenseMatrix(p.nx, p.nx, ctx);
    LS = SUNLinSol_Dense(y, A, ctx);
    if (o.sensitivities) yS = N_VCloneVectorArray(p.nw(), y);
  }
  ~State() {
    if (yS) N_VDestroyVectorArray(yS, problem.nw());
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  }

  OdeProblem problem;
  ReferenceOptions options;
  OdeUserData data;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector* yS = nullptr;
  void* mem = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  bool initialised = false;
};

CvodesSolver::CvodesSolver(const OdeProblem& problem, const ReferenceOptions& options)
    : state_(new State(problem, options)) {}

CvodesSolver::~CvodesSolver() { delete state_; }

ReferenceResult CvodesSolver::solve(double t0, double horizon, const std::vector<double>& x0,
                                    const std::vector<double>& u, const std::vector<double>& p) {
  State& s = *state_;
  const int nx = s.problem.nx, nw = s.problem.nw();
  s.data.u = u.data();
  s.data.p = p.data();
  for (int i = 0; i < nx; ++i) NV_Ith_S(s.y, i) = x0[static_cast<std::size_t>(i)];
  if (s.options.sensitivities)
    for (int j = 0; j < nw; ++j) {
      N_VConst(0.0, s.yS[j]);
      if (j < nx) NV_Ith_S(s.yS[j], j) = 1.0;
    }
  if (!s.initialised) {
    check(CVodeInit(s.mem, ode_rhs, t0, s.y), "CVodeInit");
    check(CVodeSetUserData(s.mem, &s.data), "CVodeSetUserData");
    check(CVodeSStolerances(s.mem, s.options.rtol, s.options.atol), "CVodeSStolerances");
    check(CVodeSetLinearSolver(s.mem, s.LS, s.A), "CVodeSetLinearSolver");
    check(CVodeSetJacFn(s.mem, ode_jacobian), "CVodeSetJacFn");
    check(CVodeSetMaxNumSteps(s.mem, s.options.max_steps), "CVodeSetMaxNumSteps");
    if (s.options.sensitivities) {
      check(CVodeSensInit(s.mem, nw, s.options.staggered ? CV_STAGGERED : CV_SIMULTANEOUS, sensitivity_rhs, s.yS),
            "CVodeSensInit");
      check(CVodeSensEEtolerances(s.mem), "CVodeSensEEtolerances");
      check(CVodeSetSensErrCon(s.mem, s.options.sensitivity_error_control ? SUNTRUE : SUNFALSE), "CVodeSetSensErrCon");
    }
    s.initialised = true;
  } else {
    check(CVodeReInit(s.mem, t0, s.y), "CVodeReInit");
    if (s.options.sensitivities)
      check(CVodeSensReInit(s.mem, s.options.staggered ? CV_STAGGERED : CV_SIMULTANEOUS, s.yS), "CVodeSensReInit");
  }
  check(CVodeSetStopTime(s.mem, t0 + horizon), "CVodeSetStopTime");
  realtype t = t0;
  check(CVode(s.mem, t0 + horizon, s.y, &t, CV_NORMAL), "CVode");
  ReferenceResult result;
  result.x.assign(N_VGetArrayPointer(s.y), N_VGetArrayPointer(s.y) + nx);
  if (s.options.sensitivities) {
    check(CVodeGetSens(s.mem, &t, s.yS), "CVodeGetSens");
    result.dx.assign(static_cast<std::size_t>(nx * nw), 0.0);
    for (int j = 0; j < nw; ++j)
      for (int i = 0; i < nx; ++i) result.dx[static_cast<std::size_t>(i * nw + j)] = NV_Ith_S(s.yS[j], i);
  }
  check(CVodeGetNumSteps(s.mem, &result.steps), "CVodeGetNumSteps");
  return result;
}

ReferenceResult cvodes_solve(const OdeProblem& problem, double t0, double horizon, const std::vector<double>& x0,
                             const std::vector<double>& u, const std::vector<double>& p,
                             const ReferenceOptions& options) {
  CvodesSolver solver(problem, options);
  return solver.solve(t0, horizon, x0, u, p);
}

double max_relative_error(const std::vector<double>& x, const std::vector<double>& ref) {
  double worst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) worst = std::fmax(worst, std::fabs(x[i] - ref[i]) / std::fabs(ref[i]));
  return worst;
}

}  // namespace irkgen_test
