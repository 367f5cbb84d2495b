// Name resolution, the language's rules, and lowering of the syntax tree to
// graph nodes (constants folded, `let` names inlined as shared subgraphs).
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "model/model.h"
#include "model/parser.h"
#include "model/structure.h"

namespace irkgen::model {
namespace {

using graph::InputKind;
using graph::NodeId;
using graph::Op;

struct Function {
  const char* name;
  Op op;
  int arity;
};

constexpr Function kFunctions[] = {
    {"sin", Op::Sin, 1},   {"cos", Op::Cos, 1},     {"tan", Op::Tan, 1},   {"asin", Op::Asin, 1},
    {"acos", Op::Acos, 1}, {"atan", Op::Atan, 1},   {"atan2", Op::Atan2, 2}, {"sinh", Op::Sinh, 1},
    {"cosh", Op::Cosh, 1}, {"tanh", Op::Tanh, 1},   {"exp", Op::Exp, 1},   {"log", Op::Log, 1},
    {"sqrt", Op::Sqrt, 1}, {"pow", Op::Pow, 2},     {"abs", Op::Abs, 1},   {"min", Op::Min, 2},
    {"max", Op::Max, 2},
};

const Function* find_function(const std::string& name) {
  for (const Function& f : kFunctions)
    if (name == f.name) return &f;
  return nullptr;
}

bool is_reserved(const std::string& name) {
  static const char* const words[] = {"model", "state", "algebraic", "control", "parameter",
                                      "const", "let",   "der",       "output",  "t"};
  for (const char* w : words)
    if (name == w) return true;
  return find_function(name) != nullptr;
}

std::string at(SourceLoc loc) {
  return std::to_string(loc.line) + ":" + std::to_string(loc.col);
}

// Where an expression starts (a binary node's own location is its operator).
SourceLoc start_of(const ast::Expr& e) {
  return e.kind == ast::Expr::Kind::Binary ? start_of(*e.args[0]) : e.loc;
}

bool contains_der(const ast::Expr& e) {
  if (e.kind == ast::Expr::Kind::Call && e.name == "der") return true;
  for (const auto& a : e.args)
    if (contains_der(*a)) return true;
  return false;
}

class Checker {
 public:
  explicit Checker(const ast::File& file) : file_(file) {}

  Model run() {
    model_.path = file_.path;
    model_.name = default_model_name(file_.path);
    collect_declared_names();
    for (const ast::Statement& s : file_.statements) statement(s);
    if (model_.states.empty()) fail(SourceLoc{1, 1}, "the model declares no state");
    check_equation_counts();
    match_unknowns(model_);
    return std::move(model_);
  }

 private:
  enum class Kind { State, Algebraic, Control, Parameter, Const, Let, Output };
  struct Binding {
    Kind kind;
    int index = 0;     // State/Control/Parameter
    NodeId node = -1;  // every kind
    SourceLoc loc;
  };

  [[noreturn]] void fail(SourceLoc loc, const std::string& message) const {
    throw ModelError(file_.path, loc, message);
  }

  // One differential equation per state, one algebraic equation per
  // algebraic state; which equation determines which unknown is left to the
  // structural analysis.
  void check_equation_counts() const {
    for (std::size_t i = 0; i < model_.states.size(); ++i)
      if (!in_der_.count(static_cast<int>(i)))
        fail(model_.states[i].loc, "no equation determines der(" + model_.states[i].name + ")");
    std::vector<const Equation*> differential, algebraic;
    for (const Equation& e : model_.equations) (e.differential ? differential : algebraic).push_back(&e);
    count_check(differential, model_.states, "differential equations", "states", "der()");
    count_check(algebraic, model_.algebraics, "algebraic equations", "algebraic states", "no der()");
  }

  void count_check(const std::vector<const Equation*>& eqs, const std::vector<Symbol>& unknowns,
                   const std::string& what, const std::string& of, const std::string& with) const {
    const std::string counts = std::to_string(eqs.size()) + " " + what + " (with " + with + ") for " +
                               std::to_string(unknowns.size()) + " " + of;
    if (eqs.size() > unknowns.size())
      fail(eqs[unknowns.size()]->loc, "more " + what + " than " + of + ": " + counts);
    if (eqs.size() < unknowns.size())
      fail(unknowns[eqs.size()].loc, "fewer " + what + " than " + of + ": " + counts);
  }

  static std::string default_model_name(const std::string& path) {
    std::string base = path.substr(path.find_last_of("/\\") + 1);
    const auto dot = base.find('.');
    if (dot != std::string::npos) base = base.substr(0, dot);
    std::string out;
    for (char c : base) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
    if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "model_" + out;
    return out;
  }

  // Every name a statement declares, so a use before its declaration gets a
  // message that says so instead of "unknown name".
  void collect_declared_names() {
    for (const ast::Statement& s : file_.statements) {
      if (s.kind == ast::Statement::Kind::Declaration)
        for (const ast::Name& n : s.declaration.names) later_.emplace(n.text, n.loc);
      if (s.kind == ast::Statement::Kind::Definition)
        later_.emplace(s.definition.name.text, s.definition.name.loc);
    }
  }

