#include "codegen/integrator/integrator.h"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <utility>

#include "codegen/adjoint/adjoint_sweep.h"
#include "codegen/budget/size_estimate.h"
#include "codegen/collocation/irk_step.h"
#include "codegen/collocation/newton_system.h"
#include "codegen/explicit/erk_step.h"
#include "codegen/integrator/constant_check.h"
#include "codegen/integrator/driver.h"
#include "codegen/integrator/integrator_files.h"
#include "codegen/outputs/continuous_output.h"
#include "codegen/outputs/error_estimate.h"
#include "codegen/step/algebraic.h"

namespace irkgen::codegen {
namespace {

void validate(const Options& o, const methods::Tableau& t) {
  if (!(o.horizon > 0) || o.horizon > 1e12L) throw std::invalid_argument("--horizon must be a positive number");
  if (o.steps < 1 || o.steps > 100000000) throw std::invalid_argument("--steps must be between 1 and 100000000");
  if (!t.is_explicit()) {
    if (o.newton < 1 || o.newton > 100) throw std::invalid_argument("--newton must be between 1 and 100");
    if (o.newton_init < 0 || o.newton_init > 100)
      throw std::invalid_argument("--newton-init must be between 0 and 100");
    if (o.newton_recover < 0 || o.newton_recover > 100)
      throw std::invalid_argument("--newton-recover must be between 0 and 100");
    if (o.newton_tol != 0 && !(o.newton_tol > 0 && o.newton_tol < 1))
      throw std::invalid_argument("--newton-tol must be between 0 and 1");
    if (o.alg_newton < 0 || o.alg_newton > 100) throw std::invalid_argument("--alg-newton must be between 0 and 100");
    if (o.alg_init < 1 || o.alg_init > 100) throw std::invalid_argument("--alg-init must be between 1 and 100");
    if (o.first_guess == FirstGuess::Rhs && o.sens == Sensitivities::IndAd)
      throw std::invalid_argument("--first-guess rhs depends on w, and --sens ind-ad differentiates the iterations "
                                  "from a first guess that does not: use --sens ift-r, ift or fd with it");
  }
  if (t.is_explicit() && o.sens != Sensitivities::IftR && o.sens != Sensitivities::None &&
      o.sens != Sensitivities::Adjoint)
    throw std::invalid_argument(std::string("--sens ") + to_string(o.sens) + " chooses how an implicit method " +
                                "differentiates its Newton iterations; the explicit method " + o.method +
                                " differentiates its stages exactly: use the default (ift-r), adjoint or none");
  if (o.hessian && o.sens != Sensitivities::IftR && o.sens != Sensitivities::Adjoint)
    throw std::invalid_argument("--hessian needs the forward sensitivities at the converged stages and the backward "
                                "sweep: use it with --sens ift-r or adjoint, not " + std::string(to_string(o.sens)));
  if (o.error_estimate && !t.has_embedded_pair() && o.steps > 50000000)
    throw std::invalid_argument("--error-estimate doubles --steps in its companion: at most 50000000 steps");
  if (o.error_estimate && !(o.atol >= 0 && o.rtol >= 0 && o.atol + o.rtol > 0 && o.atol < 1e30L && o.rtol < 1e30L))
    throw std::invalid_argument("--atol and --rtol must be non-negative and not both zero");
  if (o.max_unknowns < 1) throw std::invalid_argument("--max-unknowns must be positive");
  if (o.max_code_kb < 1) throw std::invalid_argument("--max-code-kb must be positive");
}

// The limit of --sens adjoint: a kept trajectory the memory struct can hold.
void check_adjoint(const EmitContext& ctx, const NewtonStructure* newton, const HessianCode* hessian) {
  constexpr long kMaxKept = 1L << 24;  // reals and ints the forward pass keeps
  const long kept = adjoint_kept_values(ctx, newton, hessian);
  if (kept > kMaxKept)
    throw std::invalid_argument(std::string(hessian ? "--hessian" : "--sens adjoint") +
                                " keeps every step's factors or stages for its sweep: " +
                                std::to_string(kept) + " values for --steps " + std::to_string(ctx.options.steps) +
                                ", above the limit of " + std::to_string(kMaxKept) + ": use fewer steps per call");
}

// The analysis generate() and estimate() share: options checked against the
// method and the model, derivatives, output plans and the Newton structure.
class Analysis {
 public:
  Analysis(model::Model& model, const Options& options)
      : model_(model),
        options_(with_prefix(model, options)),
        tableau_(checked_tableau(model, options_)),
        printer_(options_.prefix, options_.precision),
        fns_(analyse(model)),
        plans_(plan_outputs(model, fns_, options_, !tableau_.is_explicit())),
        ctx_{model, fns_, tableau_, options_, printer_, options_.horizon / options_.steps,
             options_.sens != Sensitivities::None && options_.sens != Sensitivities::Adjoint &&
                 reads_algebraic(plans_, fns_)},
        d2_(options_.hessian ? second_derivatives(model, fns_.jac) : SecondDerivatives{}) {
    check_constants(model, fns_, plans_, options_.precision);
    if (!tableau_.is_explicit()) {
      newton_ = std::make_unique<NewtonStructure>(analyse_newton(stage_equations(ctx_), options_));
      check_largest_block(tableau_, *newton_, options_);
    }
    if (ctx_.hessian()) hessian_ = std::make_unique<HessianCode>(ctx_, d2_);
    if (ctx_.adjoint()) check_adjoint(ctx_, newton_.get(), hessian_.get());
  }

