// The checked model: declared symbols and the equations as graph nodes.
#pragma once

#include <map>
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

// One model equation, over Input nodes of every kind (Time, State,
// StateDerivative and Algebraic indexed like states/algebraics, Control,
// Parameter).
struct Equation {
  SourceLoc loc;
  // Explicit `der(x_s) = f`: the state s, and value is f. Otherwise -1, and
  // value is rhs - lhs, which the equation sets to 0.
  int explicit_state = -1;
  bool differential = true;  // contains der(); algebraic equations do not
  graph::NodeId value = -1;
};

// An output group `output NAME = e1, e2, ...`: values over t, states,
// der(states), algebraic states, controls and parameters (thesis eq. 5.2),
// evaluated on a grid only when the generator is asked for it.
struct OutputGroup {
  std::string name;
  SourceLoc loc;
  std::vector<graph::NodeId> values;
};

struct Model {
  std::string name;
  std::string path;
  std::vector<Symbol> states;
  std::vector<Symbol> algebraics;
  std::vector<Symbol> controls;
  std::vector<Symbol> parameters;
  graph::Graph graph;
  std::vector<Equation> equations;  // in file order
  // The index-1 structure (model/structure.h): stage unknown q, which is
  // der(x_q) for q < nx and z_{q-nx} otherwise, is determined by
  // equations[matching[q]]; differential equations take the der() unknowns.
  std::vector<int> matching;
  std::vector<OutputGroup> outputs;  // in file order

  const OutputGroup* output(const std::string& group) const;

  int nx() const { return static_cast<int>(states.size()); }
  int nz() const { return static_cast<int>(algebraics.size()); }
  int nu() const { return static_cast<int>(controls.size()); }
  int np() const { return static_cast<int>(parameters.size()); }
  // The model file's name without its directory, for generated comments:
  // the output must not depend on where the generator ran.
  std::string file_name() const { return path.substr(path.find_last_of("/\\") + 1); }
  // An explicit ODE: no algebraic state and every equation der(x) = f.
  bool is_ode() const;
  // Where the model first needs an implicit method (an algebraic state or an
  // implicit equation); only meaningful when !is_ode().
  SourceLoc first_implicit_loc() const;
};

// Values that replace top-level consts (`--const N=5`), by name.
using ConstOverrides = std::map<std::string, long double>;

// Resolves names, checks the rules of the language, unrolls loops and
// builds the graph. Throws ModelError at the first problem, and
// std::invalid_argument for an override that names no top-level const.
Model check(const ast::File& file, const ConstOverrides& overrides = {});

// Reads, parses and checks a model file. Throws ModelError (also for a file
// that cannot be read, at 1:1).
Model load(const std::string& path, const ConstOverrides& overrides = {});
}  // namespace irkgen::model