  void declare(const ast::Name& n, Binding b) {
    if (is_reserved(n.text)) fail(n.loc, "'" + n.text + "' is a reserved word and cannot be a name");
    auto it = scope_.find(n.text);
    if (it != scope_.end())
      fail(n.loc, "duplicate name '" + n.text + "' (first declared at " + at(it->second.loc) + ")");
    b.loc = n.loc;
    scope_.emplace(n.text, b);
  }

  void statement(const ast::Statement& s) {
    switch (s.kind) {
      case ast::Statement::Kind::ModelName:
        if (model_name_seen_) fail(s.model_name.loc, "the model name is given twice");
        model_name_seen_ = true;
        model_.name = s.model_name.text;
        break;
      case ast::Statement::Kind::Declaration: declaration(s.declaration); break;
      case ast::Statement::Kind::Definition: definition(s.definition); break;
      case ast::Statement::Kind::Equation: equation(s.equation); break;
      case ast::Statement::Kind::Output: output(s.output); break;
    }
  }

  void declaration(const ast::Declaration& d) {
    for (const ast::Name& n : d.names) {
      Binding b;
      std::vector<Symbol>* list = nullptr;
      InputKind input = InputKind::State;
      switch (d.kind) {
        case ast::DeclKind::State: b.kind = Kind::State; list = &model_.states; input = InputKind::State; break;
        case ast::DeclKind::Algebraic: b.kind = Kind::Algebraic; list = &model_.algebraics; input = InputKind::Algebraic; break;
        case ast::DeclKind::Control: b.kind = Kind::Control; list = &model_.controls; input = InputKind::Control; break;
        default: b.kind = Kind::Parameter; list = &model_.parameters; input = InputKind::Parameter; break;
      }
      if (list->size() >= kMaxSymbols)
        fail(n.loc, "too many symbols of one kind (limit " + std::to_string(kMaxSymbols) + ")");
      b.index = static_cast<int>(list->size());
      b.node = model_.graph.input(input, b.index);
      declare(n, b);
      list->push_back(Symbol{n.text, n.loc});
    }
  }

  void definition(const ast::Definition& d) {
    defining_ = &d.name;
    const NodeId value = build(*d.value);
    defining_ = nullptr;
    Binding b;
    b.kind = d.is_const ? Kind::Const : Kind::Let;
    b.node = value;
    if (d.is_const && !model_.graph.is_constant(value))
      fail(start_of(*d.value), "the value of const '" + d.name.text +
                             "' is not a constant expression (use 'let' for expressions of states, controls or parameters)");
    declare(d.name, b);
  }

  void equation(const ast::Equation& eq) {
    const ast::Expr& lhs = *eq.lhs;
    Equation e;
    e.loc = eq.loc;
    if (lhs.kind == ast::Expr::Kind::Call && lhs.name == "der" && !contains_der(*eq.rhs)) {
      e.explicit_state = der_state(lhs);
      auto first = explicit_loc_.find(e.explicit_state);
      if (first != explicit_loc_.end())
        fail(eq.loc, "der(" + model_.states[static_cast<std::size_t>(e.explicit_state)].name +
                         ") is already determined by the equation at " + at(first->second));
      explicit_loc_.emplace(e.explicit_state, eq.loc);
      e.value = build(*eq.rhs);
    } else {
      e.differential = contains_der(lhs) || contains_der(*eq.rhs);
      allow_der_ = true;
      const NodeId l = build(lhs);
      const NodeId r = build(*eq.rhs);
      allow_der_ = false;
      e.value = model_.graph.sub(r, l);
    }
    model_.equations.push_back(e);
  }

  // der() is allowed: outputs may read the state derivatives (thesis eq.
  // 5.1), though they do not determine them.
  void output(const ast::Output& o) {
    OutputGroup group{o.name.text, o.loc, {}};
    allow_der_ = true;
    in_output_ = true;
    for (const auto& v : o.values) group.values.push_back(build(*v));
    allow_der_ = false;
    in_output_ = false;
    Binding b;
    b.kind = Kind::Output;
    declare(o.name, b);
    model_.outputs.push_back(group);
  }

  // The state index in der(NAME); reports every misuse of der().
  int der_state(const ast::Expr& call) {
    if (call.args.size() != 1)
      fail(call.loc, "der() takes exactly one argument, got " + std::to_string(call.args.size()));
    const ast::Expr& arg = *call.args[0];
    if (arg.kind == ast::Expr::Kind::Call && arg.name == "der")
      fail(arg.loc, "der(der(...)) is not allowed: introduce a state for the first derivative");
    if (arg.kind != ast::Expr::Kind::Name) fail(start_of(arg), "der() takes a state name, not an expression");
    const Binding& b = lookup(arg.name, arg.loc);
    if (b.kind == Kind::Algebraic)
      fail(arg.loc, "der() of the algebraic state '" + arg.name +
                        "': algebraic states have no derivative (declare it as a state if it needs one)");
    if (b.kind != Kind::State) fail(arg.loc, "der() of '" + arg.name + "', which is not a state");
    if (!in_output_) in_der_.insert(b.index);
    return b.index;
  }

