#include "adjoint_reference.h"

#include <stdexcept>
#include <string>

#include <cvodes/cvodes.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>

#include "ode_callbacks.h"

namespace irkgen_test {
namespace {

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODEA: ") + what + " failed with flag " + std::to_string(flag));
}

// d(lambda, mu)/dt = -(df/dx, df/d(u,p))^T lambda at the forward solution y.
int backward_rhs(realtype t, N_Vector y, N_Vector yB, N_Vector yBdot, void* data) {
  auto* d = static_cast<OdeUserData*>(data);
  const int nx = d->problem->nx, nw = d->problem->nw();
  d->problem->jacobian(t, N_VGetArrayPointer(y), d->u, d->p, d->jac.data());
  const double* lambda = N_VGetArrayPointer(yB);
  double* out = N_VGetArrayPointer(yBdot);
  for (int c = 0; c < nw; ++c) {
    double v = 0;
    for (int i = 0; i < nx; ++i) v -= d->jac[static_cast<std::size_t>(i * nw + c)] * lambda[i];
    out[c] = v;
  }
  return 0;
}

// Its Jacobian in (lambda, mu): -(df/dx, df/d(u,p))^T in the columns of lambda.
int backward_jacobian(realtype t, N_Vector y, N_Vector, N_Vector, SUNMatrix JB, void* data, N_Vector, N_Vector,
                      N_Vector) {
  auto* d = static_cast<OdeUserData*>(data);
  const int nx = d->problem->nx, nw = d->problem->nw();
  d->problem->jacobian(t, N_VGetArrayPointer(y), d->u, d->p, d->jac.data());
  for (int c = 0; c < nw; ++c)
    for (int i = 0; i < nw; ++i) SM_ELEMENT_D(JB, c, i) = i < nx ? -d->jac[static_cast<std::size_t>(i * nw + c)] : 0.0;
  return 0;
}

}  // namespace

// The SUNDIALS objects of the forward and the backward problem, freed together.
struct Objects {
  Objects(int nx, int nw) {
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = N_VNew_Serial(nx, ctx);
    yB = N_VNew_Serial(nw, ctx);
    A = SUNDenseMatrix(nx, nx, ctx);
    AB = SUNDenseMatrix(nw, nw, ctx);
    LS = SUNLinSol_Dense(y, A, ctx);
    LSB = SUNLinSol_Dense(yB, AB, ctx);
    mem = CVodeCreate(CV_BDF, ctx);
  }
  ~Objects() {
    CVodeFree(&mem);
    SUNLinSolFree(LSB);
    SUNLinSolFree(LS);
    SUNMatDestroy(AB);
    SUNMatDestroy(A);
    N_VDestroy(yB);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  }
  Objects(const Objects&) = delete;
  Objects& operator=(const Objects&) = delete;

  SUNContext ctx = nullptr;
  N_Vector y = nullptr, yB = nullptr;
  SUNMatrix A = nullptr, AB = nullptr;
  SUNLinearSolver LS = nullptr, LSB = nullptr;
  void* mem = nullptr;
};

AdjointReferenceResult cvodes_adjoint(const OdeProblem& problem, double t0, double horizon,
                                      const std::vector<double>& x0, const std::vector<double>& u,
                                      const std::vector<double>& p, const std::vector<double>& seed, double tol) {
  const int nx = problem.nx, nw = problem.nw();
  OdeUserData data{&problem, u.data(), p.data(), std::vector<double>(static_cast<std::size_t>(nx * nw))};
  Objects o(nx, nw);
  void* mem = o.mem;
  AdjointReferenceResult result;
  for (int i = 0; i < nx; ++i) NV_Ith_S(o.y, i) = x0[static_cast<std::size_t>(i)];
  check(CVodeInit(mem, ode_rhs, t0, o.y), "CVodeInit");
  check(CVodeSetUserData(mem, &data), "CVodeSetUserData");
  check(CVodeSStolerances(mem, tol, tol), "CVodeSStolerances");
  check(CVodeSetLinearSolver(mem, o.LS, o.A), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(mem, ode_jacobian), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(mem, 1000000), "CVodeSetMaxNumSteps");
  check(CVodeAdjInit(mem, 100, CV_HERMITE), "CVodeAdjInit");
  realtype t = t0;
  int checkpoints = 0;
  check(CVodeF(mem, t0 + horizon, o.y, &t, CV_NORMAL, &checkpoints), "CVodeF");
  result.x.assign(N_VGetArrayPointer(o.y), N_VGetArrayPointer(o.y) + nx);
  int which = 0;
  N_VConst(0.0, o.yB);
  for (int i = 0; i < nx; ++i) NV_Ith_S(o.yB, i) = seed[static_cast<std::size_t>(i)];
  check(CVodeCreateB(mem, CV_BDF, &which), "CVodeCreateB");
  check(CVodeInitB(mem, which, backward_rhs, t0 + horizon, o.yB), "CVodeInitB");
  check(CVodeSetUserDataB(mem, which, &data), "CVodeSetUserDataB");
  check(CVodeSStolerancesB(mem, which, tol, tol), "CVodeSStolerancesB");
  check(CVodeSetLinearSolverB(mem, which, o.LSB, o.AB), "CVodeSetLinearSolverB");
  check(CVodeSetJacFnB(mem, which, backward_jacobian), "CVodeSetJacFnB");
  check(CVodeSetMaxNumStepsB(mem, which, 1000000), "CVodeSetMaxNumStepsB");
  check(CVodeB(mem, t0, CV_NORMAL), "CVodeB");
  check(CVodeGetB(mem, which, &t, o.yB), "CVodeGetB");
  result.adj.assign(N_VGetArrayPointer(o.yB), N_VGetArrayPointer(o.yB) + nw);
  return result;
}

}  // namespace irkgen_test
