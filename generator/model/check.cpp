// Name resolution, the language's rules, and lowering of the syntax tree to
// graph nodes (constants folded, `let` names inlined as shared subgraphs).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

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
  static const char* const words[] = {"model", "state", "algebraic", "control", "parameter", "const", "let",
                                      "der",   "output", "t",        "for",     "in",        "end",   "sum"};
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

// "p[1,2]": the name of an array element.
std::string element_name(const std::string& array, const std::vector<long>& subscripts) {
  std::string out = array + "[";
  for (std::size_t k = 0; k < subscripts.size(); ++k) out += (k ? "," : "") + std::to_string(subscripts[k]);
  return out + "]";
}

std::string shape_text(const std::vector<long>& shape) {
  std::string out = "[";
  for (std::size_t k = 0; k < shape.size(); ++k) out += (k ? ", " : "") + std::to_string(shape[k]);
  return out + "]";
}

class Checker {
 public:
  Checker(const ast::File& file, const ConstOverrides& overrides) : file_(file), overrides_(overrides) {}

  Model run() {
    model_.path = file_.path;
    model_.name = default_model_name(file_.path);
    collect_declared_names(file_.statements);
    for (const ast::Statement& s : file_.statements) statement(s);
    for (const auto& [name, value] : overrides_)
      if (!overridden_.count(name))
        throw std::invalid_argument("--const " + name + ": the model has no top-level const '" + name + "'");
    if (model_.states.empty()) fail(SourceLoc{1, 1}, "the model declares no state");
    check_equation_counts();
    match_unknowns(model_);
    return std::move(model_);
  }

 private:
  enum class Kind { State, Algebraic, Control, Parameter, Const, Let, Output, LoopVariable };
  struct Binding {
    Kind kind;
    int index = 0;     // State/Control/Parameter: of the (first) element
    NodeId node = -1;  // scalars
    SourceLoc loc;
    // Arrays: the shape and the elements row-major (declared arrays), or the
    // elements defined so far by subscript (let arrays, which have no shape).
    std::vector<long> shape;
    std::vector<NodeId> elements;
    bool let_array = false;
    std::size_t rank = 0;  // let arrays: subscripts per element
    std::map<std::vector<long>, NodeId> defined;
    bool is_array() const { return !shape.empty() || let_array; }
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
  void collect_declared_names(const std::vector<ast::Statement>& statements) {
    for (const ast::Statement& s : statements) {
      if (s.kind == ast::Statement::Kind::Declaration)
        for (const ast::Declared& d : s.declaration.names) later_.emplace(d.name.text, d.name.loc);
      if (s.kind == ast::Statement::Kind::Definition)
        later_.emplace(s.definition.name.text, s.definition.name.loc);
      if (s.kind == ast::Statement::Kind::Loop) collect_declared_names(s.loop.body);
    }
  }

  // Names declared inside a loop body live for one iteration (let arrays,
  // whose elements are defined across iterations, outlive it).
  Binding& declare(const ast::Name& n, Binding b) {
    if (is_reserved(n.text)) fail(n.loc, "'" + n.text + "' is a reserved word and cannot be a name");
    auto it = scope_.find(n.text);
    if (it != scope_.end())
      fail(n.loc, "duplicate name '" + n.text + "' (first declared at " + at(it->second.loc) + ")");
    b.loc = n.loc;
    if (!iteration_names_.empty() && !b.let_array) iteration_names_.back().push_back(n.text);
    return scope_.emplace(n.text, b).first->second;
  }

  // Unrolling is bounded, so that no model takes long to check: every
  // iteration of a loop, reduction or comprehension counts, and so does every
  // expression node evaluated inside one.
  void count_unrolled(SourceLoc loc) {
    if (++unrolled_ > kMaxUnrolled)
      fail(loc, "the loops unroll to more than " + std::to_string(kMaxUnrolled) + " iterations and operations");
  }

  // A constant integer expression (sizes, subscripts, ranges) and its value.
  long constant_integer(const ast::Expr& e, const std::string& what) {
    const NodeId n = build(e);
    const graph::Graph& g = model_.graph;
    if (!g.is_constant(n))
      fail(start_of(e), what + " must be a constant integer expression (numbers, consts, loop variables)");
    const long double v = g.node(n).value;
    if (!(std::fabs(v) <= 1e9L) || v != std::floor(v))
      fail(start_of(e), what + " must be an integer, not " + constant_text(v));
    return static_cast<long>(v);
  }

  static std::string constant_text(long double v) {
    std::ostringstream out;
    out.precision(17);
    out << static_cast<double>(v);
    return out.str();
  }

