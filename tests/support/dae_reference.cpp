#include "dae_reference.h"

#include <stdexcept>
#include <string>

#include <idas/idas.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace irkgen_test {
namespace {

struct UserData {
  const DaeProblem* problem;
  const double* u;
  const double* p;
  std::vector<double> jac;  // scratch, (nx + nz) x nv
};

// y = (x, z), y' = (xdot, zdot); the equations do not contain zdot.
void evaluate_jacobian(UserData& d, realtype t, N_Vector y, N_Vector yp) {
  const double* yv = N_VGetArrayPointer(y);
  d.problem->jacobian(t, N_VGetArrayPointer(yp), yv, yv + d.problem->nx, d.u, d.p, d.jac.data());
}

int residual(realtype t, N_Vector y, N_Vector yp, N_Vector res, void* data) {
  auto* d = static_cast<UserData*>(data);
  const double* yv = N_VGetArrayPointer(y);
  d->problem->residual(t, N_VGetArrayPointer(yp), yv, yv + d->problem->nx, d->u, d->p, N_VGetArrayPointer(res));
  return 0;
}

// Jacobian column of y_j (x then z) and of y'_j (xdot; zdot has none).
int y_column(const DaeProblem& p, int j) { return j < p.nx ? p.nx + j : 2 * p.nx + (j - p.nx); }

int jacobian(realtype t, realtype cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
             N_Vector) {
  auto* d = static_cast<UserData*>(data);
  const DaeProblem& p = *d->problem;
  const int ny = p.nx + p.nz, nv = p.nv();
  evaluate_jacobian(*d, t, y, yp);
  for (int i = 0; i < ny; ++i)
    for (int j = 0; j < ny; ++j) {
      double v = d->jac[static_cast<std::size_t>(i * nv + y_column(p, j))];
      if (j < p.nx) v += cj * d->jac[static_cast<std::size_t>(i * nv + j)];
      SM_ELEMENT_D(J, i, j) = v;
    }
  return 0;
}

// resS_j = F_y yS_j + F_y' ypS_j + F_w_j (the last for w = u, p).
int sensitivity_residual(int ns, realtype t, N_Vector y, N_Vector yp, N_Vector, N_Vector* yS, N_Vector* ypS,
                         N_Vector* resS, void* data, N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<UserData*>(data);
  const DaeProblem& p = *d->problem;
  const int ny = p.nx + p.nz, nv = p.nv();
  evaluate_jacobian(*d, t, y, yp);
  for (int j = 0; j < ns; ++j) {
    const double* s = N_VGetArrayPointer(yS[j]);
    const double* sp = N_VGetArrayPointer(ypS[j]);
    double* out = N_VGetArrayPointer(resS[j]);
    for (int i = 0; i < ny; ++i) {
      const double* row = d->jac.data() + static_cast<std::size_t>(i * nv);
      double v = j >= p.nx ? row[2 * p.nx + p.nz + (j - p.nx)] : 0.0;
      for (int k = 0; k < ny; ++k) v += row[y_column(p, k)] * s[k];
      for (int k = 0; k < p.nx; ++k) v += row[k] * sp[k];
      out[i] = v;
    }
  }
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("IDAS: ") + what + " failed with flag " + std::to_string(flag));
}

}  // namespace

struct IdasSolver::State {
  State(const DaeProblem& p, const ReferenceOptions& o)
      : problem(p), options(o), data{&problem, nullptr, nullptr, std::vector<double>(static_cast<std::size_t>((p.nx + p.nz) * p.nv()))} {
    const int ny = p.nx + p.nz;
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = N_VNew_Serial(ny, ctx);
    yp = N_VClone(y);
    id = N_VClone(y);
    for (int i = 0; i < ny; ++i) NV_Ith_S(id, i) = i < p.nx ? 1.0 : 0.0;
    N_VConst(0.0, y);
    N_VConst(0.0, yp);
    mem = IDACreate(ctx);
    A = SUNDenseMatrix(ny, ny, ctx);
    LS = SUNLinSol_Dense(y, A, ctx);
    if (o.sensitivities) {
      yS = N_VCloneVectorArray(p.nw(), y);
      ypS = N_VCloneVectorArray(p.nw(), y);
    }
  }
  ~State() {
    if (yS) N_VDestroyVectorArray(yS, problem.nw());
    if (ypS) N_VDestroyVectorArray(ypS, problem.nw());
    IDAFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(id);
    N_VDestroy(yp);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  }

  DaeProblem problem;
  ReferenceOptions options;
  UserData data;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, yp = nullptr, id = nullptr;
  N_Vector* yS = nullptr;
  N_Vector* ypS = nullptr;
  void* mem = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  bool initialised = false;
};

IdasSolver::IdasSolver(const DaeProblem& problem, const ReferenceOptions& options) : state_(new State(problem, options)) {}

IdasSolver::~IdasSolver() { delete state_; }

