#include "model/lexer.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace irkgen::model {

const char* describe(Tok kind) {
  switch (kind) {
    case Tok::Ident: return "a name";
    case Tok::Number: return "a number";
    case Tok::Plus: return "'+'";
    case Tok::Minus: return "'-'";
    case Tok::Star: return "'*'";
    case Tok::Slash: return "'/'";
    case Tok::Caret: return "'^'";
    case Tok::LParen: return "'('";
    case Tok::RParen: return "')'";
    case Tok::LBracket: return "'['";
    case Tok::RBracket: return "']'";
    case Tok::LBrace: return "'{'";
    case Tok::RBrace: return "'}'";
    case Tok::Comma: return "','";
    case Tok::Colon: return "':'";
    case Tok::Equals: return "'='";
    case Tok::Newline: return "end of line";
    case Tok::End: return "end of file";
  }
  return "?";
}

namespace {

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool digit(char c) { return c >= '0' && c <= '9'; }

class Lexer {
 public:
  Lexer(const std::string& file, const std::string& text) : file_(file), text_(text) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        out.push_back(make(Tok::Newline, "\n"));
        advance();
      } else if (c == ' ' || c == '\t' || c == '\r') {
        advance();
      } else if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') advance();
      } else if (ident_start(c)) {
        out.push_back(identifier());
      } else if (digit(c) || (c == '.' && pos_ + 1 < text_.size() && digit(text_[pos_ + 1]))) {
        out.push_back(number());
      } else {
        out.push_back(punct(c));
      }
    }
    out.push_back(make(Tok::End, ""));
    return out;
  }

 private:
  Token make(Tok kind, std::string text) const {
    Token t;
    t.kind = kind;
    t.text = std::move(text);
    t.loc = loc_;
    return t;
  }

  void advance() {
    if (text_[pos_] == '\n') {
      ++loc_.line;
      loc_.col = 1;
    } else {
      ++loc_.col;
    }
    ++pos_;
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw ModelError(file_, loc_, message);
  }

  Token identifier() {
    Token t = make(Tok::Ident, "");
    const std::size_t start = pos_;
    while (pos_ < text_.size() && ident_char(text_[pos_])) advance();
    t.text = text_.substr(start, pos_ - start);
    if (t.text.size() > 63) throw ModelError(file_, t.loc, "name longer than 63 characters");
    return t;
  }

  Token number() {
    Token t = make(Tok::Number, "");
    const std::size_t start = pos_;
    while (pos_ < text_.size() && digit(text_[pos_])) advance();
    if (pos_ < text_.size() && text_[pos_] == '.') {
      advance();
      while (pos_ < text_.size() && digit(text_[pos_])) advance();
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      advance();
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) advance();
      if (pos_ >= text_.size() || !digit(text_[pos_]))
        throw ModelError(file_, t.loc, "malformed number '" + text_.substr(start, pos_ - start) +
                                           "': exponent has no digits");
      while (pos_ < text_.size() && digit(text_[pos_])) advance();
    }
    if (pos_ < text_.size() && ident_char(text_[pos_]))
      throw ModelError(file_, t.loc, "malformed number '" + text_.substr(start, pos_ - start + 1) + "...'");
    t.text = text_.substr(start, pos_ - start);
    errno = 0;
    t.number = std::strtold(t.text.c_str(), nullptr);
    if (errno == ERANGE && std::isinf(t.number))
      throw ModelError(file_, t.loc, "number " + t.text + " is too large");
    if (std::fabs(t.number) > 1.7976931348623157e308L)
      throw ModelError(file_, t.loc, "number " + t.text + " is too large for double precision");
    return t;
  }

  Token punct(char c) {
    Tok kind;
    switch (c) {
      case '+': kind = Tok::Plus; break;
      case '-': kind = Tok::Minus; break;
      case '*': kind = Tok::Star; break;
      case '/': kind = Tok::Slash; break;
      case '^': kind = Tok::Caret; break;
      case '(': kind = Tok::LParen; break;
      case ')': kind = Tok::RParen; break;
      case '[': kind = Tok::LBracket; break;
      case ']': kind = Tok::RBracket; break;
      case '{': kind = Tok::LBrace; break;
      case '}': kind = Tok::RBrace; break;
      case ',': kind = Tok::Comma; break;
      case ':': kind = Tok::Colon; break;
      case '=': kind = Tok::Equals; break;
      default: {
        const unsigned char u = static_cast<unsigned char>(c);
        if (u >= 0x80) fail("non-ASCII character (names and numbers are ASCII)");
        if (u < 0x20 || u == 0x7f) fail("unexpected control character");
        fail(std::string("unexpected character '") + c + "'");
      }
    }
    Token t = make(kind, std::string(1, c));
    advance();
    return t;
  }

  const std::string& file_;
  const std::string& text_;
  std::size_t pos_ = 0;
  SourceLoc loc_;
};

}  // namespace

std::vector<Token> tokenize(const std::string& file, const std::string& text) {
  return Lexer(file, text).run();
}

}  // namespace irkgen::model
