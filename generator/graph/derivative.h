// Symbolic forward differentiation on the expression DAG.
//
// The derivative of a node is itself a node of the same graph, so Jacobian
// entries share subexpressions with the function and with each other, and an
// entry that simplifies to the constant 0 is a structural zero.
#pragma once

#include <vector>

#include "graph/graph.h"

namespace irkgen::graph {

// d expr / d var, where var is an Input node.
NodeId differentiate(Graph& g, NodeId expr, NodeId var);

// Row-major Jacobian: result[i][j] = d exprs[i] / d vars[j].
std::vector<std::vector<NodeId>> jacobian(Graph& g, const std::vector<NodeId>& exprs,
                                          const std::vector<NodeId>& vars);

}  // namespace irkgen::graph
