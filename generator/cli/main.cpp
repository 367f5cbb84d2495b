// irkgen: generates C89 integrator code from a .irk model.
#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "codegen/integrator/integrator.h"
#include "codegen/integrator/version.h"
#include "methods/tableau.h"
#include "model/model.h"

namespace {

using irkgen::codegen::Options;

const char* const kUsage =
    "usage: irkgen MODEL.irk -o OUTDIR [options]\n"
    "       irkgen MODEL.irk --report [options]\n"
    "\n"
    "Generates OUTDIR/<prefix>integrator.h and .c: a fixed-step integrator in C89. With --report,\n"
    "prints its estimated budgets instead (source, flash per Cortex-M core and precision, RAM,\n"
    "stack, floating-point operations per call) and writes nothing.\n"
    "\n"
    "options:\n"
    "  --method M        erk1 erk2 erk3 erk4 | gl2 gl4 gl6 gl8 | radau1 radau3 radau5 |\n"
    "                    sdirk2 esdirk3 esdirk4 (default gl4)\n"
    "  --horizon T       time integrated by one call (default 0.1)\n"
    "  --steps N         equal steps per call (default 1)\n"
    "  --newton L        Newton iterations per step, implicit methods (default 2)\n"
    "  --newton-init L0  extra iterations in a call's first step (default 1)\n"
    "  --newton-recover R  a step whose iterations do not converge refactorises the Newton matrix\n"
    "                    at its current iterate and iterates again, at most R times (default 8;\n"
    "                    0: such a step returns STATUS_NEWTON at once); with IFT-R the next\n"
    "                    step then factorises it at its initial guess first; the DIRKs solve\n"
    "                    their stages one after another, and iterate and recover each stage\n"
    "  --newton-tol TOL  bound of the estimated remaining Newton error theta/(1-theta) |delta|,\n"
    "                    relative to 1 + |K| (default 1e-5 double, 1e-3 single)\n"
    "  --error-estimate  estimate the error at T (Richardson, against a companion integration\n"
    "                    in twice the steps; esdirk4: the sum of its embedded pair's local\n"
    "                    estimates) into mem->error_estimate, in units of atol + rtol |x|;\n"
    "                    STATUS_INACCURATE when above 1 (every output still written)\n"
    "  --atol A, --rtol R  the estimate's scale atol + rtol |x| (defaults 1e-6, 1e-3)\n"
    "  --alg-newton L    DAEs: Newton iterations on g(t_n+1, x_n+1, z) = 0 per step (default 1;\n"
    "                    Radau IIA takes z_n+1 = Z_s instead)\n"
    "  --alg-init L      DAEs: Newton iterations making z0 consistent before the first step (default 5)\n"
    "  --init extrapolate|warm   initial guess of a step's stages (default extrapolate; a DIRK's\n"
    "                            later stages start from its earlier stages')\n"
    "  --first-guess zero|rhs    the first step's guess of the stage derivatives: 0 (default), or\n"
    "                            f(t0, x0, u) of the explicit rows (an explicit Euler predictor)\n"
    "  --sens SCHEME              sensitivities d x(T) / d (x0, u, p) of implicit methods: ift-r (IFT\n"
    "                             reusing the Newton matrix, default), ift, ind-ad, fd, or none;\n"
    "                             or adjoint: mem->adj = lambda^T d x(T) / d (x0, u, p) for the\n"
    "                             seed mem->lambda, by a backward sweep\n"
    "  --hessian                  with --sens ift-r or adjoint (the same integrator): also\n"
    "                             mem->hess = lambda^T d^2 x(T) / d w^2, the packed lower triangle,\n"
    "                             from the kept forward sensitivities and the backward sweep\n"
    "  --linear-solver lu|qr      factorisation of the Newton matrix: LU with partial pivoting\n"
    "                             (default) or Householder QR\n"
    "  --structure eliminate|none eliminate the rows linear in their own unknowns with constant\n"
    "                             coefficients (der(q) = v) from the Newton matrix at generation\n"
    "                             time (default), or factorise every block whole\n"
    "  --precision double|single  real type of the generated code (default double)\n"
    "  --prefix NAME     prefix of every file and symbol (default: model name + '_')\n"
    "  --output NAME:N   evaluate the model's output group NAME at N equidistant points\n"
    "                    t0 + j*T/N, j = 1..N, from the collocation polynomial (thesis ch. 5),\n"
    "                    or the continuous extension of order 3 (2 for sdirk2) of the DIRKs\n"
    "  --output NAME:t1,t2,...   ... at increasing times t0 + t_j, 0 < t_j <= T (a single\n"
    "                    time needs a '.' or exponent: NAME:1 is one point); repeatable\n"
    "  --const NAME=V    the model's top-level const NAME is V instead (e.g. --const N=5 for\n"
    "                    array sizes); repeatable\n"
    "  --emit-driver     also write <prefix>driver.c, a command-line test driver\n"
    "  --profile         call <prefix>profile_enter/leave(phase), which the caller defines, around\n"
    "                    every LU factorisation, linear solve and Jacobian evaluation\n"
    "  --worst-path      for measuring the worst case only: every step of an implicit method takes\n"
    "                    all --newton-recover recoveries and a DAE all --alg-init consistency\n"
    "                    iterations, the path the header's WORST_ bounds are for\n"
    "  --report          print the estimated budgets of the integrator these options generate;\n"
    "                    write nothing\n"
    "  --max-unknowns N  refuse when the largest block of the Newton matrix factorised at run\n"
    "                    time, after structure analysis, has more than N unknowns (default 60):\n"
    "                    the unrolled LU grows with their cube\n"
    "  --max-code-kb N   refuse when the generated source is estimated above N KB (default 2048),\n"
    "                    naming the cheapest change that fits\n"
    "  --max-function-lines N  split unrolled functions longer than N lines of 80 columns into\n"
    "                    parts (default 600): compilers are superlinear in a function's size\n"
    "  --help, --version\n";

struct UsageError {
  std::string message;
};

long parse_integer(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE) throw UsageError{flag + " expects an integer, got '" + text + "'"};
  return v;
}

