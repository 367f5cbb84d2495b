// Syntax tree of a .irk model: what the parser produces, before any name is
// resolved. The checker turns it into graph nodes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "model/diagnostics.h"

namespace irkgen::model::ast {

struct Expr {
  enum class Kind { Number, Name, Call, Negate, Binary };
  Kind kind = Kind::Number;
  SourceLoc loc;
  long double number = 0;  // Number
  std::string name;        // Name, Call (function name; "der" included)
  char op = 0;             // Binary: + - * / ^
  int height = 1;          // longest path to a leaf, bounded by the parser
  std::vector<std::unique_ptr<Expr>> args;  // Call arguments, Negate/Binary operands
};
using ExprPtr = std::unique_ptr<Expr>;

struct Name {
  std::string text;
  SourceLoc loc;
};

enum class DeclKind { State, Algebraic, Control, Parameter };

struct Declaration {
  DeclKind kind;
  SourceLoc loc;
  std::vector<Name> names;
};

// const NAME = expr, let NAME = expr
struct Definition {
  bool is_const = false;
  SourceLoc loc;
  Name name;
  ExprPtr value;
};

// lhs = rhs
struct Equation {
  SourceLoc loc;
  ExprPtr lhs;
  ExprPtr rhs;
};

struct Output {
  SourceLoc loc;
  Name name;
  std::vector<ExprPtr> values;
};

// The statements in file order, so declare-before-use can be checked.
struct Statement {
  enum class Kind { ModelName, Declaration, Definition, Equation, Output };
  Kind kind;
  Name model_name;
  Declaration declaration;
  Definition definition;
  Equation equation;
  Output output;
};

struct File {
  std::string path;
  std::vector<Statement> statements;
};

}  // namespace irkgen::model::ast