  const EmitContext& ctx() const { return ctx_; }
  const NewtonStructure* newton() const { return newton_.get(); }
  const HessianCode* hessian() const { return hessian_.get(); }
  const std::vector<OutputGroupPlan>& plans() const { return plans_; }

  Budget budget() const {
    Budget b;
    b.code = estimate_code(ctx_, newton(), plans_, hessian_.get());
    if (newton_) {
      std::unique_ptr<AlgebraicSystem> algebraic;
      if (ctx_.nz() > 0) algebraic = std::make_unique<AlgebraicSystem>(ctx_);
      b.memory = irk_memory(ctx_, *newton_, algebraic.get());
    } else {
      b.memory = erk_memory(ctx_);
    }
    add_error_estimate_memory(ctx_, b.memory);
    add_adjoint_memory(ctx_, newton_.get(), ContinuousOutput(ctx_, plans_), hessian_.get(), b.memory);
    b.nk = ctx_.nk();
    b.steps = options_.steps;
    if (options_.error_estimate && !tableau_.has_embedded_pair()) add_companion(b);
    return b;
  }

 private:
  // The --error-estimate companion's code and memory, which the main
  // integrator's files and memory struct hold.
  void add_companion(Budget& b) const {
    const Budget c = Analysis(model_, companion_options(options_)).budget();
    b.code.source_bytes += c.code.source_bytes;
    b.code.printed_terms += c.code.printed_terms;
    b.code.printed_pivoting += c.code.printed_pivoting;
    b.code.flops_per_call += c.code.flops_per_call;
    b.code.worst_flops_per_call += c.code.worst_flops_per_call;
    b.code.worst_math_calls_per_call += c.code.worst_math_calls_per_call;
    b.steps += c.steps;
    std::vector<MemoryMember> memory;
    for (const MemoryMember& m : b.memory)
      if (m.name != kCompanionMember) memory.push_back(m);
    memory.insert(memory.end(), c.memory.begin(), c.memory.end());
    b.memory = memory;
  }
  // The prefix defaults to the model's name; --sens adjoint --hessian is
  // --sens ift-r --hessian, since the Hessian reads the forward sensitivities.
  static Options with_prefix(const model::Model& model, Options options) {
    if (options.prefix.empty()) options.prefix = model.name + "_";
    if (options.hessian && options.sens == Sensitivities::Adjoint) options.sens = Sensitivities::IftR;
    return options;
  }
  static methods::Tableau checked_tableau(const model::Model& model, const Options& options) {
    methods::Tableau tableau = methods::make_tableau(options.method);
    validate(options, tableau);
    if (tableau.is_explicit() && !model.is_ode())
      throw model::ModelError(model.path, model.first_implicit_loc(),
                              "the explicit method " + options.method +
                                  " integrates explicit ODEs only (der(x) = f, no algebraic states); this model "
                                  "needs an implicit method: " + methods::implicit_method_names());
    check_unknowns(model, tableau, options);
    return tableau;
  }

