// libFuzzer harness of the whole generator: the first bytes choose the
// options (method, steps, linear solver, profiling, sensitivities, precision,
// initialisation, Newton iterations, driver, continuous output), the rest is the model text. Every
// input either generates an integrator, the same text twice, or is rejected
// with a ModelError inside the file or an option error (std::invalid_argument).
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "codegen/integrator/integrator.h"
#include "methods/tableau.h"
#include "model/model.h"
#include "model/parser.h"

namespace {

// The generator's own size limits, set low so that every run is quick; an
// integrator more than twice the size limit means the estimate failed.
constexpr long kMaxUnknowns = 24;
constexpr long kMaxCodeKb = 512;

irkgen::codegen::Options options_from(const std::uint8_t* b) {
  irkgen::codegen::Options o;
  const auto& methods = irkgen::methods::method_names();
  o.method = methods[b[0] % methods.size()];
  o.steps = 1 + b[1] % 3;
  o.horizon = (b[1] & 0x80) ? 1.0L : 0.1L;
  o.linear_solver = (b[1] & 0x40) ? irkgen::codegen::LinearSolver::Qr : irkgen::codegen::LinearSolver::Lu;
  o.profile = (b[1] & 0x20) != 0;
  // Bit 0 turns sensitivities off, bits 5-6 choose among ift-r, ift, ind-ad and fd.
  o.sens = (b[2] & 1) ? irkgen::codegen::Sensitivities::None : static_cast<irkgen::codegen::Sensitivities>((b[2] >> 5) & 3);
  o.precision = (b[2] & 2) ? irkgen::codegen::Precision::Single : irkgen::codegen::Precision::Double;
  o.init = (b[2] & 4) ? irkgen::codegen::Init::Warm : irkgen::codegen::Init::Extrapolate;
  o.emit_driver = (b[2] & 8) != 0;
  o.newton = 1 + b[3] % 3;
  o.newton_init = b[3] / 3 % 3;
  o.max_unknowns = kMaxUnknowns;
  o.max_code_kb = kMaxCodeKb;
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  irkgen::codegen::Options o = options_from(data);
  const bool output = (data[2] & 16) != 0;
  const int points = 1 + data[3] % 7;
  const std::string text(reinterpret_cast<const char*>(data + 4), size - 4);
  try {
    irkgen::model::Model m = irkgen::model::check(irkgen::model::parse("fuzz.irk", text));
    if (output && !m.outputs.empty()) {
      irkgen::codegen::OutputRequest r;
      r.group = m.outputs.front().name;
      r.count = points;
      o.outputs.push_back(r);
    }
    const irkgen::codegen::GeneratedIntegrator a = irkgen::codegen::generate(m, o);
    const irkgen::codegen::GeneratedIntegrator b = irkgen::codegen::generate(m, o);
    if (a.header.text != b.header.text || a.source.text != b.source.text || a.driver.text != b.driver.text)
      std::abort();  // generation must be deterministic
    if (a.source.text.empty() || a.header.text.empty()) std::abort();
    if (a.source.text.size() + a.header.text.size() > 2 * kMaxCodeKb * 1024) std::abort();  // the estimate was off
  } catch (const irkgen::model::ModelError& e) {
    const irkgen::model::SourceLoc loc = e.loc();
    if (loc.line < 1 || loc.col < 1 || e.formatted().rfind("fuzz.irk:", 0) != 0) std::abort();
  } catch (const std::invalid_argument&) {
    // an option the model or method cannot serve, or a size limit, with its message
  }
  return 0;
}
