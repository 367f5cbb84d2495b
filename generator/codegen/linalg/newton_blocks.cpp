#include "codegen/linalg/newton_blocks.h"

#include <algorithm>
#include <functional>
#include <numeric>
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

using Matrix = std::vector<std::vector<long double>>;

std::vector<int> stage_unknowns(const StageEquations& eq, const std::vector<int>& stages,
                                const std::vector<int>& members) {
  std::vector<int> unknowns;
  for (int i : stages)
    for (int q : members) unknowns.push_back(i * eq.ny() + q);
  return unknowns;
}

// Calls term(coefficient, entry) for the terms of the reduced block's entry
// (row, col) (block-local, the stage unknowns in the order of block.unknowns):
// M's, then those of -M_RE C (newton_blocks.h). entry is nullptr for a
// constant coefficient.
template <class Term>
void reduced_terms(const StageEquations& eq, const NewtonBlock& block, int row, int col, Term term) {
  const int ny = eq.ny();
  const int row_unknown = block.unknowns[static_cast<std::size_t>(row)];
  const int col_unknown = block.unknowns[static_cast<std::size_t>(col)];
  const int i = row_unknown / ny, r = row_unknown % ny;
  newton_terms(eq, i, col_unknown / ny, r, col_unknown % ny, term);
  const Elimination& el = block.eliminated;
  for (std::size_t k = 0; k < el.unknowns.size(); ++k) {
    const long double c = el.recovery[k][static_cast<std::size_t>(col)];
    if (c == 0) continue;
    newton_terms(eq, i, el.unknowns[k] / ny, r, el.unknowns[k] % ny,
                 [&](long double coefficient, const ModelFunctions::Entry* entry) { term(-coefficient * c, entry); });
  }
}

Pattern reduced_pattern(const StageEquations& eq, const NewtonBlock& block) {
  const std::size_t m = block.unknowns.size();
  Pattern p(m, std::vector<bool>(m, false));
  for (std::size_t row = 0; row < m; ++row)
    for (std::size_t col = 0; col < m; ++col)
      reduced_terms(eq, block, static_cast<int>(row), static_cast<int>(col),
                    [&](long double, const ModelFunctions::Entry*) { p[row][col] = true; });
  return p;
}

// M's entries in rows `rows` and columns `cols` (member lists, stage-major
// over their stage unknowns in `stages`), all of them constant.
Matrix constant_part(const StageEquations& eq, const std::vector<int>& stages, const std::vector<int>& rows,
                     const std::vector<int>& cols) {
  const int s = static_cast<int>(stages.size()), nr = static_cast<int>(rows.size()),
            nc = static_cast<int>(cols.size());
  Matrix a(static_cast<std::size_t>(s * nr), std::vector<long double>(static_cast<std::size_t>(s * nc), 0));
  for (int i = 0; i < s; ++i)
    for (int j = 0; j < s; ++j)
      for (int t = 0; t < nr; ++t)
        for (int u = 0; u < nc; ++u)
          newton_terms(eq, stages[i], stages[j], rows[t], cols[u],
                       [&](long double coefficient, const ModelFunctions::Entry* e) {
                         a[i * nr + t][j * nc + u] += coefficient * (e ? e->value : 1);
                       });
  return a;
}

bool is_identity(const Matrix& a) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < a.size(); ++j)
      if (a[i][j] != (i == j ? 1 : 0)) return false;
  return true;
}

