// The generator version recorded in every generated file.
#pragma once

namespace irkgen::codegen {

inline const char* generator_version() { return "0.1.0"; }

}  // namespace irkgen::codegen
