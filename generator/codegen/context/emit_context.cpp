#include "codegen/context/emit_context.h"

namespace irkgen::codegen {

LinearCombination& LinearCombination::add(long double coefficient, const std::string& term) {
  if (coefficient == 0) return *this;
  const bool negative = coefficient < 0;
  const long double magnitude = negative ? -coefficient : coefficient;
  // Grouped by the printed coefficient: the weights of a symmetric method,
  // computed, can differ below the printed digits.
  const std::string factor = magnitude == 1 ? "" : ctx_.lit(magnitude);
  if (!factor.empty())
    for (Group& g : groups_)
      if (g.negative == negative && g.factor == factor) {
        g.terms.push_back(term);
        return *this;
      }
  groups_.push_back({negative, factor, {term}});
  return *this;
}

LinearCombination& LinearCombination::add_jacobian(long double coefficient, int offset, int row, int col,
                                                   const std::string& factor) {
  const ModelFunctions::Entry* e = ctx_.fns.entry(row, col);
  if (!e) return *this;
  if (e->constant) {
    if (factor.empty()) return add_constant(coefficient * e->value);
    return add(coefficient * e->value, factor);
  }
  const std::string ref = jac_ + "[" + std::to_string(offset + e->slot) + "]";
  return add(coefficient, factor.empty() ? ref : ref + " * " + factor);
}

std::string LinearCombination::str() const {
  std::string text;
  for (const Group& g : groups_) {
    std::string sum = g.terms.front();
    for (std::size_t i = 1; i < g.terms.size(); ++i) sum += " + " + g.terms[i];
    const std::string product = g.factor.empty() ? sum : g.factor + " * " + (g.terms.size() > 1 ? "(" + sum + ")" : sum);
    text += text.empty() ? (g.negative ? "-" : "") + product : (g.negative ? " - " : " + ") + product;
  }
  if (constant_ == 0) return text.empty() ? ctx_.lit(0) : text;
  if (text.empty()) return ctx_.lit(constant_);
  return text + (constant_ < 0 ? " - " + ctx_.lit(-constant_) : " + " + ctx_.lit(constant_));
}

const char* phase_macro(Phase phase) {
  switch (phase) {
    case Phase::Factorization: return "PHASE_LU";
    case Phase::Solve: return "PHASE_SOLVE";
    case Phase::Jacobian: return "PHASE_JACOBIAN";
  }
  return "";
}

std::string stage_time(const EmitContext& ctx, int stage) {
  const long double offset = ctx.tableau.c(stage) * ctx.h;
  return offset == 0 ? "t" : "t + " + ctx.lit(offset);
}

void emit_stage_state(const EmitContext& ctx, int stage, const std::string& x, const std::string& k,
                      CodeWriter& out) {
  for (int r = 0; r < ctx.nx(); ++r) {
    LinearCombination sum(ctx);
    sum.add(x + "[" + std::to_string(r) + "]");
    for (int j = 0; j < ctx.stages(); ++j)
      sum.add(ctx.h * ctx.tableau.a(stage, j), element(k, j * ctx.ny() + r));
    out.line("X[" + std::to_string(r) + "] = " + sum.str() + ";");
  }
}

void emit_state_update(const EmitContext& ctx, const std::string& x, const std::string& k, CodeWriter& out) {
  for (int r = 0; r < ctx.nx(); ++r) {
    LinearCombination v(ctx);
    v.add(element(x, r));
    for (int i = 0; i < ctx.stages(); ++i) v.add(ctx.h * ctx.tableau.b(i), element(k, i * ctx.ny() + r));
    out.line(element(x, r) + " = " + v.str() + ";");
  }
}

void emit_finite_check(const EmitContext& ctx, const std::vector<std::string>& values, const std::string& status,
                       CodeWriter& out) {
  out.block("if (" + ctx.pr.nonfinite_condition(values) + ") return " + ctx.macro(status) + ";");
}

void emit_finite_check(const EmitContext& ctx, const std::string& array, int count, CodeWriter& out,
                       bool declares_counter) {
  if (count > EmitContext::kUnrolledEntries) {  // the same test as a loop: the sum first, each entry when it fails
    const std::string test = ctx.name("nonfinite"), each = "for (i = 0; i < " + std::to_string(count) + "; ++i)";
    out.open("");
    if (declares_counter) out.line("int i;");
    out.line(ctx.pr.real() + " sum = " + ctx.lit(0) + ";");
    out.line(each + " sum += " + array + "[i];");
    out.open("if (" + test + "(sum))");
    out.line(each + " if (" + test + "(" + array + "[i])) return " + ctx.macro("STATUS_NONFINITE") + ";");
    out.close();
    out.close();
    return;
  }
  std::vector<std::string> values;
  for (int i = 0; i < count; ++i) values.push_back(element(array, i));
  emit_finite_check(ctx, values, "STATUS_NONFINITE", out);
}

}  // namespace irkgen::codegen
