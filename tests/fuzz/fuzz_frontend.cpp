// libFuzzer harness of the model front end (lexer, parser, checks, index-1
// analysis): any input either becomes a model or is rejected with a
// ModelError that points into the file. Anything else (a crash, another
// exception, a sanitizer report, a time-out) is a finding.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "model/model.h"
#include "model/parser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const irkgen::model::Model m = irkgen::model::check(irkgen::model::parse("fuzz.irk", text));
    if (m.states.empty()) std::abort();  // the checker promises at least one state
  } catch (const irkgen::model::ModelError& e) {
    const irkgen::model::SourceLoc loc = e.loc();
    if (loc.line < 1 || loc.col < 1 || e.formatted().rfind("fuzz.irk:", 0) != 0 || std::string(e.what()).empty())
      std::abort();
  }
  return 0;
}