  // Runs `body` once per value of the iterator, with its variable bound to
  // that value and every name the body declares removed after each value.
  template <class Body>
  void iterate(const ast::Iterator& it, Body&& body) {
    const long first = constant_integer(*it.first, "the first value of a range");
    const long last = constant_integer(*it.last, "the last value of a range");
    const std::string& var = it.var.text;
    if (is_reserved(var)) fail(it.var.loc, "'" + var + "' is a reserved word and cannot be a loop variable");
    auto outer = scope_.find(var);
    if (outer != scope_.end())
      fail(it.var.loc, "the loop variable '" + var + "' shadows the name declared at " + at(outer->second.loc));
    for (long v = first; v <= last; ++v) {
      count_unrolled(it.var.loc);
      Binding b;
      b.kind = Kind::LoopVariable;
      b.node = model_.graph.constant(static_cast<long double>(v));
      b.loc = it.var.loc;
      scope_.emplace(var, b);
      iteration_names_.emplace_back();
      ++unrolling_;
      body();
      --unrolling_;
      for (const std::string& name : iteration_names_.back()) scope_.erase(name);
      iteration_names_.pop_back();
      scope_.erase(var);
    }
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
      case ast::Statement::Kind::Loop: loop(s.loop); break;
    }
  }

  // for i in a:b ... end: equations and lets (and loops), unrolled.
  void loop(const ast::Loop& l) {
    for (const ast::Statement& s : l.body) {
      SourceLoc loc{};
      const char* what = nullptr;
      if (s.kind == ast::Statement::Kind::ModelName) loc = s.model_name.loc, what = "the model name";
      if (s.kind == ast::Statement::Kind::Declaration) loc = s.declaration.loc, what = "declarations";
      if (s.kind == ast::Statement::Kind::Definition && s.definition.is_const) loc = s.definition.loc, what = "const";
      if (s.kind == ast::Statement::Kind::Output)
        loc = s.output.loc, what = "output groups (use {value for i in first:last} in the group)";
      if (what) fail(loc, std::string(what) + " cannot be inside a 'for'; a loop holds equations, lets and loops");
    }
    iterate(l.range, [&] {
      for (const ast::Statement& s : l.body) statement(s);
    });
  }

  void declaration(const ast::Declaration& d) {
    for (const ast::Declared& declared : d.names) {
      const ast::Name& n = declared.name;
      Binding b;
      std::vector<Symbol>* list = nullptr;
      InputKind input = InputKind::State;
      switch (d.kind) {
        case ast::DeclKind::State: b.kind = Kind::State; list = &model_.states; input = InputKind::State; break;
        case ast::DeclKind::Algebraic: b.kind = Kind::Algebraic; list = &model_.algebraics; input = InputKind::Algebraic; break;
        case ast::DeclKind::Control: b.kind = Kind::Control; list = &model_.controls; input = InputKind::Control; break;
        default: b.kind = Kind::Parameter; list = &model_.parameters; input = InputKind::Parameter; break;
      }
      long count = 1;
      for (const auto& dim : declared.dims) {
        const long size = constant_integer(*dim, "the size of '" + n.text + "'");
        if (size < 1) fail(start_of(*dim), "the size of '" + n.text + "' must be at least 1, not " + std::to_string(size));
        b.shape.push_back(size);
        count = std::min(count * size, static_cast<long>(kMaxSymbols) + 1);  // no overflow
      }
      if (list->size() + static_cast<std::size_t>(count) > kMaxSymbols)
        fail(n.loc, "too many symbols of one kind (limit " + std::to_string(kMaxSymbols) + ")");
      b.index = static_cast<int>(list->size());
      std::vector<long> subscript(b.shape.size(), 1);
      for (long e = 0; e < count; ++e) {
        const int index = static_cast<int>(list->size());
        b.elements.push_back(model_.graph.input(input, index));
        list->push_back(Symbol{b.shape.empty() ? n.text : element_name(n.text, subscript), n.loc});
        for (std::size_t k = subscript.size(); k-- > 0;) {  // row-major: the last subscript runs fastest
          if (++subscript[k] <= b.shape[k]) break;
          subscript[k] = 1;
        }
      }
      b.node = b.elements.front();
      if (b.shape.empty()) b.elements.clear();
      declare(n, b);
    }
  }

