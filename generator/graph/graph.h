// Hash-consed expression DAG with simplification on construction.
//
// Every node is created through Graph, which folds constants, applies a small
// set of algebraic identities and returns an existing node when an identical one
// exists. Structural zeros therefore show up as the constant node 0, which is
// how sparsity is detected downstream.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace irkgen::graph {

using NodeId = std::int32_t;

// The node list. Unary functions keep the model language's names.
#define IRKGEN_GRAPH_OPS(X)                                                        \
  X(Const) X(Input) X(Add) X(Sub) X(Mul) X(Div) X(Neg) X(Pow) X(Atan2) X(Min)      \
  X(Max) X(Sin) X(Cos) X(Tan) X(Asin) X(Acos) X(Atan) X(Sinh) X(Cosh) X(Tanh)      \
  X(Exp) X(Log) X(Sqrt) X(Abs) X(Sign)

enum class Op : std::uint8_t {
#define IRKGEN_ENUM(name) name,
  IRKGEN_GRAPH_OPS(IRKGEN_ENUM)
#undef IRKGEN_ENUM
};

const char* op_name(Op op);
bool is_unary(Op op);
bool is_binary(Op op);

// What an Input node stands for. The integrator emitters map each kind to a
// C array (or scalar for Time).
enum class InputKind : std::uint8_t { Time, State, Control, Parameter, StateDerivative, Algebraic };
constexpr int kInputKinds = 6;

struct Node {
  Op op = Op::Const;
  NodeId a = -1;
  NodeId b = -1;
  long double value = 0;            // Const only
  InputKind input_kind = InputKind::Time;  // Input only
  int input_index = 0;              // Input only
};

class Graph {
 public:
  NodeId constant(long double value);
  NodeId input(InputKind kind, int index);
  NodeId unary(Op op, NodeId a);
  NodeId binary(Op op, NodeId a, NodeId b);

  NodeId add(NodeId a, NodeId b) { return binary(Op::Add, a, b); }
  NodeId sub(NodeId a, NodeId b) { return binary(Op::Sub, a, b); }
  NodeId mul(NodeId a, NodeId b) { return binary(Op::Mul, a, b); }
  NodeId div(NodeId a, NodeId b) { return binary(Op::Div, a, b); }
  NodeId neg(NodeId a) { return unary(Op::Neg, a); }

  const Node& node(NodeId id) const { return nodes_[static_cast<std::size_t>(id)]; }
  std::size_t size() const { return nodes_.size(); }
  bool is_constant(NodeId id) const { return node(id).op == Op::Const; }
  bool is_constant(NodeId id, long double value) const {
    return is_constant(id) && node(id).value == value;
  }
  bool is_zero(NodeId id) const { return is_constant(id, 0); }

  // Human-readable form, for --dump and test failure messages.
  std::string to_string(NodeId id) const;

 private:
  NodeId intern(const Node& n);
  NodeId fold_unary(Op op, long double a);
  NodeId simplify_binary(Op op, NodeId a, NodeId b);

  struct KeyHash {
    std::size_t operator()(const Node& n) const;
  };
  struct KeyEqual {
    bool operator()(const Node& x, const Node& y) const;
  };
  std::vector<Node> nodes_;
  std::unordered_map<Node, NodeId, KeyHash, KeyEqual> index_;
};

}  // namespace irkgen::graph
