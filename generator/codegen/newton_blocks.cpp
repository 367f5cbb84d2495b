#include "codegen/newton_blocks.h"

#include <algorithm>
#include <functional>
#include <stdexcept>

namespace irkgen::codegen {
namespace {

// Tarjan's strongly connected components of "row q contains unknown c"; a
// component is emitted after every component it depends on.
std::vector<std::vector<int>> components(const ModelFunctions& fns) {
  const int n = fns.ny();
  std::vector<int> index(static_cast<std::size_t>(n), -1), low(static_cast<std::size_t>(n), 0);
  std::vector<bool> on_stack(static_cast<std::size_t>(n), false);
  std::vector<int> stack;
  std::vector<std::vector<int>> out;
  int counter = 0;
  std::function<void(int)> visit = [&](int v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on_stack[v] = true;
    for (int w = 0; w < n; ++w) {
      if (w == v || !fns.depends(v, w)) continue;
      if (index[w] < 0) {
        visit(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on_stack[w]) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] == index[v]) {
      std::vector<int> comp;
      int w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        comp.push_back(w);
      } while (w != v);
      std::sort(comp.begin(), comp.end());
      out.push_back(comp);
    }
  };
  for (int v = 0; v < n; ++v)
    if (index[v] < 0) visit(v);
  return out;
}

}  // namespace

NewtonStructure analyse_newton(const EmitContext& ctx) {
  NewtonStructure ns;
  const int s = ctx.stages(), ny = ctx.ny();
  for (const std::vector<int>& comp : components(ctx.fns)) {
    NewtonBlock b;
    b.members = comp;
    for (int i = 0; i < s; ++i)
      for (int q : comp) b.unknowns.push_back(i * ny + q);
    const int q = static_cast<int>(comp.size()), m = s * q;
    // The block's entries, with their values where all are constant.
    Pattern p(static_cast<std::size_t>(m), std::vector<bool>(static_cast<std::size_t>(m), false));
    std::vector<std::vector<long double>> a(static_cast<std::size_t>(m), std::vector<long double>(static_cast<std::size_t>(m), 0));
    b.identity = true;
    b.constant = true;
    for (int i = 0; i < s; ++i)
      for (int j = 0; j < s; ++j)
        for (int t = 0; t < q; ++t)
          for (int u = 0; u < q; ++u)
            newton_terms(ctx, i, j, comp[t], comp[u], [&](long double coefficient, const ModelFunctions::Entry* e) {
              p[i * q + t][j * q + u] = true;
              b.identity = b.identity && !e;
              b.constant = b.constant && (!e || e->constant);
              a[i * q + t][j * q + u] += coefficient * (e ? e->value : 1);
            });
    if (b.identity) b.constant = false;
    if (b.constant) {
      if (!b.constant_lu.factorise(a))
        throw std::invalid_argument("the Newton matrix block of " + block_name(ctx.model, b) +
                                    " is singular at this step size; change --steps or --horizon");
    } else if (!b.identity) {
      b.householder = ctx.options.linear_solver == LinearSolver::Qr;
      if (b.householder)
        b.qr = plan_qr(p);
      else
        b.plan = plan_lu(p);
      b.lu_offset = ns.lu_size;
      b.row_offset = ns.rows;
      ns.lu_size += m * m;
      ns.rows += m;
    }
    ns.blocks.push_back(b);
  }
  return ns;
}

namespace {

std::string state_names(const model::Model& m, const NewtonBlock& block) {
  std::string names;
  for (int q : block.members) {
    const bool state = q < m.nx();
    const std::string& name = state ? m.states[static_cast<std::size_t>(q)].name
                                    : m.algebraics[static_cast<std::size_t>(q - m.nx())].name;
    names += (names.empty() ? "" : " ") + name;
  }
  return names;
}

}  // namespace

std::string block_name(const model::Model& m, const NewtonBlock& block) { return "{" + state_names(m, block) + "}"; }

std::string NewtonStructure::describe(const model::Model& m) const {
  std::string out;
  for (const NewtonBlock& b : blocks) {
    const char* brackets = b.identity ? "[]" : b.constant ? "()" : "{}";
    out += (out.empty() ? "" : " ") + std::string(1, brackets[0]) + state_names(m, b) + brackets[1];
  }
  return out;
}

std::string newton_entry(const EmitContext& ctx, const NewtonBlock& block, int row, int col) {
  const int q = static_cast<int>(block.members.size());
  const int i = row / q, j = col / q;
  LinearCombination v(ctx);
  newton_terms(ctx, i, j, block.members[static_cast<std::size_t>(row % q)], block.members[static_cast<std::size_t>(col % q)],
               [&](long double coefficient, const ModelFunctions::Entry* e) {
                 if (e)
                   v.add_jacobian(coefficient, i * ctx.varying(), e->row, e->col);
                 else
                   v.add_constant(coefficient);
               });
  return v.str();
}

}  // namespace irkgen::codegen
