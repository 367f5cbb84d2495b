#include "model/structure.h"

#include <algorithm>


#include "graph/derivative.h"

namespace irkgen::model {
namespace {

using graph::InputKind;
using graph::NodeId;

// A bipartite graph of equations (rows) and unknowns (columns).
struct Bipartite {
  std::vector<std::vector<int>> row_columns;  // per row, the unknowns it contains
  std::vector<int> column_row;                // matching: row of each column, -1 if free
  std::vector<int> row_column;                // matching: column of each row, -1 if free
};

// Kuhn's augmenting paths, iterative so that 10^4 unknowns cannot exhaust the stack.
bool augment(Bipartite& g, int start_row) {
  std::vector<int> parent_row(g.column_row.size(), -1);  // the row a column was reached from
  std::vector<int> queue = {start_row};
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int row = queue[head];
    for (int col : g.row_columns[static_cast<std::size_t>(row)]) {
      if (parent_row[static_cast<std::size_t>(col)] >= 0) continue;
      parent_row[static_cast<std::size_t>(col)] = row;
      const int next = g.column_row[static_cast<std::size_t>(col)];
      if (next >= 0) {
        queue.push_back(next);
        continue;
      }
      // Free column: flip the path back to start_row.
      for (int c = col; c >= 0;) {
        const int r = parent_row[static_cast<std::size_t>(c)];
        const int previous = g.row_column[static_cast<std::size_t>(r)];
        g.column_row[static_cast<std::size_t>(c)] = r;
        g.row_column[static_cast<std::size_t>(r)] = c;
        c = previous;
      }
      return true;
    }
  }
  return false;
}

std::string at(SourceLoc loc) { return std::to_string(loc.line) + ":" + std::to_string(loc.col); }

struct Part {
  std::vector<int> equations;  // indices into model.equations
  std::vector<std::string> unknown_names;
  std::vector<SourceLoc> unknown_locs;
  InputKind kind;              // StateDerivative or Algebraic
  const char* matrix;          // for the message
};

// Matches part.equations to its unknowns; returns the equation index of each unknown.
std::vector<int> match(Model& m, const Part& part) {
  const int n = static_cast<int>(part.unknown_names.size());
  std::vector<NodeId> values, vars;
  for (int e : part.equations) values.push_back(m.equations[static_cast<std::size_t>(e)].value);
  for (int c = 0; c < n; ++c) vars.push_back(m.graph.input(part.kind, c));
  const auto jac = graph::jacobian(m.graph, values, vars);
  Bipartite g;
  g.row_columns.resize(static_cast<std::size_t>(n));
  g.column_row.assign(static_cast<std::size_t>(n), -1);
  g.row_column.assign(static_cast<std::size_t>(n), -1);
  for (int r = 0; r < n; ++r) {
    const Equation& eq = m.equations[static_cast<std::size_t>(part.equations[static_cast<std::size_t>(r)])];
    for (int c = 0; c < n; ++c)
      if (eq.explicit_state == c || !m.graph.is_zero(jac[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]))
        g.row_columns[static_cast<std::size_t>(r)].push_back(c);
  }
  for (int r = 0; r < n; ++r) augment(g, r);
  for (int c = 0; c < n; ++c) {
    if (g.column_row[static_cast<std::size_t>(c)] >= 0) continue;
    // Hall set: the unknowns reachable from c by alternating paths appear
    // only in the equations matched to the others, one too few.
    std::vector<bool> in_set(static_cast<std::size_t>(n), false), row_seen(static_cast<std::size_t>(n), false);
    std::vector<int> columns = {c}, rows;
    in_set[static_cast<std::size_t>(c)] = true;
    for (std::size_t head = 0; head < columns.size(); ++head)
      for (int r = 0; r < n; ++r) {
        if (row_seen[static_cast<std::size_t>(r)]) continue;
        const auto& cols = g.row_columns[static_cast<std::size_t>(r)];
        bool contains = false;
        for (int x : cols) contains = contains || x == columns[head];
        if (!contains) continue;
        row_seen[static_cast<std::size_t>(r)] = true;
        rows.push_back(r);
        const int next = g.row_column[static_cast<std::size_t>(r)];
        if (next >= 0 && !in_set[static_cast<std::size_t>(next)]) {
          in_set[static_cast<std::size_t>(next)] = true;
          columns.push_back(next);
        }
      }
    std::sort(columns.begin(), columns.end());
    std::string names;
    for (int col : columns) names += (names.empty() ? "" : ", ") + part.unknown_names[static_cast<std::size_t>(col)];
    std::string where;
    for (int r : rows)
      where += (where.empty() ? "" : ", ") +
               at(m.equations[static_cast<std::size_t>(part.equations[static_cast<std::size_t>(r)])].loc);
    const bool one = columns.size() == 1;
    std::string message = "the model is not index 1: " + names + (one ? " appears" : " appear");
    message += rows.empty() ? " in no " : " only in the equation" + std::string(rows.size() == 1 ? "" : "s") + " at " +
                                              where + " (" + std::to_string(rows.size()) + " for " +
                                              std::to_string(columns.size()) + " unknowns) among the ";
    message += std::string(part.kind == InputKind::Algebraic ? "algebraic" : "differential") + " equations, so " +
               part.matrix + " is structurally singular; reduce the index (differentiate the constraints " +
               "until every unknown can be solved for) or declare the right unknowns";
    const SourceLoc loc = rows.empty() ? part.unknown_locs[static_cast<std::size_t>(c)]
                                       : m.equations[static_cast<std::size_t>(part.equations[static_cast<std::size_t>(rows.front())])].loc;
    throw ModelError(m.path, loc, message);
  }
  std::vector<int> out;
  for (int c = 0; c < n; ++c)
    out.push_back(part.equations[static_cast<std::size_t>(g.column_row[static_cast<std::size_t>(c)])]);
  return out;
}

}  // namespace

void match_unknowns(Model& m) {
  Part differential{{}, {}, {}, InputKind::StateDerivative, "d f/d der(x)"};
  Part algebraic{{}, {}, {}, InputKind::Algebraic, "d g/d z"};
  for (std::size_t e = 0; e < m.equations.size(); ++e)
    (m.equations[e].differential ? differential : algebraic).equations.push_back(static_cast<int>(e));
  for (const Symbol& s : m.states) {
    differential.unknown_names.push_back("der(" + s.name + ")");
    differential.unknown_locs.push_back(s.loc);
  }
  for (const Symbol& s : m.algebraics) {
    algebraic.unknown_names.push_back(s.name);
    algebraic.unknown_locs.push_back(s.loc);
  }
  m.matching = match(m, differential);
  const std::vector<int> z = match(m, algebraic);
  m.matching.insert(m.matching.end(), z.begin(), z.end());
}

}  // namespace irkgen::model
