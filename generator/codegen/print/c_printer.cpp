#include "codegen/print/c_printer.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "codegen/print/code_writer.h"

namespace irkgen::codegen {

CPrinter::CPrinter(std::string prefix, Precision precision)
    : prefix_(std::move(prefix)), precision_(precision) {
  for (char c : prefix_) macro_prefix_ += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
}

std::string CPrinter::literal(long double value) const {
  char buf[64];
  const bool single = precision_ == Precision::Single;
  // check_constants() refuses models that would get here; a constant folded
  // later (in the LU of a constant matrix) must not print as nan or inff.
  if (single ? !std::isfinite(static_cast<float>(value)) : !std::isfinite(static_cast<double>(value)))
    throw std::domain_error("a constant of the generated code is not finite as a " + std::string(c_type()) +
                            "; scale the model or generate it in double precision");
  if (single)
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(value)));
  else
    std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(value));
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  if (single) s += 'f';
  return s;
}

std::string CPrinter::operand(long double value) const {
  const std::string lit = literal(value);
  return value < 0 ? "(" + lit + ")" : lit;
}

bool CPrinter::needs_libm(graph::Op op) {
  using graph::Op;
  switch (op) {
    case Op::Const: case Op::Input: case Op::Add: case Op::Sub: case Op::Mul: case Op::Div:
    case Op::Neg: case Op::Min: case Op::Max: case Op::Sign:
      return false;
    default:
      return true;
  }
}

std::string CPrinter::math_function(graph::Op op) const {
  std::string base;
  switch (op) {
    case graph::Op::Abs: base = "fabs"; break;
    default: {
      for (const char* p = graph::op_name(op); *p; ++p)
        base += static_cast<char>(std::tolower(static_cast<unsigned char>(*p)));
    }
  }
  return precision_ == Precision::Single ? base + "f" : base;
}

std::string CPrinter::math_macro(graph::Op op) const {
  std::string upper;
  for (const char* p = graph::op_name(op); *p; ++p)
    upper += static_cast<char>(std::toupper(static_cast<unsigned char>(*p)));
  if (op == graph::Op::Abs) upper = "FABS";
  return macro(upper);
}

std::string CPrinter::math_preamble(const std::vector<graph::Op>& ops) const {
  std::set<graph::Op> used(ops.begin(), ops.end());
  std::string out =
      "/* Math functions. Define these macros before compiling to use your own\n"
      "   implementations (e.g. a fast approximation on the target). */\n";
  for (graph::Op op : used) {
    if (!needs_libm(op)) continue;
    out += "#ifndef " + math_macro(op) + "\n#define " + math_macro(op) + " " + math_function(op) +
           "\n#endif\n";
  }
  if (precision_ == Precision::Single) {
    std::string decls;
    for (graph::Op op : used) {
      if (!needs_libm(op)) continue;
      const bool two = op == graph::Op::Pow || op == graph::Op::Atan2;
      decls += "float " + math_function(op) + (two ? "(float, float);\n" : "(float);\n");
    }
    if (!decls.empty())
      out += "/* The float variants are C99; C89 headers (newlib, glibc) hide them. */\n"
             "#ifdef __cplusplus\nextern \"C\" {\n#endif\n" +
             decls + "#ifdef __cplusplus\n}\n#endif\n";
  }
  return out;
}

std::string CPrinter::separate_definition() const {
  const std::string m = separate();
  return "/* Keeps the parts of a split function separate: gcc's interprocedural\n"
         "   analyses would otherwise let the callers hold values in registers across\n"
         "   the calls (slow to compile, no faster to run). Define it before compiling\n"
         "   to override. */\n"
         "#ifndef " + m + "\n"
         "#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 8\n"
         "#define " + m + " __attribute__((noipa))\n"
         "#else\n"
         "#define " + m + "\n"
         "#endif\n"
         "#endif\n";
}

std::string CPrinter::nonfinite_function() const {
  const bool single = precision_ == Precision::Single;
  const std::string r = real();
  // IEEE 754: the sign and the high exponent bits fill the most significant
  // byte; the next one holds the rest of the exponent (1 bit of binary32, 4 of
  // binary64) above the mantissa.
  const std::string next_mask = single ? "0x80" : "0xF0";
  CodeWriter out;
  out.comment("1 when v is infinite or NaN (IEEE 754: every exponent bit set), read from its bytes: under "
              "-ffinite-math-only, -ffast-math or -Ofast compilers fold tests such as v != v or 0*v != 0 to false, "
              "but not the bytes of a volatile copy. The byte order comes from 1, whose first byte is 0x3F only on "
              "a big-endian target (compilers fold that test).");
  out.line("static int " + name("nonfinite") + "(" + r + " v)");
  out.open("");
  out.line("static const " + r + " one = " + literal(1) + ";");
  out.line("volatile " + r + " copy = v;");
  out.line("const volatile unsigned char* bytes = (const volatile unsigned char*)&copy;");
  out.line("const int big_endian = *(const unsigned char*)&one == 0x3F;");
  out.line("const unsigned char high = bytes[big_endian ? 0 : (int)sizeof(" + r + ") - 1];");
  out.line("const unsigned char next = bytes[big_endian ? 1 : (int)sizeof(" + r + ") - 2];");
  out.line("return (high & 0x7F) == 0x7F && (next & " + next_mask + ") == " + next_mask + ";");
  out.close();
  return out.str();
}

namespace {

// items joined by separator, with a line break and `indent` spaces whenever
// a line would pass 100 columns (compilers stop tracking columns on very
// long lines); the first line starts at `column`.
std::string wrapped(const std::vector<std::string>& items, const std::string& separator, std::size_t column,
                    std::size_t indent) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) {
      if (column + separator.size() + items[i].size() > 100) {
        out += separator.substr(0, separator.size() - 1) + "\n" + std::string(indent, ' ');
        column = indent;
      } else {
        out += separator;
        column += separator.size();
      }
    }
    out += items[i];
    column += items[i].size();
  }
  return out;
}

}  // namespace

std::string CPrinter::nonfinite_condition(const std::vector<std::string>& values) const {
  const std::string test = name("nonfinite");
  if (values.size() == 1) return test + "(" + values[0] + ")";
  std::vector<std::string> each;
  for (const std::string& v : values) each.push_back(test + "(" + v + ")");
  // "if (" and the test's name come first on the line; the tests of the
  // values line up inside their parenthesis
  return test + "(" + wrapped(values, " + ", test.size() + 5, 4) + ") &&\n    (" + wrapped(each, " || ", 5, 5) +
         ")";
}

}  // namespace irkgen::codegen
