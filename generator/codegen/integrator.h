// Emits one integrator: <prefix>integrator.h and .c (and optionally a driver).
#pragma once

#include <string>

#include "codegen/options.h"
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
  long estimated_bytes = 0;  // header and source, as estimated before emitting (codegen/size_estimate.h)
};

// The generator version recorded in every header.
const char* generator_version();

// Throws std::invalid_argument for options that do not fit the model or
// method, or a model above the size limits, with a message for the user.
GeneratedIntegrator generate(model::Model& model, Options options);

}  // namespace irkgen::codegen
