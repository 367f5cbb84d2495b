#include "model/parser.h"

#include <algorithm>
#include <utility>

#include "model/lexer.h"

namespace irkgen::model {
namespace {

// Deep enough for any hand-written model, shallow enough for the host stack:
// parentheses/unary operators may nest kMaxNesting deep, and no expression
// tree may be taller than kMaxHeight (a sum of that many terms; use `let`).
constexpr int kMaxNesting = 256;
constexpr int kMaxHeight = 2000;

class Parser {
 public:
  Parser(std::string path, std::vector<Token> tokens)
      : path_(std::move(path)), tokens_(std::move(tokens)) {}

  ast::File run() {
    ast::File file;
    file.path = path_;
    file.statements = statements(nullptr);
    return file;
  }

 private:
  const Token& peek() const { return tokens_[pos_]; }
  const Token& next() { return tokens_[pos_ < tokens_.size() - 1 ? pos_++ : pos_]; }
  bool accept(Tok kind) {
    if (peek().kind != kind) return false;
    next();
    return true;
  }

  [[noreturn]] void fail(const Token& at, const std::string& message) const {
    throw ModelError(path_, at.loc, message);
  }

  const Token& expect(Tok kind, const char* what) {
    if (peek().kind != kind)
      fail(peek(), std::string("expected ") + what + ", found " + found(peek()));
    return next();
  }

  static std::string found(const Token& t) {
    if (t.kind == Tok::Ident) return "'" + t.text + "'";
    if (t.kind == Tok::Number) return "number " + t.text;
    return describe(t.kind);
  }

  void expect_line_end() {
    if (peek().kind != Tok::Newline && peek().kind != Tok::End)
      fail(peek(), "expected end of line, found " + found(peek()));
  }

  ast::Name name(const char* what) {
    const Token& t = expect(Tok::Ident, what);
    return ast::Name{t.text, t.loc};
  }

  static bool is_word(const Token& t, const char* word) { return t.kind == Tok::Ident && t.text == word; }

  // Statements up to the end of the file, or with `loop` up to its `end`.
  std::vector<ast::Statement> statements(const Token* loop) {
    std::vector<ast::Statement> out;
    while (true) {
      if (peek().kind == Tok::Newline) {
        next();
        continue;
      }
      if (peek().kind == Tok::End) {
        if (loop) fail(*loop, "this 'for' has no 'end'");
        return out;
      }
      if (is_word(peek(), "end")) {
        if (!loop) fail(peek(), "'end' without a 'for'");
        next();
        expect_line_end();
        return out;
      }
      out.push_back(statement());
      expect_line_end();
    }
  }

  // NAME in first:last
  ast::Iterator iterator() {
    ast::Iterator it;
    it.var = name("a loop variable");
    if (!is_word(peek(), "in")) fail(peek(), "expected 'in' after the loop variable, found " + found(peek()));
    next();
    it.first = expression();
    expect(Tok::Colon, "':' in the range first:last");
    it.last = expression();
    return it;
  }

  // [e1, e2, ...] after a name, or nothing.
  std::vector<ast::ExprPtr> subscripts() {
    std::vector<ast::ExprPtr> out;
    if (!accept(Tok::LBracket)) return out;
    out.push_back(expression());
    while (accept(Tok::Comma)) out.push_back(expression());
    expect(Tok::RBracket, "']' to close the subscripts");
    return out;
  }

  ast::Statement statement() {
    ast::Statement s;
    const Token& head = peek();
    if (head.kind == Tok::Ident) {
      const std::string& w = head.text;
      if (w == "for") {
        DepthGuard guard(*this, head);
        const Token& keyword = next();
        s.kind = ast::Statement::Kind::Loop;
        s.loop.loc = keyword.loc;
        s.loop.range = iterator();
        expect_line_end();
        s.loop.body = statements(&keyword);
        return s;
      }
      if (w == "model") {
        next();
        s.kind = ast::Statement::Kind::ModelName;
        s.model_name = name("a model name after 'model'");
        return s;
      }
      if (w == "state" || w == "algebraic" || w == "control" || w == "parameter") {
        next();
        s.kind = ast::Statement::Kind::Declaration;
        s.declaration.loc = head.loc;
        s.declaration.kind = w == "state"       ? ast::DeclKind::State
                             : w == "algebraic" ? ast::DeclKind::Algebraic
                             : w == "control"   ? ast::DeclKind::Control
                                                : ast::DeclKind::Parameter;
        s.declaration.names.push_back(declared(("a name after '" + w + "'").c_str()));
        while (peek().kind != Tok::Newline && peek().kind != Tok::End) {
          accept(Tok::Comma);
          s.declaration.names.push_back(declared("a name"));
        }
        return s;
      }
      if (w == "const" || w == "let") {
        next();
        s.kind = ast::Statement::Kind::Definition;
        s.definition.is_const = w == "const";
        s.definition.loc = head.loc;
        s.definition.name = name(("a name after '" + w + "'").c_str());
        if (!s.definition.is_const) s.definition.subscripts = subscripts();
        expect(Tok::Equals, "'='");
        s.definition.value = expression();
        return s;
      }
      if (w == "output") {
        next();
        s.kind = ast::Statement::Kind::Output;
        s.output.loc = head.loc;
        s.output.name = name("an output group name after 'output'");
        expect(Tok::Equals, "'='");
        s.output.values.push_back(output_value());
        while (accept(Tok::Comma)) s.output.values.push_back(output_value());
        return s;
      }
    }
    s.kind = ast::Statement::Kind::Equation;
    s.equation.loc = head.loc;
    s.equation.lhs = expression();
    expect(Tok::Equals, "'=' in an equation");
    s.equation.rhs = expression();
    return s;
  }

