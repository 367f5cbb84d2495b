#include "codegen/size_estimate.h"

#include <stdexcept>
#include <string>

namespace irkgen::codegen {
namespace {

// Bytes of C per printed term, measured on the generated code: a
// straight-line temporary, an "a[i] -= l * a[j];" factorisation line, a
// " + lu[i] * b[j]" solve term, a swapped entry of a row exchange, a pivot
// comparison, a table entry.
constexpr long kBytesPerOperation = 48;
constexpr long kBytesPerFlop = 26;
constexpr long kBytesPerTerm = 24;
constexpr long kBytesPerExchange = 40;
constexpr long kBytesPerComparison = 90;
constexpr long kBytesPerTableEntry = 12;
constexpr long kFixedBytes = 8000;       // headers, comments, the step loop
constexpr long kAlgebraicBytes = 6000;   // DAEs: the algebraic system's functions

// Operations of a straight-line program computing the model's values and,
// with `jacobian`, its varying Jacobian entries: the nodes they reach. Node
// ids are topologically ordered (children first), so one backward sweep
// marks them.
long program_operations(const graph::Graph& g, const ModelFunctions& fns, bool jacobian) {
  std::vector<bool> used(g.size());
  for (graph::NodeId v : fns.values) used[static_cast<std::size_t>(v)] = true;
  for (const ModelFunctions::Entry& e : fns.jac)
    if (jacobian && !e.constant) used[static_cast<std::size_t>(e.node)] = true;
  long ops = 0;
  for (std::size_t id = g.size(); id-- > 0;) {
    if (!used[id]) continue;
    const graph::Node& n = g.node(static_cast<graph::NodeId>(id));
    if (n.op == graph::Op::Const || n.op == graph::Op::Input) continue;
    ++ops;
    if (n.a >= 0) used[static_cast<std::size_t>(n.a)] = true;
    if (n.b >= 0) used[static_cast<std::size_t>(n.b)] = true;
  }
  return ops;
}

// Factorisation lines of one LU plan: the multiply-adds and, per column, a
// comparison per candidate pivot row and, with more than one candidate, the
// row exchange.
// A QR plan's are its multiply-adds and, per column, the reflector's set-up.
long factorization_bytes(const NewtonBlock& block) {
  if (block.householder) return block.qr.flops * kBytesPerFlop + block.qr.m * kBytesPerExchange;
  const LuPlan& plan = block.plan;
  long pivoting = 0;
  for (const std::vector<int>& rows : plan.candidates)
    pivoting += static_cast<long>(rows.size()) * kBytesPerComparison + (rows.size() > 1 ? plan.m * kBytesPerExchange : 0);
  return plan.flops * kBytesPerFlop + pivoting;
}

long filled(const Pattern& fill) {
  long n = 0;
  for (const auto& row : fill)
    for (bool b : row) n += b;
  return n;
}

}  // namespace

void check_unknowns(const model::Model& model, const methods::Tableau& tableau, const Options& options) {
  const long unknowns = static_cast<long>(tableau.stages()) * (model.nx() + model.nz());
  if (unknowns <= options.max_unknowns) return;
  throw std::invalid_argument(
      options.method + " on this model has " + std::to_string(tableau.stages()) + " stages x " +
      std::to_string(model.nx() + model.nz()) + " states = " + std::to_string(unknowns) +
      " unknowns per step, above the limit of " + std::to_string(options.max_unknowns) +
      ": fully unrolled code grows with their cube. Use a method with fewer stages, or raise the limit with "
      "--max-unknowns " + std::to_string(unknowns));
}

long estimate_source_bytes(const EmitContext& ctx, const NewtonStructure* newton,
                           const std::vector<OutputGroupPlan>& plans) {
  const ModelFunctions& f = ctx.fns;
  const long s = ctx.stages(), nw = ctx.nw(), nx = ctx.nx();
  // The model functions: values and Jacobian (the public functions wrap
  // them), for implicit DAEs once more for the algebraic rows.
  const long values = program_operations(ctx.model.graph, f, false);
  const long jacobian = program_operations(ctx.model.graph, f, true) + static_cast<long>(f.jac.size());
  const long copies = newton && ctx.nz() > 0 ? 2 : 1;
  long bytes = kFixedBytes + copies * (values + jacobian) * kBytesPerOperation;
  if (newton && ctx.nz() > 0) {  // the algebraic system: consistency, end point, dz/dw
    const long nz = ctx.nz();
    bytes += kAlgebraicBytes + nz * (nz * (1 + nw) + nx * nw) * kBytesPerTerm;
  }
  // Jacobian entries by state of each row: the terms of a sensitivity
  // right-hand side per direction and stage.
  long state_entries = 0;
  for (const ModelFunctions::Entry& e : f.jac) state_entries += e.col < nx;
  if (newton) {
    // Per stage unknown: its residual, its Newton update, its start value and
    // its extrapolation from every stage.
    bytes += ctx.nk() * (s + 3) * kBytesPerTerm;
    std::vector<int> block_of(static_cast<std::size_t>(ctx.ny()));
    long solve_terms = 0;
    for (std::size_t b = 0; b < newton->blocks.size(); ++b) {
      const NewtonBlock& block = newton->blocks[b];
      for (int q : block.members) block_of[static_cast<std::size_t>(q)] = static_cast<int>(b);
      if (!block.runtime()) continue;
      const long fill = filled(block.fill());
      bytes += fill * s * kBytesPerTerm + factorization_bytes(block);  // assembly and factorisation
      solve_terms += fill;
    }
    // The couplings to blocks solved before: through x every stage reaches
    // every stage (h A), through der(x) and z only its own.
    for (const ModelFunctions::Entry& e : f.jac) {
      const bool through_x = e.col < nx;
      const int unknown = through_x ? e.col : e.col >= f.z_column(0) ? nx + e.col - f.z_column(0) : e.col - f.xdot_column(0);
      if (e.col >= nx && e.col < f.xdot_column(0)) continue;  // u, p
      if (block_of[static_cast<std::size_t>(unknown)] != block_of[static_cast<std::size_t>(e.row)])
        solve_terms += through_x ? s * s : s;
    }
    // FD's perturbed iterations call the nominal solve; the other schemes
    // solve once per direction (IND-AD once per iteration, in a function).
    const long solves = 1 + (ctx.sensitivities() && ctx.options.sens != Sensitivities::Fd ? nw : 0);
    bytes += solves * solve_terms * kBytesPerTerm;
  }
  const long nk = ctx.nk();
  switch (ctx.options.sens) {
    case Sensitivities::IftR:
    case Sensitivities::Ift: bytes += nw * s * (state_entries + ctx.ny()) * kBytesPerTerm; break;
    case Sensitivities::IndAd:  // the residual with dX_i and dF/dK dK, the update, the extrapolation of dK
      bytes += nw * (s * (state_entries + ctx.ny()) + s * nx * (s + 1) + 2 * nk + s * nk) * kBytesPerTerm;
      break;
    case Sensitivities::Fd:  // the perturbed start, the difference quotients, the extrapolation of dK
      bytes += nw * (nx + 3 * nk + s * nk) * kBytesPerTerm;
      break;
    case Sensitivities::None: break;
  }
  for (const OutputGroupPlan& g : plans)
    bytes += static_cast<long>(g.points.size()) * kBytesPerTableEntry +
             static_cast<long>(g.taus.size()) * (s + 2) * kBytesPerTerm +
             g.ny() * (ctx.sensitivities() ? nw + 1 : 1) * s * kBytesPerTerm;
  return bytes;
}

void check_code_size(long estimated_bytes, const Options& options) {
  const long kb = (estimated_bytes + 1023) / 1024;
  if (kb <= options.max_code_kb) return;
  throw std::invalid_argument("the generated source would be about " + std::to_string(kb) +
                              " KB, above the limit of " + std::to_string(options.max_code_kb) +
                              " KB: use a method with fewer stages, --sens none, or raise the limit with "
                              "--max-code-kb " + std::to_string(kb));
}

}  // namespace irkgen::codegen
