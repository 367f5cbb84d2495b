// Constants the generated code would contain must be finite in its precision
// (codegen/integrator/constant_check.h): what differentiation folds to NaN or infinity,
// and what only overflows a float, is refused at the equation or output group
// it comes from instead of printing `nan` or `inff` into the C source.
#include <string>

#include <gtest/gtest.h>

#include "codegen/integrator/integrator.h"
#include "model/model.h"
#include "model/parser.h"

namespace irkgen::codegen {
namespace {

struct Refusal {
  std::string message;  // empty when generated
  model::SourceLoc loc;
};

Refusal generate_text(const std::string& text, Precision precision, const std::string& output = "") {
  model::Model m = model::check(model::parse("m.irk", text));
  Options o;
  o.precision = precision;
  if (!output.empty()) o.outputs.push_back(parse_output_request(output));
  try {
    generate(m, o);
  } catch (const model::ModelError& e) {
    return {e.what(), e.loc()};
  }
  return {};
}

TEST(ConstantCheck, DerivativeFoldingToNaNIsRefusedAtItsEquation) {
  // d/dx 0^x = 0^x log(0) = 0 * -inf: the generator fuzzer's finding.
  const Refusal r = generate_text("state x, y\nder(y) = x\nder(x) = 0^x + y\n", Precision::Double);
  EXPECT_NE(r.message.find("the derivative of this expression with respect to x contains the non-finite "
                           "constant nan"),
            std::string::npos)
      << r.message;
  EXPECT_EQ(r.loc.line, 3);
  EXPECT_EQ(r.loc.col, 1);
}

TEST(ConstantCheck, InfiniteDerivativeNamesItsColumn) {
  // d/du 0^(u^2) = 0^(u^2) log(0) 2u: -inf times the varying 2u.
  const Refusal r = generate_text("state x\ncontrol u\nder(x) = x + 0^(u*u)\n", Precision::Single);
  EXPECT_NE(r.message.find("with respect to u contains the non-finite constant -inf"), std::string::npos)
      << r.message;
}

TEST(ConstantCheck, FloatOverflowIsRefusedInSinglePrecisionOnly) {
  const std::string text = "state x\nder(x) = 1e39*x\n";
  const Refusal single = generate_text(text, Precision::Single);
  EXPECT_NE(single.message.find("the constant 1e+39, beyond the range of single precision"), std::string::npos)
      << single.message;
  EXPECT_EQ(generate_text(text, Precision::Double).message, "");
}

TEST(ConstantCheck, LongDoubleConstantBeyondDoubleIsRefused) {
  // The front end folds in long double: 1/(1e-300 1e-300) = 1e600 is finite there.
  const Refusal r = generate_text("state x\nder(x) = x/(1e-300*1e-300)\n", Precision::Double);
  EXPECT_NE(r.message.find("the constant 1e+600, beyond the range of double precision"), std::string::npos)
      << r.message;
}

TEST(ConstantCheck, OutputGroupDerivativeIsRefusedAtTheGroup) {
  const std::string text = "state x\nder(x) = -x\noutput bad = 0^x\n";
  EXPECT_EQ(generate_text(text, Precision::Double).message, "");  // a group not asked for is not generated
  const Refusal r = generate_text(text, Precision::Double, "bad:2");
  EXPECT_NE(r.message.find("with respect to x contains the non-finite constant nan"), std::string::npos) << r.message;
  EXPECT_EQ(r.loc.line, 3);
}

}  // namespace
}  // namespace irkgen::codegen