  ast::Declared declared(const char* what) {
    ast::Declared d;
    d.name = name(what);
    d.dims = subscripts();
    return d;
  }

  // expr, or {term for i in a:b, j in c:d}
  ast::ExprPtr output_value() {
    if (peek().kind != Tok::LBrace) return expression();
    DepthGuard guard(*this, peek());
    const Token& brace = next();
    auto e = make(ast::Expr::Kind::Comprehension, brace.loc);
    e->args.push_back(expression());
    if (!is_word(peek(), "for")) fail(peek(), "expected 'for' in {value for i in first:last}, found " + found(peek()));
    next();
    e->iterators.push_back(iterator());
    while (accept(Tok::Comma)) e->iterators.push_back(iterator());
    expect(Tok::RBrace, "'}'");
    set_height(*e);
    return e;
  }

  static void set_height(ast::Expr& e) {
    for (const auto& arg : e.args) e.height = std::max(e.height, 1 + arg->height);
  }

  ast::ExprPtr make(ast::Expr::Kind kind, SourceLoc loc) {
    auto e = std::make_unique<ast::Expr>();
    e->kind = kind;
    e->loc = loc;
    return e;
  }

  struct DepthGuard {
    Parser& p;
    explicit DepthGuard(Parser& parser, const Token& at) : p(parser) {
      if (++p.depth_ > kMaxNesting) p.fail(at, "expression nested too deeply (limit 256)");
    }
    ~DepthGuard() { --p.depth_; }
  };

  // additive := term (('+'|'-') term)*
  ast::ExprPtr expression() {
    ast::ExprPtr lhs = term();
    while (peek().kind == Tok::Plus || peek().kind == Tok::Minus) {
      const Token& op = next();
      lhs = binary(op, std::move(lhs), term());
    }
    return lhs;
  }

  // term := unary (('*'|'/') unary)*
  ast::ExprPtr term() {
    ast::ExprPtr lhs = unary();
    while (peek().kind == Tok::Star || peek().kind == Tok::Slash) {
      const Token& op = next();
      lhs = binary(op, std::move(lhs), unary());
    }
    return lhs;
  }

  // unary := ('-'|'+') unary | power      (so -x^2 = -(x^2))
  ast::ExprPtr unary() {
    if (peek().kind == Tok::Minus) {
      DepthGuard guard(*this, peek());
      const Token& op = next();
      auto e = make(ast::Expr::Kind::Negate, op.loc);
      e->args.push_back(unary());
      e->height = 1 + e->args[0]->height;
      return e;
    }
    if (peek().kind == Tok::Plus) {
      DepthGuard guard(*this, peek());
      next();
      return unary();
    }
    return power();
  }

  // power := primary ('^' unary)?         (right-associative)
  ast::ExprPtr power() {
    ast::ExprPtr base = primary();
    if (peek().kind == Tok::Caret) {
      const Token& op = next();
      return binary(op, std::move(base), unary());
    }
    return base;
  }

  ast::ExprPtr primary() {
    const Token& t = peek();
    if (t.kind == Tok::Number) {
      next();
      auto e = make(ast::Expr::Kind::Number, t.loc);
      e->number = t.number;
      return e;
    }
    if (t.kind == Tok::Ident) {
      next();
      if (peek().kind == Tok::LBracket) {
        DepthGuard guard(*this, t);
        auto e = make(ast::Expr::Kind::Index, t.loc);
        e->name = t.text;
        e->args = subscripts();
        set_height(*e);
        return e;
      }
      if (peek().kind != Tok::LParen) {
        auto e = make(ast::Expr::Kind::Name, t.loc);
        e->name = t.text;
        return e;
      }
      DepthGuard guard(*this, t);
      next();
      auto e = make(ast::Expr::Kind::Call, t.loc);
      e->name = t.text;
      if (peek().kind != Tok::RParen) {
        e->args.push_back(expression());
        if (t.text == "sum" && is_word(peek(), "for")) {  // sum(term for i in a:b)
          next();
          e->kind = ast::Expr::Kind::Reduction;
          e->iterators.push_back(iterator());
        }
        while (accept(Tok::Comma)) e->args.push_back(expression());
      }
      expect(Tok::RParen, "')' to close the argument list");
      set_height(*e);
      return e;
    }
    if (t.kind == Tok::LParen) {
      DepthGuard guard(*this, t);
      next();
      ast::ExprPtr inner = expression();
      expect(Tok::RParen, "')'");
      return inner;
    }
    fail(t, "expected an expression, found " + found(t));
  }

  ast::ExprPtr binary(const Token& op, ast::ExprPtr lhs, ast::ExprPtr rhs) {
    auto e = make(ast::Expr::Kind::Binary, op.loc);
    e->op = op.text[0];
    e->height = 1 + std::max(lhs->height, rhs->height);
    if (e->height > kMaxHeight)
      fail(op, "expression too long (more than 2000 nested operations); split it with 'let'");
    e->args.push_back(std::move(lhs));
    e->args.push_back(std::move(rhs));
    return e;
  }

  std::string path_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

ast::File parse(const std::string& path, const std::string& text) {
  return Parser(path, tokenize(path, text)).run();
}

}  // namespace irkgen::model
