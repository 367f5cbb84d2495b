#include "codegen/newton_blocks.h"

#include <algorithm>
#include <functional>
#include <stdexcept>

namespace irkgen::codegen {
namespace {

// Tarjan's strongly connected components of "der(x_r) depends on x_c"; a
// component is emitted after every component it depends on.
std::vector<std::vector<int>> components(const OdeFunctions& fns) {
  const int n = fns.nx;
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
      if (!fns.entry(v, w)) continue;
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
  const int s = ctx.stages(), nx = ctx.nx();
  for (const std::vector<int>& comp : components(ctx.fns)) {
    NewtonBlock b;
    b.states = comp;
    for (int i = 0; i < s; ++i)
      for (int r : comp) b.unknowns.push_back(i * nx + r);
    b.identity = true;
    b.constant = true;
    for (int r : comp)
      for (int c : comp) {
        const OdeFunctions::Entry* e = ctx.fns.entry(r, c);
        b.identity = b.identity && !e;
        b.constant = b.constant && (!e || e->constant);
      }
    if (b.identity) b.constant = false;
    if (b.constant) {
      const int q = static_cast<int>(comp.size()), m = s * q;
      std::vector<std::vector<long double>> a(static_cast<std::size_t>(m), std::vector<long double>(static_cast<std::size_t>(m), 0));
      for (int i = 0; i < s; ++i)
        for (int j = 0; j < s; ++j)
          for (int t = 0; t < q; ++t)
            for (int u = 0; u < q; ++u) {
              const OdeFunctions::Entry* e = ctx.fns.entry(comp[t], comp[u]);
              a[i * q + t][j * q + u] = (i == j && t == u ? 1 : 0) - (e ? ctx.h * ctx.tableau.a(i, j) * e->value : 0);
            }
      if (!b.constant_lu.factorise(a))
        throw std::invalid_argument("the Newton matrix block of " + block_name(ctx.model, b) +
                                    " is singular at this step size; change --steps or --horizon");
    } else if (!b.identity) {
      const int q = static_cast<int>(comp.size()), m = s * q;
      Pattern p(static_cast<std::size_t>(m), std::vector<bool>(static_cast<std::size_t>(m), false));
      for (int i = 0; i < s; ++i)
        for (int j = 0; j < s; ++j)
          for (int t = 0; t < q; ++t)
            for (int u = 0; u < q; ++u)
              p[i * q + t][j * q + u] = (i == j && t == u) ||
                                        (ctx.tableau.a(i, j) != 0 && ctx.fns.entry(comp[t], comp[u]) != nullptr);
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
  for (int r : block.states) names += (names.empty() ? "" : " ") + m.states[static_cast<std::size_t>(r)].name;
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
  const int q = static_cast<int>(block.states.size());
  const int i = row / q, j = col / q;
  const int r = block.states[static_cast<std::size_t>(row % q)], c = block.states[static_cast<std::size_t>(col % q)];
  LinearCombination v(ctx);
  if (row == col) v.add_constant(1);
  v.add_jacobian(-ctx.h * ctx.tableau.a(i, j), i * ctx.varying(), r, c);
  return v.str();
}

}  // namespace irkgen::codegen