// Eliminates the rows of the run-time block whose entries in its unknowns
// are all constant, when M_EE is regular and the reduced factorisation
// costs fewer multiply-adds than the whole one. Returns the block's pattern
// (`whole` when nothing is eliminated).
Pattern eliminate_constant_rows(const StageEquations& eq, const Pattern& whole, NewtonBlock& b) {
  Elimination el;
  std::vector<int> reduced;
  for (int q : b.members) {
    bool constant = true;
    for (int i : b.stages)
      for (int j : b.stages)
        for (int c : b.members)
          newton_terms(eq, i, j, q, c, [&](long double, const ModelFunctions::Entry* e) {
            constant = constant && (!e || e->constant);
          });
    (constant ? el.members : reduced).push_back(q);
  }
  if (el.members.empty() || reduced.empty()) return whole;
  el.unknowns = stage_unknowns(eq, b.stages, el.members);
  const Matrix m_ee = constant_part(eq, b.stages, el.members, el.members);
  el.recovery = constant_part(eq, b.stages, el.members, reduced);
  el.identity = is_identity(m_ee);
  if (!el.identity) {
    if (!el.lu.factorise(m_ee)) return whole;
    const std::size_t rows = el.recovery.size(), cols = el.recovery.front().size();
    for (std::size_t col = 0; col < cols; ++col) {
      std::vector<long double> column(rows);
      for (std::size_t k = 0; k < rows; ++k) column[k] = el.recovery[k][col];
      column = el.lu.solve(column);
      for (std::size_t k = 0; k < rows; ++k) el.recovery[k][col] = column[k];
    }
  }
  NewtonBlock candidate = b;
  candidate.reduced = reduced;
  candidate.unknowns = stage_unknowns(eq, b.stages, reduced);
  candidate.eliminated = el;
  const Pattern p = reduced_pattern(eq, candidate);
  if (plan_lu(p).flops >= plan_lu(whole).flops) return whole;
  b = candidate;
  return p;
}

// Reorders the run-time block's unknowns by fill_reducing_order when that
// gives a factorisation of fewer multiply-adds (pivoting included: the plan
// is a superset of every pivot sequence's pattern). Returns the block's
// pattern in its order; p is the pattern before.
Pattern order_for_sparsity(const Pattern& p, NewtonBlock& b) {
  const std::vector<int> order = fill_reducing_order(p);
  const Pattern permuted = reordered(p, order);
  if (plan_lu(permuted).flops >= plan_lu(p).flops) return p;
  std::vector<int> unknowns;
  for (int k : order) unknowns.push_back(b.unknowns[static_cast<std::size_t>(k)]);
  b.unknowns = unknowns;
  for (std::vector<long double>& row : b.eliminated.recovery) {
    std::vector<long double> columns;
    for (int k : order) columns.push_back(row[static_cast<std::size_t>(k)]);
    row = columns;
  }
  return permuted;
}

// With one Jacobian per matrix (NewtonStructure::one_jacobian), the run-time
// block b of a later stage takes the factors of the earlier block of its
// component and gamma.
void share_factors(const StageEquations& eq, const NewtonStructure& ns, NewtonBlock& b) {
  if (!ns.one_jacobian) return;
  const int i = b.stages.front();
  for (std::size_t o = 0; o < ns.blocks.size(); ++o) {
    const NewtonBlock& owner = ns.blocks[o];
    const int j = owner.stages.front();
    if (owner.runtime() && owner.shares_factors_of < 0 && owner.members == b.members &&
        eq.tableau.a(j, j) == eq.tableau.a(i, i)) {
      b.shares_factors_of = static_cast<int>(o);
      return;
    }
  }
}

// The blocks of a component: one over all stages, or one per stage.
std::vector<NewtonBlock> component_blocks(const StageEquations& eq, const std::vector<int>& comp) {
  std::vector<std::vector<int>> stage_sets;
  if (eq.blocks_per_stage()) {
    for (int i = 0; i < eq.stages(); ++i) stage_sets.push_back({i});
  } else {
    stage_sets.emplace_back(static_cast<std::size_t>(eq.stages()));
    std::iota(stage_sets.back().begin(), stage_sets.back().end(), 0);
  }
  std::vector<NewtonBlock> blocks;
  for (const std::vector<int>& stages : stage_sets) {
    NewtonBlock b;
    b.members = comp;
    b.reduced = comp;
    b.stages = stages;
    b.unknowns = stage_unknowns(eq, stages, comp);
    blocks.push_back(b);
  }
  return blocks;
}

}  // namespace

