#include "codegen/adjoint/hessian.h"

#include "codegen/step/second_order.h"

namespace irkgen::codegen {

HessianCode::HessianCode(const EmitContext& ctx, const SecondDerivatives& d2) : ctx_(ctx), d2_(d2) {
  for (int c : d2.columns)
    if (c < ctx.nx() || c >= ctx.nw()) stored_.push_back(c);
}

int HessianCode::kept_per_step() const {
  return ctx_.stages() * static_cast<int>(stored_.size()) * ctx_.nw();
}

long HessianCode::kept_values() const {
  return static_cast<long>(kept_per_step() + d2_per_step()) * ctx_.options.steps;
}

int HessianCode::stored_index(int column) const {
  for (std::size_t i = 0; i < stored_.size(); ++i)
    if (stored_[i] == column) return static_cast<int>(i);
  return -1;
}

// dK/dw is computed only for the directions some stage residual reads
// (ModelFunctions::direction_used); for the others it is 0.
bool HessianCode::nonzero_derivative(int column, int w) const {
  if (!ctx_.fns.reaches(column, w)) return false;
  return column < ctx_.nw() || ctx_.fns.direction_used(w);
}

// Implicit methods: dK/dw column-major in mem->dk, dx_n/dw in mem->sens;
// explicit methods (erk_step.cpp): dk/dw row-major, dx_n/dw in the copy
// mem->hessian_dx made before the step advanced mem->sens.
std::string HessianCode::forward_derivative(int stage, int column, int w) const {
  const int nx = ctx_.nx(), nw = ctx_.nw(), nk = ctx_.nk(), ny = ctx_.ny();
  const bool explicit_method = ctx_.tableau.is_explicit();
  if (column >= nw) return element("mem->dk", w * nk + stage * ny + (column - nw));  // k_i or Z_i
  LinearCombination sum(ctx_);  // dX_i/dw = dx_n/dw + h sum_j a_ij dk_j/dw
  sum.add(element(explicit_method ? "mem->hessian_dx" : "mem->sens", column * nw + w));
  if (ctx_.fns.direction_used(w))
    for (int j = 0; j < ctx_.stages(); ++j)
      sum.add(ctx_.h * ctx_.tableau.a(stage, j),
              element("mem->dk", explicit_method ? (j * nx + column) * nw + w : w * nk + j * ny + column));
  return sum.str();
}

std::string HessianCode::argument_derivative(int stage, int column, int w) const {
  if (!nonzero_derivative(column, w)) return "";
  const int i = stored_index(column);
  if (i < 0) return "1";  // u or p: its own direction
  return element("v", (stage * static_cast<int>(stored_.size()) + i) * ctx_.nw() + w);
}

void HessianCode::add_memory(std::vector<MemoryMember>& memory) const {
  const int nw = ctx_.nw();
  memory.push_back({"real", "hess", ctx_.hessian_size(),
                    std::string("--hessian: lambda^T d^2") +
                        (ctx_.nz() > 0 ? "(x(T), z(T)" : "(x(T)") + (ctx_.options.outputs.empty() ? ")" : ", y)") +
                        "/dw^2, the packed lower triangle hess[w1*(w1+1)/2 + w2] for w2 <= w1, written by a call "
                        "that returns STATUS_OK"});
  if (kept_per_step() > 0) {
    std::string columns;
    for (int c : stored_) columns += " " + std::to_string(c);
    memory.push_back({"real", "hessian_v", ctx_.options.steps * kept_per_step(),
                      "every step's derivatives of its stage arguments that the second derivatives read (columns" +
                          columns + " of (x, u, p, xdot, z)): hessian_v[((n*STAGES + i)*" +
                          std::to_string(stored_.size()) + " + a)*NW + w], only the entries of their structural "
                          "pattern written, for the sweep"});
  }
  if (ctx_.tableau.is_explicit() && !d2_.entries.empty())
    memory.push_back({"real", "hessian_dx", ctx_.nx() * nw,
                      "dx_n/dw of the current step, kept before the step advances mem->sens, for hessian_v"});
  if (d2_per_step() > 0)
    memory.push_back({"real", "hessian_d2", ctx_.options.steps * d2_per_step(),
                      "every step's varying second derivatives at its converged stages: hessian_d2[(n*STAGES + i)*" +
                          std::to_string(d2_.varying) + " + slot], for the sweep"});
}

long HessianCode::add_forward(StepCode& step) const {
  if (d2_.entries.empty()) return 0;
  const std::string r = ctx_.pr.real();
  CodeWriter& out = step.after_outputs;
  emit_second_derivatives_function(ctx_.model, ctx_.fns, d2_, ctx_.pr, out);
  out.comment(std::string("--hessian: what the sweep reads of step `step`, at its ") +
              (ctx_.tableau.is_explicit() ? "stages" : "converged stages") +
              ": the model's varying second derivatives and the derivatives d(X_i, xdot_i, Z_i)/dw they are taken "
              "along, dX_i/dw = dx_n/dw + h sum_j a_ij dk_j/dw (from " +
              (ctx_.tableau.is_explicit() ? "mem->hessian_dx" : "mem->sens") + " and mem->dk).");
  out.line("static void " + ctx_.name("hessian_keep") + "(" + ctx_.name("memory") + "* mem, " + r + " t, const " + r +
           "* u, const " + r + "* p, int step)");
  out.open("");
  if (d2_.varying > 0) {
    out.line(r + " X[" + std::to_string(ctx_.nx()) + "];");
    out.line("const " + r + "* const x = " +
             (ctx_.tableau.is_explicit() ? "mem->adjoint_x + step * " + std::to_string(ctx_.nx()) : "mem->x") +
             ";  /* x_n */");
  }
  if (kept_per_step() > 0)
    out.line(r + "* const v = mem->hessian_v + step * " + std::to_string(kept_per_step()) + ";");
  if (d2_.varying > 0)
    out.line(r + "* const d2 = mem->hessian_d2 + step * " + std::to_string(d2_per_step()) + ";");
  else
    out.line("(void)t; (void)u; (void)p;");
  if (kept_per_step() == 0) out.line("(void)mem; (void)step;");
  long terms = 0;
  emit_keep_stages(out, terms);
  out.close();
  out.line("");
  const std::string call = ctx_.name("hessian_keep") + "(mem, t, u, p, step);";
  if (ctx_.tableau.is_explicit()) {  // x_n from the adjoint's copy, dx_n from hessian_dx, k and dk after the step
    step.solve.line("{ int i; for (i = 0; i < " + std::to_string(ctx_.nx() * ctx_.nw()) +
                    "; ++i) mem->hessian_dx[i] = mem->sens[i]; }");
    step.advance.line(call);
  } else {
    step.solve.line(call);
  }
  return terms;
}

void HessianCode::emit_keep_stages(CodeWriter& out, long& terms) const {
  const int s = ctx_.stages(), nw = ctx_.nw(), ny = ctx_.ny();
  for (int i = 0; i < s; ++i) {
    if (d2_.varying > 0) {
      emit_stage_state(ctx_, i, "x", "mem->k", out);
      terms += ctx_.nx() * s;
      const std::string k = "mem->k + " + std::to_string(i * ny);
      out.line(second_derivatives_function(ctx_.fns, ctx_.pr) + "(" +
               model_arguments(ctx_.fns, stage_time(ctx_, i), k, "X", k + " + " + std::to_string(ctx_.nx())) +
               ", d2 + " + std::to_string(i * d2_.varying) + ");");
    }
    for (std::size_t a = 0; a < stored_.size(); ++a)
      for (int w = 0; w < nw; ++w)
        if (nonzero_derivative(stored_[a], w)) {
          out.line(element("v", (i * static_cast<int>(stored_.size()) + static_cast<int>(a)) * nw + w) + " = " +
                   forward_derivative(i, stored_[a], w) + ";");
          terms += 1 + (stored_[a] < ctx_.nx() ? s : 0);
        }
  }
}

std::string HessianCode::step_parameters() const {
  if (d2_.entries.empty()) return "";
  const std::string r = ctx_.pr.real();
  return (kept_per_step() > 0 ? "const " + r + "* v, " : "") + (d2_.varying > 0 ? "const " + r + "* d2, " : "") + r +
         "* hess, ";
}

std::string HessianCode::step_arguments() const {
  if (d2_.entries.empty()) return "";
  return (kept_per_step() > 0 ? "mem->hessian_v + step * " + std::to_string(kept_per_step()) + ", " : "") +
         (d2_.varying > 0 ? "mem->hessian_d2 + step * " + std::to_string(d2_per_step()) + ", " : "") + "hess, ";
}

std::string HessianCode::unused_parameters() const {
  if (d2_.entries.empty()) return "";
  return std::string(kept_per_step() > 0 ? "(void)v; " : "") + (d2_.varying > 0 ? "(void)d2; " : "") + "(void)hess; ";
}

void HessianCode::emit_step(const std::string& mu, CodeWriter& out, long* counted) const {
  if (d2_.entries.empty()) return;
  out.comment("--hessian: this step's term V_i^T S_i V_i of each stage, S_i = -sum_q mu_iq sign_q d^2 f_q at its "
              "converged stage (S[k] its distinct entries), P = S_i V_i, and hess += V_i^T P in the lower triangle.");
  for (int i = 0; i < ctx_.stages(); ++i)
    emit_stage(i, [&](int row) { return element(mu, i * ctx_.ny() + row); }, out, counted);
}

HessianCode::Cost HessianCode::cost() const {
  Cost c;
  if (d2_.entries.empty()) return c;
  StepCode scratch;
  const long keep_terms = add_forward(scratch);
  CodeWriter sweep;
  long step_terms = 0;
  emit_step("b", sweep, &step_terms);
  c.source_bytes = static_cast<long>(scratch.after_outputs.str().size() + sweep.str().size());
  c.terms = keep_terms + step_terms;
  c.flops_per_step = 2 * c.terms + ctx_.stages() * second_derivative_operations(ctx_.model.graph, d2_);
  return c;
}

void HessianCode::emit_stage(int i, const std::function<std::string(int)>& mu, CodeWriter& out,
                             long* counted) const {
  const long terms = emit_second_order_term(
      ctx_, d2_.entries, [&](int row) { return -ctx_.fns.sign(row); }, mu,
      [&](int column, int w) { return argument_derivative(i, column, w); },
      [&](int slot) { return element("d2", i * d2_.varying + slot); }, "hess", out);
  if (counted) *counted += terms;
}

void HessianCode::emit_end_point(const std::string& nu, CodeWriter& out) const {
  const int nx = ctx_.nx(), nw = ctx_.nw();
  std::vector<SecondDerivatives::Entry> algebraic_rows;  // g's second derivatives
  for (const SecondDerivatives::Entry& e : d2_.entries)
    if (e.row >= nx) algebraic_rows.push_back(e);
  if (algebraic_rows.empty()) return;
  const std::string r = ctx_.pr.real();
  out.comment("--hessian: z(T) of the end-point correction 0 = g(T, x(T), z(T), u, p), V^T (-sum_q nu_q d^2 g_q) V "
              "with V = d(x(T), u, p, z(T))/dw, at the call's last point (its der(x) argument, the last stage's, "
              "is read by the differential rows only).");
  out.open("");
  if (d2_.varying > 0) {
    out.line(r + " d2[" + std::to_string(d2_.varying) + "];");
    const std::string t_end = "t0 + (" + r + ")(" + ctx_.macro("STEPS") + " - 1) * " + ctx_.macro("STEP_SIZE") +
                              " + " + ctx_.macro("STEP_SIZE");
    const std::string last = "mem->k + " + std::to_string((ctx_.stages() - 1) * ctx_.ny());
    out.line(second_derivatives_function(ctx_.fns, ctx_.pr) + "(" +
             model_arguments(ctx_.fns, t_end, last, "mem->x", "mem->z") + ", d2);");
  }
  emit_second_order_term(
      ctx_, algebraic_rows, [&](int row) { return -ctx_.fns.sign(row); }, [&](int row) { return element(nu, row - nx); },
      [&](int column, int w) -> std::string {
        if (!ctx_.fns.reaches(column, w)) return "";
        if (column < nx) return element("mem->sens", column * nw + w);
        if (column < nw) return "1";
        if (column < nw + nx) return "";  // der(x): no algebraic row reads it
        return element("mem->sens_z", (column - nw - nx) * nw + w);
      },
      [](int slot) { return element("d2", slot); }, "hess", out);
  out.close();
}

}  // namespace irkgen::codegen