  model::Model& model_;
  const Options options_;
  const methods::Tableau tableau_;
  const CPrinter printer_;
  const ModelFunctions fns_;
  const std::vector<OutputGroupPlan> plans_;
  const EmitContext ctx_;
  const SecondDerivatives d2_;  // with --hessian
  std::unique_ptr<NewtonStructure> newton_;
  std::unique_ptr<HessianCode> hessian_;
};

long kilobytes(long bytes) { return (bytes + 1023) / 1024; }

// The methods of `method`'s family with fewer stages, most stages first:
// gl6 -> gl4, gl2.
std::vector<std::string> fewer_stages(const std::string& method) {
  const methods::Tableau given = methods::make_tableau(method);
  std::vector<std::pair<int, std::string>> smaller;
  for (const std::string& name : methods::method_names()) {
    const methods::Tableau t = methods::make_tableau(name);
    if (t.family == given.family && t.stages() < given.stages()) smaller.push_back({-t.stages(), name});
  }
  std::sort(smaller.begin(), smaller.end());
  std::vector<std::string> names;
  for (const auto& [s, name] : smaller) names.push_back(name);
  return names;
}

// Above --max-code-kb: refuses, naming the first change that fits, in this
// order of cost to the user: fewer stages of the same family, the
// sensitivities dropped, or both.
void refuse_above_limit(model::Model& model, const Options& options, long bytes) {
  std::vector<std::pair<std::string, Options>> changes;  // the flags, and the options they give
  auto change = [&](const std::string& method, bool drop_sensitivities) {
    Options o = options;
    std::string flags;
    if (!method.empty()) {
      o.method = method;
      flags = "--method " + method;
    }
    if (drop_sensitivities) {
      o.sens = Sensitivities::None;
      flags += std::string(flags.empty() ? "" : " ") + "--sens none";
    }
    changes.push_back({flags, o});
  };
  const std::vector<std::string> smaller = fewer_stages(options.method);
  for (const std::string& method : smaller) change(method, false);
  if (options.sens != Sensitivities::None) {
    change("", true);
    for (const std::string& method : smaller) change(method, true);
  }
  std::string fits;
  for (auto& [flags, alternative] : changes) {
    const long kb = kilobytes(Analysis(model, alternative).budget().code.source_bytes);
    if (kb > options.max_code_kb) continue;
    fits = flags + " (about " + std::to_string(kb) + " KB)";
    break;
  }
  const long kb = kilobytes(bytes);
  throw std::invalid_argument(
      "the generated source would be about " + std::to_string(kb) + " KB, above the limit of " +
      std::to_string(options.max_code_kb) + " KB: " +
      (fits.empty() ? "neither fewer stages nor --sens none fits it" : "the cheapest way to fit is " + fits) +
      "; or raise the limit with --max-code-kb " + std::to_string(kb) +
      " (single precision shrinks flash and RAM, not the source: irkgen --report shows both)");
}

}  // namespace

Budget estimate(model::Model& model, const Options& options) { return Analysis(model, options).budget(); }

GeneratedIntegrator generate(model::Model& model, Options options) {
  const Analysis analysis(model, options);
  const EmitContext& ctx = analysis.ctx();
  const Options& o = ctx.options;
  const std::vector<OutputGroupPlan>& plans = analysis.plans();
  const Budget budget = analysis.budget();
  if (kilobytes(budget.code.source_bytes) > o.max_code_kb) refuse_above_limit(model, o, budget.code.source_bytes);
  StepCode step = analysis.newton() ? emit_irk(ctx, *analysis.newton()) : emit_erk(ctx);
  add_error_estimate_memory(ctx, step.memory);
  const ContinuousOutput outputs(ctx, plans);
  add_adjoint(ctx, analysis.newton(), outputs, analysis.hessian(), step);
  std::unique_ptr<GeneratedIntegrator> companion;
  if (o.error_estimate && !ctx.estimates_by_embedded_pair())
    companion = std::make_unique<GeneratedIntegrator>(generate(model, companion_options(o)));
  const CPrinter& printer = ctx.pr;

  GeneratedIntegrator out;
  out.budget = budget;
  out.header.name = o.prefix + "integrator.h";
  out.source.name = o.prefix + "integrator.c";
  std::string guard = printer.macro("INTEGRATOR_H");
  CodeWriter header, source;
  const std::string companion_header = companion ? companion->header.text : std::string();
  const std::string companion_source = companion ? companion->source.text : std::string();
  emit_header(ctx, step, outputs, budget, guard, companion_header, header);
  emit_source(ctx, step, outputs, plans, out.header.name, companion_source, source);
  out.header.text = header.str();
  out.source.text = source.str();
  if (o.emit_driver) {
    out.driver.name = o.prefix + "driver.c";
    out.driver.text = emit_driver(ctx, plans, out.header.name);
  }
  return out;
}

}  // namespace irkgen::codegen
