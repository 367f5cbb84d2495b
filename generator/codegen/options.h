// What the user asked the generator for (the CLI options).
#pragma once

#include <string>

#include "codegen/c_printer.h"

namespace irkgen::codegen {

enum class Init { Extrapolate, Warm };
enum class Sensitivities { IftR, None };

struct Options {
  std::string method = "gl4";
  long double horizon = 0.1L;
  int steps = 1;
  int newton = 2;       // Newton iterations per step
  int newton_init = 1;  // extra iterations in a call's first step
  int alg_newton = 1;   // DAEs: Newton iterations on g(t_{n+1}, x_{n+1}, z) = 0 per step (thesis eq. 4.3d)
  int alg_init = 5;     // DAEs: Newton iterations making z0 consistent before the first step
  Init init = Init::Extrapolate;
  Sensitivities sens = Sensitivities::IftR;
  Precision precision = Precision::Double;
  std::string prefix;   // empty: the model name followed by '_'
  bool emit_driver = false;

  // Every option as a command line, recorded in the generated header.
  std::string describe() const;
};

const char* to_string(Init init);
const char* to_string(Sensitivities sens);
const char* to_string(Precision precision);

}  // namespace irkgen::codegen
