// Lowering of graph nodes to a straight-line list of C assignments.
//
// Each node the outputs depend on is computed once, in dependency order, into
// a `const` temporary; constants and inputs are printed in place. Shared
// subexpressions (the graph is hash-consed) are therefore shared in C too.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "codegen/print/c_printer.h"
#include "codegen/print/code_writer.h"
#include "graph/graph.h"

namespace irkgen::codegen {

struct Assignment {
  std::string target;  // a C lvalue, e.g. "f[2]"
  graph::NodeId value;
};

// How an Input node is spelled in the function being printed.
using InputSpelling = std::function<std::string(const graph::Node&)>;

// The ops a set of outputs uses (for the math preamble).
std::vector<graph::Op> ops_used(const graph::Graph& g, const std::vector<graph::NodeId>& roots);
// Operations of the straight-line program computing the nodes `used` marks
// (indexed by node id) and what they reach: each node once, leaves free;
// with `math_only` only its math-function calls (CPrinter::needs_libm).
long operations(const graph::Graph& g, std::vector<bool> used, bool math_only = false);
// Whether a set of outputs reads an input of the given kind.
bool reads_input(const graph::Graph& g, const std::vector<graph::NodeId>& roots, graph::InputKind kind);

// The lowered program: declarations of the temporaries (which must open a
// C89 block) and the assignments of the targets, and which input kinds it reads.
struct StraightLine {
  CodeWriter declarations;
  CodeWriter assignments;
  bool reads[graph::kInputKinds] = {};  // indexed by graph::InputKind
};

StraightLine lower(const graph::Graph& g, const std::vector<Assignment>& outputs,
                   const InputSpelling& spell, const CPrinter& printer);

}  // namespace irkgen::codegen
