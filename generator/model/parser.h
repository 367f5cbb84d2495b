// Parser of the .irk model language (grammar in docs/MODEL_LANGUAGE.md).
#pragma once

#include <string>

#include "model/ast.h"

namespace irkgen::model {

// Parses model text; `path` is used in error messages. Throws ModelError.
ast::File parse(const std::string& path, const std::string& text);

}  // namespace irkgen::model
