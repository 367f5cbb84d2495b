// Tokens of the .irk model language. Lines matter: a statement ends at a newline.
#pragma once

#include <string>
#include <vector>

#include "model/diagnostics.h"

namespace irkgen::model {

enum class Tok { Ident, Number, Plus, Minus, Star, Slash, Caret, LParen, RParen, LBracket, RBracket,
                 LBrace, RBrace, Comma, Colon, Equals, Newline, End };

struct Token {
  Tok kind = Tok::End;
  std::string text;
  long double number = 0;  // Number only
  SourceLoc loc;
};

const char* describe(Tok kind);

// Splits the whole file into tokens; throws ModelError on a character or
// number the language does not accept.
std::vector<Token> tokenize(const std::string& file, const std::string& text);

}  // namespace irkgen::model
