// Continuous output (thesis chapter 5): the model's output groups on the
// grids --output asks for, evaluated from each step's collocation polynomial
// (Alg. 5.1) with their sensitivities from the stages' dK/dw (Alg. 5.2).
//
// Every point is assigned to the step containing it at generation time, and
// the polynomial's weights at its place in that step are constants in a table.
#pragma once

#include <string>
#include <vector>

#include "codegen/context/emit_context.h"
#include "codegen/model_code/model_functions.h"
#include "codegen/model_code/second_derivatives.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {

// One output point: the step containing it and its place tau in (0, 1].
struct OutputPoint {
  long step = 0;
  long double tau = 1;
  bool end = false;  // tau = 1: the step's end values x_{n+1}, z_{n+1}
  int row = -1;      // inside a step: its row of the group's weight table
};

// Step n holds the times (t_n, t_{n+1}]; a time within a relative 1e-12 of
// a step boundary is that step's end. Throws std::invalid_argument for a time
// beyond the horizon.
std::vector<OutputPoint> assign_points(const OutputRequest& request, long double horizon, long steps);

// One requested group, analysed.
struct OutputGroupPlan {
  const model::OutputGroup* group = nullptr;
  OutputRequest request;
  std::vector<OutputPoint> points;
  std::vector<long double> taus;  // tau of each weight-table row
  bool has_end = false;           // some point is a step's end
  // What the values read, per Jacobian column (x, u, p, xdot, z) of ModelFunctions.
  std::vector<bool> reads;
  std::vector<ModelFunctions::Entry> jac;  // d values / d column, row-major
  int varying = 0;
  SecondDerivatives d2;  // with --hessian: d^2 values / d column^2

  int ny() const { return static_cast<int>(group->values.size()); }
};

// Throws std::invalid_argument for a request the model or method cannot serve.
std::vector<OutputGroupPlan> plan_outputs(model::Model& m, const ModelFunctions& fns, const Options& options,
                                          bool implicit);

// Whether some group reads an algebraic state: then the continuous output of
// the first step needs dz_0/dw, the sensitivities of the consistent z0.
bool reads_algebraic(const std::vector<OutputGroupPlan>& plans, const ModelFunctions& fns);

class ContinuousOutput {
 public:
  ContinuousOutput(const EmitContext& ctx, const std::vector<OutputGroupPlan>& plans) : ctx_(ctx), plans_(plans) {}

  bool empty() const { return plans_.empty(); }
  // Sizes and layouts of each group, for the header.
  void emit_header(CodeWriter& out) const;
  // Prototypes of the public P_NAME_output functions.
  void declare_functions(CodeWriter& out) const;
  // ", real* y_NAME, real* dy_NAME" for every group, for P_integrate.
  std::string parameters() const;
  // The sentence of P_integrate's documentation on the output arrays.
  std::string documentation() const;
  // Tables and static functions.
  void emit_functions(CodeWriter& out) const;
  // P_integrate's declarations and statements: the cursors, the points inside
  // the current step (before x_n, z_n change) and the one at its end.
  void emit_declarations(CodeWriter& out) const;
  void emit_inside_step(CodeWriter& out) const;
  void emit_step_end(CodeWriter& out) const;

  // --sens adjoint (codegen/adjoint/adjoint_sweep.h). The seeds of the
  // groups' values, sum of POINTS*NY, after those of (x(T), z(T)) in
  // mem->lambda, group by group, point by point.
  int seeds() const;
  // What the forward pass keeps: each point's varying entries of dpsi/d(x,
  // u, p, xdot), mem->adjoint_<NAME>_jac.
  void add_adjoint_memory(std::vector<MemoryMember>& memory) const;
  // P_<NAME>_adjoint_inside and _at_end: a point's seed ybar through
  // dpsi^T into xbar (x_n, inside a step) or adj (x_{n+1}, at its end), into
  // `extra` (the step's stages, through the polynomial's weights) and into
  // adj's (u, p).
  void emit_adjoint_functions(CodeWriter& out) const;
  // The sweep's cursors, and its statements for the points of step `step`
  // before the step's own adjoint (arrays xbar[NX], extra[NK] and adj).
  void emit_adjoint_declarations(CodeWriter& out) const;
  void emit_adjoint_points(CodeWriter& out) const;

  // --hessian (codegen/adjoint/hessian.h): whether some group's values have
  // second derivatives. Their seeds' term ybar^T d^2 psi along the point's
  // d(x(tau), xdot(tau), u, p)/dw needs no multiplier of the sweep: the
  // forward pass adds it at each point into mem->hessian_outputs, which the
  // call zeroes first (emit_hessian_start) and the sweep starts from.
  bool hessian_terms() const;
  void emit_hessian_start(CodeWriter& out) const;

 private:
  void emit_values_function(const OutputGroupPlan& g, CodeWriter& out) const;
  std::vector<FunctionInput> inputs() const;  // (t, xdot, x, [z,] u, p)
  void emit_tables(const OutputGroupPlan& g, CodeWriter& out) const;
  void emit_point_function(const OutputGroupPlan& g, bool end, CodeWriter& out) const;
  void emit_point_call(const OutputGroupPlan& g, bool end, CodeWriter& out) const;
  bool has_hessian_term(const OutputGroupPlan& g) const { return ctx_.hessian() && !g.d2.entries.empty(); }
  int seed_offset(const OutputGroupPlan& g) const;  // of the group's seeds in mem->lambda

  const EmitContext& ctx_;
  const std::vector<OutputGroupPlan>& plans_;
};

}  // namespace irkgen::codegen