long double parse_real(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long double v = std::strtold(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE) throw UsageError{flag + " expects a number, got '" + text + "'"};
  return v;
}

struct Invocation {
  std::string model;
  std::string outdir;
  bool report = false;
  Options options;
};

Invocation parse_arguments(const std::vector<std::string>& args) {
  Invocation inv;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError{a + " needs a value"};
      return args[++i];
    };
    if (a == "-o") inv.outdir = value();
    else if (a == "--method") {
      inv.options.method = value();
      bool known = false;
      for (const auto& n : irkgen::methods::method_names()) known = known || n == inv.options.method;
      if (!known) throw UsageError{"unknown method '" + inv.options.method + "' (see --help)"};
    } else if (a == "--horizon") inv.options.horizon = parse_real(a, value());
    else if (a == "--steps") inv.options.steps = static_cast<int>(parse_integer(a, value()));
    else if (a == "--newton") inv.options.newton = static_cast<int>(parse_integer(a, value()));
    else if (a == "--newton-init") inv.options.newton_init = static_cast<int>(parse_integer(a, value()));
    else if (a == "--newton-recover") inv.options.newton_recover = static_cast<int>(parse_integer(a, value()));
    else if (a == "--newton-tol") inv.options.newton_tol = parse_real(a, value());
    else if (a == "--error-estimate") inv.options.error_estimate = true;
    else if (a == "--hessian") inv.options.hessian = true;
    else if (a == "--atol") inv.options.atol = parse_real(a, value());
    else if (a == "--rtol") inv.options.rtol = parse_real(a, value());
    else if (a == "--alg-newton") inv.options.alg_newton = static_cast<int>(parse_integer(a, value()));
    else if (a == "--max-unknowns") inv.options.max_unknowns = parse_integer(a, value());
    else if (a == "--max-code-kb") inv.options.max_code_kb = parse_integer(a, value());
    else if (a == "--max-function-lines") {
      const long lines = parse_integer(a, value());
      if (lines < 20 || lines > 10000000) throw UsageError{"--max-function-lines must be between 20 and 10000000"};
      inv.options.max_function_lines = static_cast<int>(lines);
    }
    else if (a == "--alg-init") inv.options.alg_init = static_cast<int>(parse_integer(a, value()));
    else if (a == "--init") {
      const std::string& v = value();
      if (v == "extrapolate") inv.options.init = irkgen::codegen::Init::Extrapolate;
      else if (v == "warm") inv.options.init = irkgen::codegen::Init::Warm;
      else throw UsageError{"--init expects extrapolate or warm, got '" + v + "'"};
    } else if (a == "--first-guess") {
      const std::string& v = value();
      if (v == "zero") inv.options.first_guess = irkgen::codegen::FirstGuess::Zero;
      else if (v == "rhs") inv.options.first_guess = irkgen::codegen::FirstGuess::Rhs;
      else throw UsageError{"--first-guess expects zero or rhs, got '" + v + "'"};
    } else if (a == "--sens") {
      const std::string& v = value();
      const auto& names = irkgen::codegen::sensitivity_names();
      const auto it = std::find_if(names.begin(), names.end(), [&v](const char* n) { return v == n; });
      if (it == names.end()) throw UsageError{"--sens expects ift-r, ift, ind-ad, fd, none or adjoint, got '" + v + "'"};
      inv.options.sens = static_cast<irkgen::codegen::Sensitivities>(it - names.begin());
    } else if (a == "--linear-solver") {
      const std::string& v = value();
      if (v == "lu") inv.options.linear_solver = irkgen::codegen::LinearSolver::Lu;
      else if (v == "qr") inv.options.linear_solver = irkgen::codegen::LinearSolver::Qr;
      else throw UsageError{"--linear-solver expects lu or qr, got '" + v + "'"};
    } else if (a == "--structure") {
      const std::string& v = value();
      if (v == "eliminate") inv.options.structure = irkgen::codegen::Structure::Eliminate;
      else if (v == "none") inv.options.structure = irkgen::codegen::Structure::None;
      else throw UsageError{"--structure expects eliminate or none, got '" + v + "'"};
    } else if (a == "--precision") {
      const std::string& v = value();
      if (v == "double") inv.options.precision = irkgen::codegen::Precision::Double;
      else if (v == "single") inv.options.precision = irkgen::codegen::Precision::Single;
      else throw UsageError{"--precision expects double or single, got '" + v + "'"};
    } else if (a == "--prefix") {
      inv.options.prefix = value();
      if (!irkgen::codegen::is_identifier(inv.options.prefix))
        throw UsageError{"--prefix must start a C identifier (letters, digits, '_'), got '" + inv.options.prefix + "'"};
    } else if (a == "--output") {
      try {
        inv.options.outputs.push_back(irkgen::codegen::parse_output_request(value()));
      } catch (const std::invalid_argument& e) {
        throw UsageError{e.what()};
      }
    } else if (a == "--const") {
      const std::string& v = value();
      const auto equals = v.find('=');
      const std::string name = v.substr(0, equals);
      if (equals == std::string::npos || !irkgen::codegen::is_identifier(name))
        throw UsageError{"--const expects NAME=VALUE, got '" + v + "'"};
      if (inv.options.consts.count(name)) throw UsageError{"--const " + name + " is given twice"};
      inv.options.consts[name] = parse_real("--const " + name, v.substr(equals + 1));
    } else if (a == "--emit-driver") inv.options.emit_driver = true;
    else if (a == "--profile") inv.options.profile = true;
    else if (a == "--worst-path") inv.options.worst_path = true;
    else if (a == "--report") inv.report = true;
    else if (!a.empty() && a[0] == '-') throw UsageError{"unknown option '" + a + "' (see --help)"};
    else if (inv.model.empty()) inv.model = a;
    else throw UsageError{"more than one model file given ('" + inv.model + "', '" + a + "')"};
  }
  if (inv.model.empty()) throw UsageError{"no model file given"};
  if (inv.outdir.empty() && !inv.report) throw UsageError{"no output directory given (-o OUTDIR, or --report)"};
  if (!inv.outdir.empty() && inv.report) throw UsageError{"--report writes nothing: drop -o " + inv.outdir};
  return inv;
}