  void definition(const ast::Definition& d) {
    if (!d.subscripts.empty()) return let_element(d);
    defining_ = &d.name;
    NodeId value = build(*d.value);
    defining_ = nullptr;
    Binding b;
    b.kind = d.is_const ? Kind::Const : Kind::Let;
    if (d.is_const && !model_.graph.is_constant(value))
      fail(start_of(*d.value), "the value of const '" + d.name.text +
                             "' is not a constant expression (use 'let' for expressions of states, controls or parameters)");
    auto override_value = overrides_.find(d.name.text);
    if (d.is_const && override_value != overrides_.end()) {  // --const NAME=VALUE
      value = model_.graph.constant(override_value->second);
      overridden_.insert(d.name.text);
    }
    b.node = value;
    declare(d.name, b);
  }

  // The values of a let array element's subscripts, checked against the
  // array's number of subscripts (set by its first definition).
  std::vector<long> let_subscripts(const Binding& array, const std::string& name,
                                   const std::vector<ast::ExprPtr>& subscripts, SourceLoc loc) {
    std::vector<long> values;
    for (const auto& e : subscripts) values.push_back(constant_integer(*e, "a subscript of '" + name + "'"));
    if (values.size() != array.rank)
      fail(loc, "'" + name + "' has " + std::to_string(array.rank) + " subscript" + (array.rank == 1 ? "" : "s") +
                    " (first defined at " + at(array.loc) + "), given " + std::to_string(values.size()));
    return values;
  }

  // let NAME[i, ...] = value: one element of a let array.
  void let_element(const ast::Definition& d) {
    auto it = scope_.find(d.name.text);
    if (it == scope_.end()) {
      Binding array;
      array.kind = Kind::Let;
      array.let_array = true;
      array.rank = d.subscripts.size();
      declare(d.name, array);
      it = scope_.find(d.name.text);
    } else if (!it->second.let_array) {
      fail(d.name.loc, "duplicate name '" + d.name.text + "' (first declared at " + at(it->second.loc) + ")");
    }
    Binding& array = it->second;
    const std::vector<long> subscript = let_subscripts(array, d.name.text, d.subscripts, d.name.loc);
    if (array.defined.count(subscript))
      fail(d.name.loc, element_name(d.name.text, subscript) + " is already defined");
    defining_ = &d.name;
    const NodeId value = build(*d.value);
    defining_ = nullptr;
    array.defined.emplace(subscript, value);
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
    for (const auto& v : o.values) output_values(*v, group.values);
    allow_der_ = false;
    in_output_ = false;
    Binding b;
    b.kind = Kind::Output;
    declare(o.name, b);
    model_.outputs.push_back(group);
  }

  // A group's value: an expression, every element of an array (row-major),
  // or {term for i in a:b, j in c:d} (the first iterator outermost).
  void output_values(const ast::Expr& e, std::vector<NodeId>& values) {
    if (e.kind == ast::Expr::Kind::Name && e.name != "t") {
      const Binding& b = lookup(e.name, e.loc);
      if (b.is_array()) {
        if (b.let_array)
          for (const auto& [subscript, node] : b.defined) values.push_back(node);
        else
          values.insert(values.end(), b.elements.begin(), b.elements.end());
        return;
      }
    }
    if (e.kind != ast::Expr::Kind::Comprehension) {
      values.push_back(build(e));
      return;
    }
    comprehension(e, 0, values);
  }

  void comprehension(const ast::Expr& e, std::size_t level, std::vector<NodeId>& values) {
    if (level == e.iterators.size()) {
      values.push_back(build(*e.args[0]));
      return;
    }
    iterate(e.iterators[level], [&] { comprehension(e, level + 1, values); });
  }

