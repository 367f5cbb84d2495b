// Generation time, size and arm-none-eabi-gcc compile time of fully unrolled
// integrators against the stage unknowns per step (issue 6's size table):
// gl4 on dense models of 10, 20 and 30 states, i.e. 20, 40 and 60 unknowns,
// single precision for the default Cortex-M4F board. Prints one row per size.
//
//   bench_code_size [--states 10,20,30] [--method gl4] [--keep DIR]
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "codegen/integrator/integrator.h"
#include "methods/tableau.h"
#include "model/model.h"
#include "model/parser.h"
#include "support/dense_model.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The text section of an object file, from arm-none-eabi-size.
long text_bytes(const std::string& object) {
  const std::string command = std::string(IRKGEN_ARM_SIZE) + " " + object;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return -1;
  char line[256];
  long text = -1;
  if (std::fgets(line, sizeof line, pipe) && std::fgets(line, sizeof line, pipe)) text = std::atol(line);
  pclose(pipe);
  return text;
}

std::vector<int> parse_list(const std::string& text) {
  std::vector<int> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(std::stoi(item));
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> states = {10, 20, 30};
  std::string method = "gl4", dir = "bench_code_size";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--states") states = parse_list(argv[i + 1]);
    else if (flag == "--method") method = argv[i + 1];
    else if (flag == "--keep") dir = argv[i + 1];
    else {
      std::cerr << "usage: bench_code_size [--states 10,20,30] [--method gl4] [--keep DIR]\n";
      return 2;
    }
  }
  if (std::system(("mkdir -p " + dir).c_str()) != 0) return 1;
  std::printf("# %s, --precision single --sens ift-r, dense Jacobian; %s %s -O2 -c\n", method.c_str(),
              IRKGEN_ARM_GCC, IRKGEN_ARM_FLAGS);
  std::printf("%8s %10s %12s %12s %10s %12s %12s %12s\n", "unknowns", "gen s", "source KB", "estimate KB",
              "cc s", "cc peak MB", "text KB", "status");
  for (int n : states) {
    irkgen::model::Model model = irkgen::model::check(irkgen::model::parse("dense.irk", dense_model(n)));
    irkgen::codegen::Options o;
    o.method = method;
    o.precision = irkgen::codegen::Precision::Single;
    o.max_unknowns = 1 << 20;
    o.max_code_kb = 1L << 30;
    o.prefix = "dense" + std::to_string(n) + "_";
    const auto start = std::chrono::steady_clock::now();
    const irkgen::codegen::GeneratedIntegrator g = irkgen::codegen::generate(model, o);
    const double generation = seconds_since(start);
    const std::string source = dir + "/" + g.source.name, object = dir + "/" + o.prefix + "integrator.o";
    std::ofstream(dir + "/" + g.header.name) << g.header.text;
    std::ofstream(source) << g.source.text;
    const std::string compile = std::string(IRKGEN_ARM_GCC) + " " + IRKGEN_ARM_FLAGS +
                                " -std=c89 -O2 -fstack-usage -c " + source + " -o " + object;
    const auto cc_start = std::chrono::steady_clock::now();
    const int status = std::system(compile.c_str());
    const double cc = seconds_since(cc_start);
    rusage children{};
    getrusage(RUSAGE_CHILDREN, &children);  // the largest child so far: the compiler of this row or a bigger one
    const int unknowns = model.nx() * irkgen::methods::make_tableau(method).stages();
    std::printf("%8d %10.2f %12zu %12ld %10.1f %12ld %12ld %12s\n", unknowns, generation,
                (g.header.text.size() + g.source.text.size()) / 1024, g.budget.code.source_bytes / 1024, cc,
                children.ru_maxrss / 1024, text_bytes(object) / 1024, status == 0 ? "compiled" : "FAILED");
    std::fflush(stdout);
  }
  return 0;
}