// The output directory, created with its parents when it does not exist.
bool make_directory(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) std::cerr << "irkgen: error: cannot create the output directory " << dir << ": " << error.message() << "\n";
  return !error;
}

// Writes a generated file unless it already holds exactly this text: an
// unchanged file keeps its time stamp, so builds (ninja's restat, make) do not
// recompile what a regeneration left as it was.
bool write_file(const std::string& dir, const irkgen::codegen::GeneratedFile& f) {
  const std::string path = dir + "/" + f.name;
  {
    std::ifstream old(path, std::ios::binary);
    std::ostringstream text;
    if (old && (text << old.rdbuf()) && text.str() == f.text) return true;
  }
  std::ofstream out(path, std::ios::binary);
  out << f.text;
  out.close();
  if (!out) {
    std::cerr << "irkgen: error: cannot write " << path << "\n";
    return false;
  }
  return true;
}

// The model with the --const values; a --const the model does not have is a usage error.
irkgen::model::Model load_model(const Invocation& inv) {
  try {
    return irkgen::model::load(inv.model, inv.options.consts);
  } catch (const std::invalid_argument& e) {
    throw UsageError{e.what()};
  }
}

// "crane.irk, gl4, 4 steps over 0.1, --sens ift-r, 8 states": what a report is about.
std::string describe(const irkgen::model::Model& model, const Options& o) {
  std::ostringstream text;
  text << model.path << ": " << o.method << ", " << o.steps << (o.steps == 1 ? " step" : " steps") << " over "
       << static_cast<double>(o.horizon) << ", --sens " << irkgen::codegen::to_string(o.sens) << ", " << model.nx()
       << " states";
  if (model.nz() > 0) text << ", " << model.nz() << " algebraic";
  return text.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (a == "--version") {
      std::cout << "irkgen " << irkgen::codegen::generator_version() << "\n";
      return 0;
    }
  }
  try {
    const Invocation inv = parse_arguments(args);
    irkgen::model::Model model = load_model(inv);
    if (inv.report) {
      std::cout << irkgen::codegen::format_report(irkgen::codegen::estimate(model, inv.options),
                                                  describe(model, inv.options), inv.options);
      return 0;
    }
    const irkgen::codegen::GeneratedIntegrator gen = irkgen::codegen::generate(model, inv.options);
    bool ok = make_directory(inv.outdir) && write_file(inv.outdir, gen.header) && write_file(inv.outdir, gen.source);
    if (ok && !gen.driver.name.empty()) ok = write_file(inv.outdir, gen.driver);
    return ok ? 0 : 1;
  } catch (const UsageError& e) {
    std::cerr << "irkgen: error: " << e.message << "\n" << "usage: irkgen MODEL.irk -o OUTDIR [options] (see --help)\n";
    return 2;
  } catch (const irkgen::model::ModelError& e) {
    std::cerr << e.formatted() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "irkgen: error: " << e.what() << "\n";
    return 1;
  }
}
