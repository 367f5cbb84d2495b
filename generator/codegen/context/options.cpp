#include "codegen/context/options.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace irkgen::codegen {

const char* to_string(Init init) { return init == Init::Extrapolate ? "extrapolate" : "warm"; }
const std::vector<const char*>& sensitivity_names() {
  static const std::vector<const char*> names{"ift-r", "ift", "ind-ad", "fd", "none", "adjoint"};
  return names;
}
const char* to_string(Sensitivities sens) { return sensitivity_names()[static_cast<std::size_t>(sens)]; }
const char* to_string(LinearSolver solver) { return solver == LinearSolver::Lu ? "lu" : "qr"; }
const char* to_string(Structure structure) { return structure == Structure::Eliminate ? "eliminate" : "none"; }
const char* to_string(Precision precision) { return precision == Precision::Double ? "double" : "single"; }

namespace {

std::string shortest(long double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17Lg", v);
  return text;
}

}  // namespace

bool is_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

std::string OutputRequest::spec() const {
  std::string s = group + ":";
  if (count > 0) return s + std::to_string(count);
  for (std::size_t i = 0; i < times.size(); ++i) s += (i ? "," : "") + shortest(times[i]);
  return s;
}

OutputRequest parse_output_request(const std::string& text) {
  const auto fail = [&](const std::string& why) -> void {
    throw std::invalid_argument("--output '" + text + "': " + why +
                                " (expected NAME:N for N equidistant points or NAME:t1,t2,... for given times)");
  };
  const auto colon = text.find(':');
  if (colon == std::string::npos) fail("no ':' after the group name");
  OutputRequest r;
  r.group = text.substr(0, colon);
  if (!is_identifier(r.group)) fail("'" + r.group + "' is not a group name");
  const std::string grid = text.substr(colon + 1);
  if (grid.empty()) fail("no points after ':'");
  if (grid.find_first_not_of("0123456789") == std::string::npos) {
    errno = 0;
    const unsigned long long n = std::strtoull(grid.c_str(), nullptr, 10);
    if (n < 1 || n > kMaxOutputPoints || errno == ERANGE)
      fail("the number of points must be between 1 and " + std::to_string(kMaxOutputPoints));
    r.count = static_cast<int>(n);
    return r;
  }
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(grid.find(',', begin), grid.size());
    const std::string item = grid.substr(begin, end - begin);
    char* stop = nullptr;
    errno = 0;
    const long double t = std::strtold(item.c_str(), &stop);
    if (item.empty() || *stop != '\0' || errno == ERANGE || !(t > 0) || t > 1e12L)
      fail("'" + item + "' is not a positive time");
    if (!r.times.empty() && !(t > r.times.back())) fail("the times must increase ('" + item + "' does not)");
    if (r.times.size() >= kMaxOutputPoints) fail("more than " + std::to_string(kMaxOutputPoints) + " points");
    r.times.push_back(t);
    if (end == grid.size()) break;
    begin = end + 1;
  }
  return r;
}

std::string Options::describe() const {
  const std::string horizon_text = shortest(horizon);
  return "--method " + method + " --horizon " + horizon_text + " --steps " + std::to_string(steps) +
         " --newton " + std::to_string(newton) + " --newton-init " + std::to_string(newton_init) +
         " --newton-recover " + std::to_string(newton_recover) +
         (newton_tol > 0 ? " --newton-tol " + shortest(newton_tol) : std::string()) +
         (error_estimate ? " --error-estimate --atol " + shortest(atol) + " --rtol " + shortest(rtol) : std::string()) +
         " --alg-newton " + std::to_string(alg_newton) + " --alg-init " + std::to_string(alg_init) +
         " --init " + to_string(init) + (first_guess == FirstGuess::Rhs ? " --first-guess rhs" : "") + " --sens " + to_string(sens) + (hessian ? " --hessian" : "") + " --linear-solver " + to_string(linear_solver) +
         " --structure " + to_string(structure) + " --precision " +
         to_string(precision) + " --prefix " + prefix + (emit_driver ? " --emit-driver" : "") + (profile ? " --profile" : "") + (worst_path ? " --worst-path" : "") +
         (max_function_lines != Options().max_function_lines
              ? " --max-function-lines " + std::to_string(max_function_lines)
              : std::string()) +
         output_options();
}

std::string Options::output_options() const {
  std::string s;
  for (const OutputRequest& r : outputs) s += " --output " + r.spec();
  for (const auto& [name, value] : consts) s += " --const " + name + "=" + shortest(value);
  return s;
}

}  // namespace irkgen::codegen
