// Syntax tree of a .irk model: what the parser produces, before any name is
// resolved. The checker turns it into graph nodes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "model/diagnostics.h"

namespace irkgen::model::ast {

struct Name {
  std::string text;
  SourceLoc loc;
};

struct Iterator;

struct Expr {
  enum class Kind { Number, Name, Index, Call, Negate, Binary, Reduction, Comprehension };
  Kind kind = Kind::Number;
  SourceLoc loc;
  long double number = 0;  // Number
  std::string name;        // Name, Index (the array), Call (function name; "der" included), Reduction ("sum")
  char op = 0;             // Binary: + - * / ^
  int height = 1;          // longest path to a leaf, bounded by the parser
  // Call arguments, Negate/Binary operands, Index subscripts, the term of a
  // Reduction or Comprehension.
  std::vector<std::unique_ptr<Expr>> args;
  // Reduction: sum(term for i in a:b); Comprehension: {term for i in a:b, j in c:d}.
  std::vector<Iterator> iterators;
};
using ExprPtr = std::unique_ptr<Expr>;

// `i in first:last`, both constant integer expressions.
struct Iterator {
  Name var;
  ExprPtr first, last;
};

enum class DeclKind { State, Algebraic, Control, Parameter };

// NAME or NAME[d1, d2, ...] with constant sizes.
struct Declared {
  Name name;
  std::vector<ExprPtr> dims;
};

struct Declaration {
  DeclKind kind;
  SourceLoc loc;
  std::vector<Declared> names;
};

// const NAME = expr, let NAME = expr, let NAME[i, ...] = expr (one element)
struct Definition {
  bool is_const = false;
  SourceLoc loc;
  Name name;
  std::vector<ExprPtr> subscripts;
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
  std::vector<ExprPtr> values;  // expressions, whole arrays, comprehensions
};

struct Statement;

// for i in a:b ... end: the body once per value of i, unrolled.
struct Loop {
  SourceLoc loc;
  Iterator range;
  std::vector<Statement> body;
};

// The statements in file order, so declare-before-use can be checked.
struct Statement {
  enum class Kind { ModelName, Declaration, Definition, Equation, Output, Loop };
  Kind kind;
  Name model_name;
  Declaration declaration;
  Definition definition;
  Equation equation;
  Output output;
  Loop loop;
};

struct File {
  std::string path;
  std::vector<Statement> statements;
};

}  // namespace irkgen::model::ast
