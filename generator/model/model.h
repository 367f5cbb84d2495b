// The checked model: declared symbols and the equations as graph nodes.
#pragma once

#include <string>
#include <vector>

#include "graph/graph.h"
#include "model/ast.h"
#include "model/diagnostics.h"

namespace irkgen::model {

struct Symbol {
  std::string name;
  SourceLoc loc;
};

struct Model {
  std::string name;
  std::string path;
  std::vector<Symbol> states;
  std::vector<Symbol> controls;
  std::vector<Symbol> parameters;
  graph::Graph graph;
  // Explicit ODE: der(states[i]) = ode_rhs[i], over Input nodes of kinds
  // Time, State (index into states), Control and Parameter.
  std::vector<graph::NodeId> ode_rhs;

  int nx() const { return static_cast<int>(states.size()); }
  int nu() const { return static_cast<int>(controls.size()); }
  int np() const { return static_cast<int>(parameters.size()); }
};

// Resolves names, checks the rules of the language and builds the graph.
// Throws ModelError at the first problem.
Model check(const ast::File& file);

// Reads, parses and checks a model file. Throws ModelError (also for a file
// that cannot be read, at 1:1).
Model load(const std::string& path);
}  // namespace irkgen::model