DaeReferenceResult IdasSolver::solve(double t0, double horizon, const std::vector<double>& x0,
                                     const std::vector<double>& z0, const std::vector<double>& u,
                                     const std::vector<double>& p) {
  return solve_at(t0, {t0 + horizon}, x0, z0, u, p).front();
}

std::vector<DaeReferenceResult> IdasSolver::solve_at(double t0, const std::vector<double>& times,
                                                     const std::vector<double>& x0, const std::vector<double>& z0,
                                                     const std::vector<double>& u, const std::vector<double>& p) {
  State& s = *state_;
  const int nx = s.problem.nx, nz = s.problem.nz, nw = s.problem.nw();
  s.data.u = u.data();
  s.data.p = p.data();
  for (int i = 0; i < nx; ++i) NV_Ith_S(s.y, i) = x0[static_cast<std::size_t>(i)];
  for (int i = 0; i < nz; ++i) NV_Ith_S(s.y, nx + i) = z0[static_cast<std::size_t>(i)];
  N_VConst(0.0, s.yp);
  if (s.options.sensitivities)
    for (int j = 0; j < nw; ++j) {
      N_VConst(0.0, s.yS[j]);
      N_VConst(0.0, s.ypS[j]);
      if (j < nx) NV_Ith_S(s.yS[j], j) = 1.0;
    }
  if (!s.initialised) {
    check(IDAInit(s.mem, residual, t0, s.y, s.yp), "IDAInit");
    check(IDASetUserData(s.mem, &s.data), "IDASetUserData");
    check(IDASStolerances(s.mem, s.options.rtol, s.options.atol), "IDASStolerances");
    check(IDASetLinearSolver(s.mem, s.LS, s.A), "IDASetLinearSolver");
    check(IDASetJacFn(s.mem, jacobian), "IDASetJacFn");
    check(IDASetMaxNumSteps(s.mem, s.options.max_steps), "IDASetMaxNumSteps");
    check(IDASetId(s.mem, s.id), "IDASetId");
    if (s.options.sensitivities) {
      check(IDASensInit(s.mem, nw, s.options.staggered ? IDA_STAGGERED : IDA_SIMULTANEOUS, sensitivity_residual, s.yS,
                        s.ypS),
            "IDASensInit");
      check(IDASensEEtolerances(s.mem), "IDASensEEtolerances");
      check(IDASetSensErrCon(s.mem, s.options.sensitivity_error_control ? SUNTRUE : SUNFALSE), "IDASetSensErrCon");
    }
    s.initialised = true;
  } else {
    check(IDAReInit(s.mem, t0, s.y, s.yp), "IDAReInit");
    if (s.options.sensitivities)
      check(IDASensReInit(s.mem, s.options.staggered ? IDA_STAGGERED : IDA_SIMULTANEOUS, s.yS, s.ypS), "IDASensReInit");
  }
  // Consistent z0 and xdot0 (and their sensitivities) for the given x0.
  check(IDACalcIC(s.mem, IDA_YA_YDP_INIT, times.back()), "IDACalcIC");
  check(IDASetStopTime(s.mem, times.back()), "IDASetStopTime");
  std::vector<DaeReferenceResult> results;
  for (double tout : times) {
    realtype t = t0;
    check(IDASolve(s.mem, tout, &t, s.y, s.yp, IDA_NORMAL), "IDASolve");
    DaeReferenceResult result;
    const double* yv = N_VGetArrayPointer(s.y);
    const double* ypv = N_VGetArrayPointer(s.yp);
    result.x.assign(yv, yv + nx);
    result.z.assign(yv + nx, yv + nx + nz);
    result.xdot.assign(ypv, ypv + nx);
    if (s.options.sensitivities) {
      check(IDAGetSens(s.mem, &t, s.yS), "IDAGetSens");
      result.dx.assign(static_cast<std::size_t>(nx * nw), 0.0);
      result.dz.assign(static_cast<std::size_t>(nz * nw), 0.0);
      for (int j = 0; j < nw; ++j) {
        for (int i = 0; i < nx; ++i) result.dx[static_cast<std::size_t>(i * nw + j)] = NV_Ith_S(s.yS[j], i);
        for (int i = 0; i < nz; ++i) result.dz[static_cast<std::size_t>(i * nw + j)] = NV_Ith_S(s.yS[j], nx + i);
      }
    }
    check(IDAGetNumSteps(s.mem, &result.steps), "IDAGetNumSteps");
    results.push_back(result);
  }
  return results;
}

DaeReferenceResult idas_solve(const DaeProblem& problem, double t0, double horizon, const std::vector<double>& x0,
                              const std::vector<double>& z0, const std::vector<double>& u,
                              const std::vector<double>& p, const ReferenceOptions& options) {
  IdasSolver solver(problem, options);
  return solver.solve(t0, horizon, x0, z0, u, p);
}

}  // namespace irkgen_test
