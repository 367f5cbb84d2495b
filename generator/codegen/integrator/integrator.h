// Emits one integrator: <prefix>integrator.h and .c (and optionally a driver).
#pragma once

#include <string>

#include "codegen/budget/budget.h"
#include "codegen/context/options.h"
#include "model/model.h"

namespace irkgen::codegen {

struct GeneratedFile {
  std::string name;  // file name, no directory
  std::string text;
};

struct GeneratedIntegrator {
  GeneratedFile header;
  GeneratedFile source;
  GeneratedFile driver;  // empty unless options.emit_driver
  Budget budget;  // as estimated before emitting (codegen/budget/budget.h)
};

// Throws std::invalid_argument for options that do not fit the model or
// method, or a model above the size limits, with a message for the user.
GeneratedIntegrator generate(model::Model& model, Options options);

// What generate() would produce, without generating it and without the
// --max-code-kb check (irkgen --report); the same errors otherwise.
Budget estimate(model::Model& model, const Options& options);

}  // namespace irkgen::codegen