NewtonStructure analyse_newton(const StageEquations& eq, const Options& options) {
  NewtonStructure ns;
  // (The adjoint's sweep reads each stage's exact block, as IFT's directions do.)
  ns.one_jacobian = eq.blocks_per_stage() && options.sens != Sensitivities::IftR && options.sens != Sensitivities::Ift &&
                    options.sens != Sensitivities::Adjoint;
  for (const std::vector<int>& comp : components(eq.fns))
    for (NewtonBlock& b : component_blocks(eq, comp)) {
      // Whether the block is the identity or constant, with its values then.
      b.identity = true;
      b.constant = true;
      for (int i : b.stages)
        for (int j : b.stages)
          for (int t : comp)
            for (int u : comp)
              newton_terms(eq, i, j, t, u, [&](long double, const ModelFunctions::Entry* e) {
                b.identity = b.identity && !e;
                b.constant = b.constant && (!e || e->constant);
              });
      if (b.identity) b.constant = false;
      if (b.constant) {
        if (!b.constant_lu.factorise(constant_part(eq, b.stages, comp, comp)))
          throw std::invalid_argument("the Newton matrix block of " + block_name(eq.model, b) +
                                      " is singular at this step size; change --steps or --horizon");
      } else if (!b.identity) {
        Pattern p = reduced_pattern(eq, b);
        if (options.structure == Structure::Eliminate) p = order_for_sparsity(eliminate_constant_rows(eq, p, b), b);
        const int m = static_cast<int>(b.unknowns.size());
        b.householder = options.linear_solver == LinearSolver::Qr;
        if (b.householder)
          b.qr = plan_qr(p);
        else
          b.plan = plan_lu(p);
        b.row_offset = ns.rows;
        ns.rows += m;
        share_factors(eq, ns, b);
        if (b.shares_factors_of >= 0) {
          b.lu_offset = ns.blocks[static_cast<std::size_t>(b.shares_factors_of)].lu_offset;
        } else {
          b.lu_offset = ns.lu_size;
          ns.lu_size += m * m;
        }
      }
      ns.blocks.push_back(b);
    }
  return ns;
}

namespace {

std::string state_names(const model::Model& m, const std::vector<int>& members) {
  std::string names;
  for (int q : members) {
    const bool state = q < m.nx();
    const std::string& name = state ? m.states[static_cast<std::size_t>(q)].name
                                    : m.algebraics[static_cast<std::size_t>(q - m.nx())].name;
    names += (names.empty() ? "" : " ") + name;
  }
  return names;
}

std::string block_unknowns(const model::Model& m, const NewtonBlock& block) {
  if (block.eliminated.empty()) return state_names(m, block.members);
  return state_names(m, block.reduced) + "; " + state_names(m, block.eliminated.members) + " eliminated";
}

}  // namespace

std::string block_name(const model::Model& m, const NewtonBlock& block) { return "{" + block_unknowns(m, block) + "}"; }

std::string NewtonStructure::describe(const model::Model& m) const {
  auto brackets = [](const NewtonBlock& b) { return b.identity ? "[]" : b.constant ? "()" : "{}"; };
  std::string out;
  for (std::size_t first = 0; first < blocks.size();) {
    // A component's blocks, one per stage for a diagonally implicit method:
    // named once, by its last stage's, with each stage's kind when they differ.
    std::size_t last = first + 1;
    while (last < blocks.size() && blocks[last].members == blocks[first].members) ++last;
    const NewtonBlock& b = blocks[last - 1];
    out += (out.empty() ? "" : " ") + std::string(1, brackets(b)[0]) + block_unknowns(m, b) + brackets(b)[1];
    if (last - first > 1) {
      std::string kinds;
      for (std::size_t k = first; k < last; ++k) kinds += brackets(blocks[k]);
      out += " per stage";
      if (kinds.find_first_not_of(brackets(b)) != std::string::npos) out += " " + kinds;
      if (b.shares_factors_of >= 0) out += ", one factorisation for all";
    }
    first = last;
  }
  return out;
}

Combination combine(const StageEquations& eq, const NewtonBlock& block, int row, int col) {
  Combination v;
  reduced_terms(eq, block, row, col, [&](long double coefficient, const ModelFunctions::Entry* e) {
    if (!e || e->constant) {
      v.constant += coefficient * (e ? e->value : 1);
      return;
    }
    auto it = std::find_if(v.terms.begin(), v.terms.end(), [e](const auto& term) { return term.first == e; });
    if (it == v.terms.end())
      v.terms.emplace_back(e, coefficient);
    else
      it->second += coefficient;
  });
  return v;
}

long assembly_terms(const StageEquations& eq, const NewtonBlock& block) {
  long terms = 0;
  const Pattern& fill = block.fill();
  for (std::size_t row = 0; row < fill.size(); ++row)
    for (std::size_t col = 0; col < fill.size(); ++col) {
      if (!fill[row][col]) continue;
      const Combination c = combine(eq, block, static_cast<int>(row), static_cast<int>(col));
      terms += static_cast<long>(c.terms.size()) + (c.constant != 0);
    }
  return terms;
}

}  // namespace irkgen::codegen
