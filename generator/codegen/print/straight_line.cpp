#include "codegen/print/straight_line.h"

#include <unordered_map>
#include <unordered_set>

namespace irkgen::codegen {
namespace {

using graph::Node;
using graph::NodeId;
using graph::Op;

bool is_leaf(const Node& n) { return n.op == Op::Const || n.op == Op::Input; }

// Post-order of the nodes reachable from roots, without recursion so that
// long chains cannot exhaust the host stack.
std::vector<NodeId> schedule(const graph::Graph& g, const std::vector<NodeId>& roots) {
  std::vector<NodeId> order;
  std::unordered_set<NodeId> done;
  std::vector<std::pair<NodeId, int>> stack;
  for (NodeId root : roots) {
    if (done.count(root)) continue;
    stack.emplace_back(root, 0);
    while (!stack.empty()) {
      auto& [id, state] = stack.back();
      const Node& n = g.node(id);
      if (done.count(id)) {
        stack.pop_back();
        continue;
      }
      const NodeId kids[2] = {n.a, n.b};
      if (state < 2) {
        const NodeId kid = kids[state++];
        if (kid >= 0 && !done.count(kid)) stack.emplace_back(kid, 0);
        continue;
      }
      done.insert(id);
      order.push_back(id);
      stack.pop_back();
    }
  }
  return order;
}

}  // namespace

std::vector<Op> ops_used(const graph::Graph& g, const std::vector<NodeId>& roots) {
  std::vector<Op> ops;
  for (NodeId id : schedule(g, roots)) ops.push_back(g.node(id).op);
  return ops;
}

// Node ids are topologically ordered (children first), so one backward
// sweep marks what the used nodes reach.
long operations(const graph::Graph& g, std::vector<bool> used, bool math_only) {
  long ops = 0;
  for (std::size_t id = g.size(); id-- > 0;) {
    if (!used[id]) continue;
    const Node& n = g.node(static_cast<NodeId>(id));
    if (is_leaf(n)) continue;
    ops += !math_only || CPrinter::needs_libm(n.op);
    if (n.a >= 0) used[static_cast<std::size_t>(n.a)] = true;
    if (n.b >= 0) used[static_cast<std::size_t>(n.b)] = true;
  }
  return ops;
}

bool reads_input(const graph::Graph& g, const std::vector<NodeId>& roots, graph::InputKind kind) {
  for (NodeId id : schedule(g, roots)) {
    const Node& n = g.node(id);
    if (n.op == Op::Input && n.input_kind == kind) return true;
  }
  return false;
}

StraightLine lower(const graph::Graph& g, const std::vector<Assignment>& outputs,
                   const InputSpelling& spell, const CPrinter& printer) {
  StraightLine out;
  std::vector<NodeId> roots;
  for (const Assignment& a : outputs) roots.push_back(a.value);
  std::unordered_map<NodeId, std::string> names;

  auto ref = [&](NodeId id) -> std::string {
    const Node& n = g.node(id);
    if (n.op == Op::Const) return printer.operand(n.value);
    if (n.op == Op::Input) {
      out.reads[static_cast<int>(n.input_kind)] = true;
      return spell(n);
    }
    return names.at(id);
  };

  auto expression = [&](const Node& n) -> std::string {
    switch (n.op) {
      case Op::Add: return ref(n.a) + " + " + ref(n.b);
      case Op::Sub: return ref(n.a) + " - " + ref(n.b);
      case Op::Mul: return ref(n.a) + " * " + ref(n.b);
      case Op::Div: return ref(n.a) + " / " + ref(n.b);
      case Op::Neg: return "-" + ref(n.a);
      case Op::Min: return ref(n.a) + " < " + ref(n.b) + " ? " + ref(n.a) + " : " + ref(n.b);
      case Op::Max: return ref(n.a) + " > " + ref(n.b) + " ? " + ref(n.a) + " : " + ref(n.b);
      case Op::Sign:
        return ref(n.a) + " > 0 ? " + printer.literal(1) + " : (" + ref(n.a) + " < 0 ? " +
               printer.literal(-1) + " : " + printer.literal(0) + ")";
      default:
        if (graph::is_binary(n.op))
          return printer.math_macro(n.op) + "(" + ref(n.a) + ", " + ref(n.b) + ")";
        return printer.math_macro(n.op) + "(" + ref(n.a) + ")";
    }
  };

  // A divisor of two or more divisions is inverted once and the divisions
  // become multiplications (a division costs 14 cycles on a Cortex-M4F, a
  // multiplication one); 1/b, when the program has it, is that reciprocal.
  const std::vector<NodeId> order = schedule(g, roots);
  std::unordered_map<NodeId, int> divisions;
  for (NodeId id : order)
    if (g.node(id).op == Op::Div) ++divisions[g.node(id).b];
  std::unordered_map<NodeId, std::string> reciprocal;  // divisor -> the temporary holding 1/b
  int temporaries = 0;
  auto declare = [&](const std::string& value) {
    const std::string name = "a" + std::to_string(temporaries++);
    out.declarations.line("const " + printer.real() + " " + name + " = " + value + ";");
    return name;
  };
  for (NodeId id : order) {
    const Node& n = g.node(id);
    if (is_leaf(n)) continue;
    if (n.op != Op::Div || divisions.at(n.b) < 2) {
      names.emplace(id, declare(expression(n)));
      continue;
    }
    if (!reciprocal.count(n.b)) reciprocal.emplace(n.b, declare(printer.literal(1) + " / " + ref(n.b)));
    names.emplace(id, g.is_constant(n.a, 1) ? reciprocal.at(n.b) : declare(ref(n.a) + " * " + reciprocal.at(n.b)));
  }
  for (const Assignment& a : outputs) out.assignments.line(a.target + " = " + ref(a.value) + ";");
  return out;
}

}  // namespace irkgen::codegen
