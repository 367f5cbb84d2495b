#include "arkode_solver.h"

#include <stdexcept>
#include <string>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher_dirk.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>

#include "ode_callbacks.h"

namespace irkgen_test {
namespace {

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("ARKODE: ") + what + " failed with flag " + std::to_string(flag));
}

}  // namespace

struct ArkodeSolver::State {
  State(const OdeProblem& p, const ArkodeOptions& o)
      : problem(p), options(o), data{&problem, nullptr, nullptr, std::vector<double>(static_cast<std::size_t>(p.nx * p.nw()))} {
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = N_VNew_Serial(p.nx, ctx);
    N_VConst(0.0, y);
    mem = ARKStepCreate(nullptr, ode_rhs, 0.0, y, ctx);
    if (!mem) throw std::runtime_error("ARKODE: ARKStepCreate failed");
    table = ARKodeButcherTable_LoadDIRK(static_cast<ARKODE_DIRKTableID>(o.table));
    if (!table) throw std::runtime_error("ARKODE: no DIRK table " + std::to_string(o.table));
    A = SUNDenseMatrix(p.nx, p.nx, ctx);
    LS = SUNLinSol_Dense(y, A, ctx);
    check(ARKStepSetUserData(mem, &data), "ARKStepSetUserData");
    check(ARKStepSetTables(mem, table->q, table->p, table, nullptr), "ARKStepSetTables");
    check(ARKStepSStolerances(mem, o.rtol, o.atol), "ARKStepSStolerances");
    check(ARKStepSetLinearSolver(mem, LS, A), "ARKStepSetLinearSolver");
    check(ARKStepSetJacFn(mem, ode_jacobian), "ARKStepSetJacFn");
    // At a fixed step a failed Newton solve cannot retry with a smaller one:
    // more iterations than the default 3 instead.
    check(ARKStepSetMaxNonlinIters(mem, o.max_newton), "ARKStepSetMaxNonlinIters");
  }
  ~State() {
    ARKStepFree(&mem);
    ARKodeButcherTable_Free(table);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  }

  OdeProblem problem;
  ArkodeOptions options;
  OdeUserData data;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  ARKodeButcherTable table = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
};

ArkodeSolver::ArkodeSolver(const OdeProblem& problem, const ArkodeOptions& options)
    : state_(new State(problem, options)) {}

ArkodeSolver::~ArkodeSolver() { delete state_; }

std::vector<double> ArkodeSolver::solve(double t0, double horizon, int steps, const std::vector<double>& x0,
                                        const std::vector<double>& u, const std::vector<double>& p) {
  State& s = *state_;
  s.data.u = u.data();
  s.data.p = p.data();
  for (int i = 0; i < s.problem.nx; ++i) NV_Ith_S(s.y, i) = x0[static_cast<std::size_t>(i)];
  check(ARKStepReInit(s.mem, nullptr, ode_rhs, t0, s.y), "ARKStepReInit");
  check(ARKStepSetFixedStep(s.mem, horizon / steps), "ARKStepSetFixedStep");
  check(ARKStepSetStopTime(s.mem, t0 + horizon), "ARKStepSetStopTime");
  realtype t = t0;
  check(ARKStepEvolve(s.mem, t0 + horizon, s.y, &t, ARK_NORMAL), "ARKStepEvolve");
  return std::vector<double>(N_VGetArrayPointer(s.y), N_VGetArrayPointer(s.y) + s.problem.nx);
}

long ArkodeSolver::steps_taken() const {
  long n = 0;
  check(ARKStepGetNumSteps(state_->mem, &n), "ARKStepGetNumSteps");
  return n;
}

}  // namespace irkgen_test
