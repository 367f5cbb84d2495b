#include "codegen/options.h"

#include <cstdio>

namespace irkgen::codegen {

const char* to_string(Init init) { return init == Init::Extrapolate ? "extrapolate" : "warm"; }
const char* to_string(Sensitivities sens) { return sens == Sensitivities::IftR ? "ift-r" : "none"; }
const char* to_string(Precision precision) { return precision == Precision::Double ? "double" : "single"; }

std::string Options::describe() const {
  char horizon_text[64];
  std::snprintf(horizon_text, sizeof horizon_text, "%.17Lg", horizon);
  return "--method " + method + " --horizon " + horizon_text + " --steps " + std::to_string(steps) +
         " --newton " + std::to_string(newton) + " --newton-init " + std::to_string(newton_init) +
         " --alg-newton " + std::to_string(alg_newton) + " --alg-init " + std::to_string(alg_init) +
         " --init " + to_string(init) + " --sens " + to_string(sens) + " --precision " +
         to_string(precision) + " --prefix " + prefix + (emit_driver ? " --emit-driver" : "");
}

}  // namespace irkgen::codegen