  // The state index in der(NAME); reports every misuse of der().
  int der_state(const ast::Expr& call) {
    if (call.args.size() != 1)
      fail(call.loc, "der() takes exactly one argument, got " + std::to_string(call.args.size()));
    const ast::Expr& arg = *call.args[0];
    if (arg.kind == ast::Expr::Kind::Call && arg.name == "der")
      fail(arg.loc, "der(der(...)) is not allowed: introduce a state for the first derivative");
    if (arg.kind != ast::Expr::Kind::Name && arg.kind != ast::Expr::Kind::Index)
      fail(start_of(arg), "der() takes a state name, not an expression");
    const Binding& b = lookup(arg.name, arg.loc);
    if (b.kind == Kind::Algebraic)
      fail(arg.loc, "der() of the algebraic state '" + arg.name +
                        "': algebraic states have no derivative (declare it as a state if it needs one)");
    if (b.kind != Kind::State) fail(arg.loc, "der() of '" + arg.name + "', which is not a state");
    const int state = b.index + (arg.kind == ast::Expr::Kind::Index ? element_offset(b, arg) : scalar_use(b, arg));
    if (!in_output_) in_der_.insert(state);
    return state;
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
    if (unrolling_ > 0) count_unrolled(e.loc);
    switch (e.kind) {
      case ast::Expr::Kind::Number: return g.constant(e.number);
      case ast::Expr::Kind::Name: {
        if (e.name == "t") return g.input(InputKind::Time, 0);
        const Binding& b = lookup(e.name, e.loc);
        scalar_use(b, e);
        return b.node;
      }
      case ast::Expr::Kind::Index: return element(e);
      case ast::Expr::Kind::Reduction: return reduction(e);
      case ast::Expr::Kind::Comprehension:
        fail(e.loc, "{value for i in first:last} is a list of values: it may only stand in an output group");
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

  // 0, after refusing an array used without subscripts.
  int scalar_use(const Binding& b, const ast::Expr& e) const {
    if (!b.is_array()) return 0;
    const std::size_t rank = b.let_array ? b.rank : b.shape.size();
    std::vector<long> first(rank, 1);
    fail(e.loc, "'" + e.name + "' is an array" + (b.let_array ? "" : " of shape " + shape_text(b.shape)) +
                    ": give its subscripts, as in " + element_name(e.name, first));
  }

  // The row-major offset of NAME[s1, ...] in a declared array.
  int element_offset(const Binding& b, const ast::Expr& e) {
    if (!b.is_array()) fail(e.loc, "'" + e.name + "' is not an array and takes no subscripts");
    if (b.let_array) fail(e.loc, "der() takes a state, and '" + e.name + "' is a let array");
    if (e.args.size() != b.shape.size())
      fail(e.loc, "'" + e.name + "' has " + std::to_string(b.shape.size()) + " dimension" +
                      (b.shape.size() == 1 ? "" : "s") + " " + shape_text(b.shape) + ", given " +
                      std::to_string(e.args.size()) + " subscript" + (e.args.size() == 1 ? "" : "s"));
    long offset = 0;
    for (std::size_t k = 0; k < e.args.size(); ++k) {
      const long v = constant_integer(*e.args[k], "a subscript of '" + e.name + "'");
      if (v < 1 || v > b.shape[k])
        fail(start_of(*e.args[k]), "subscript " + std::to_string(v) + " is out of range 1.." +
                                       std::to_string(b.shape[k]) + " (dimension " + std::to_string(k + 1) +
                                       " of '" + e.name + "')");
      offset = offset * b.shape[k] + (v - 1);
    }
    return static_cast<int>(offset);
  }

  NodeId element(const ast::Expr& e) {
    const Binding& b = lookup(e.name, e.loc);
    if (!b.let_array) return b.elements[static_cast<std::size_t>(element_offset(b, e))];
    const std::vector<long> subscript = let_subscripts(b, e.name, e.args, e.loc);
    auto it = b.defined.find(subscript);
    if (it == b.defined.end())
      fail(e.loc, element_name(e.name, subscript) + " is not defined (yet): a let element must be defined before it is used");
    return it->second;
  }

  // sum(term for i in a:b), added in order of i; 0 for an empty range.
  NodeId reduction(const ast::Expr& e) {
    if (e.args.size() != 1) fail(e.loc, "sum() takes one term: sum(term for i in first:last)");
    graph::Graph& g = model_.graph;
    NodeId total = -1;
    iterate(e.iterators[0], [&] {
      const NodeId term = build(*e.args[0]);
      total = total < 0 ? term : checked(g.add(total, term), e.loc);
    });
    return total < 0 ? g.constant(0) : total;
  }

  NodeId call(const ast::Expr& e) {
    if (e.name == "sum") fail(e.loc, "sum() takes a term and a range: sum(term for i in first:last)");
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
  static constexpr long kMaxUnrolled = 200000;

  const ast::File& file_;
  const ConstOverrides& overrides_;
  std::set<std::string> overridden_;
  std::vector<std::vector<std::string>> iteration_names_;  // per enclosing loop iteration
  long unrolled_ = 0;
  int unrolling_ = 0;  // enclosing iterations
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

Model check(const ast::File& file, const ConstOverrides& overrides) { return Checker(file, overrides).run(); }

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

Model load(const std::string& path, const ConstOverrides& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, SourceLoc{1, 1}, "cannot read the model file");
  std::ostringstream text;
  text << in.rdbuf();
  return check(parse(path, text.str()), overrides);
}

}  // namespace irkgen::model