  const Binding& lookup(const std::string& name, SourceLoc loc) {
    auto it = scope_.find(name);
    if (it != scope_.end()) {
      if (it->second.kind == Kind::Output)
        fail(loc, "'" + name + "' is an output group (declared at " + at(it->second.loc) + "), not a value");
      return it->second;
    }
    if (defining_ && defining_->text == name) fail(loc, "'" + name + "' is used in its own definition");
    auto later = later_.find(name);
    if (later != later_.end())
      fail(loc, "'" + name + "' is used before its declaration at " + at(later->second));
    if (find_function(name) || name == "der")
      fail(loc, "'" + name + "' is a function: call it with arguments in parentheses");
    fail(loc, "unknown name '" + name + "'");
  }

  NodeId checked(NodeId n, SourceLoc loc) {
    if (model_.graph.is_constant(n) && !std::isfinite(static_cast<double>(model_.graph.node(n).value)))
      fail(loc, "expression evaluates to a non-finite constant");
    return n;
  }

  NodeId build(const ast::Expr& e) {
    graph::Graph& g = model_.graph;
    switch (e.kind) {
      case ast::Expr::Kind::Number: return g.constant(e.number);
      case ast::Expr::Kind::Name:
        if (e.name == "t") return g.input(InputKind::Time, 0);
        return lookup(e.name, e.loc).node;
      case ast::Expr::Kind::Negate: return g.neg(build(*e.args[0]));
      case ast::Expr::Kind::Binary: {
        const NodeId a = build(*e.args[0]);
        const NodeId b = build(*e.args[1]);
        switch (e.op) {
          case '+': return checked(g.add(a, b), e.loc);
          case '-': return checked(g.sub(a, b), e.loc);
          case '*': return checked(g.mul(a, b), e.loc);
          case '/':
            if (g.is_zero(b)) fail(e.loc, "division by zero: the divisor is the constant 0");
            return checked(g.div(a, b), e.loc);
          default: return checked(g.binary(Op::Pow, a, b), e.loc);
        }
      }
      case ast::Expr::Kind::Call: return call(e);
    }
    return -1;
  }

  NodeId call(const ast::Expr& e) {
    if (e.name == "der") {
      const int state = der_state(e);
      if (!allow_der_)
        fail(e.loc, "der(" + model_.states[static_cast<std::size_t>(state)].name +
                        ") may only appear in equations and output groups, not in let or const definitions");
      return model_.graph.input(InputKind::StateDerivative, state);
    }
    const Function* f = find_function(e.name);
    if (!f) {
      if (scope_.count(e.name)) fail(e.loc, "'" + e.name + "' is not a function");
      fail(e.loc, "unknown function '" + e.name + "'");
    }
    if (static_cast<int>(e.args.size()) != f->arity)
      fail(e.loc, std::string(f->name) + "() takes " + std::to_string(f->arity) + " argument" +
                      (f->arity == 1 ? "" : "s") + ", got " + std::to_string(e.args.size()));
    std::vector<NodeId> args;
    for (const auto& a : e.args) args.push_back(build(*a));
    const NodeId n = f->arity == 1 ? model_.graph.unary(f->op, args[0])
                                   : model_.graph.binary(f->op, args[0], args[1]);
    return checked(n, e.loc);
  }

  static constexpr std::size_t kMaxSymbols = 4096;

  const ast::File& file_;
  Model model_;
  std::map<std::string, Binding> scope_;
  std::multimap<std::string, SourceLoc> later_;
  std::map<int, SourceLoc> explicit_loc_;
  std::set<int> in_der_;  // states whose der() some equation contains
  const ast::Name* defining_ = nullptr;
  bool allow_der_ = false;
  bool in_output_ = false;
  bool model_name_seen_ = false;
};

}  // namespace

Model check(const ast::File& file) { return Checker(file).run(); }

bool Model::is_ode() const {
  for (const Equation& e : equations)
    if (e.explicit_state < 0) return false;
  return algebraics.empty();
}

const OutputGroup* Model::output(const std::string& group) const {
  for (const OutputGroup& g : outputs)
    if (g.name == group) return &g;
  return nullptr;
}

SourceLoc Model::first_implicit_loc() const {
  if (!algebraics.empty()) return algebraics.front().loc;
  for (const Equation& e : equations)
    if (e.explicit_state < 0) return e.loc;
  return SourceLoc{1, 1};
}

Model load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, SourceLoc{1, 1}, "cannot read the model file");
  std::ostringstream text;
  text << in.rdbuf();
  return check(parse(path, text.str()));
}

}  // namespace irkgen::model
