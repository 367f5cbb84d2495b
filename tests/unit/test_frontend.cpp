// The model front end: every malformed model gets its message at the right
// line and column; the shipped models load.
#include <gtest/gtest.h>

#include <string>

#include "model/model.h"
#include "model/parser.h"

namespace {

using irkgen::model::ModelError;

struct Malformed {
  const char* name;
  std::string text;
  int line, col;
  const char* message;  // a substring of the message
};

std::string check_text(const std::string& text) {
  irkgen::model::check(irkgen::model::parse("m.irk", text));
  return "";
}

const Malformed kMalformed[] = {
    {"empty file", "", 1, 1, "declares no state"},
    {"only comments", "# nothing\n\n", 1, 1, "declares no state"},
    {"unknown name", "state x\nder(x) = y\n", 2, 10, "unknown name 'y'"},
    {"use before declaration", "state x\nder(x) = k\nconst k = 2\n", 2, 10, "used before its declaration at 3:7"},
    {"duplicate name", "state x y x\nder(x) = 1\nder(y) = 1\n", 1, 11, "duplicate name 'x' (first declared at 1:7)"},
    {"duplicate across kinds", "state x\ncontrol x\nder(x) = 1\n", 2, 9, "duplicate name 'x'"},
    {"wrong argument count", "state x\nder(x) = sin(x, x)\n", 2, 10, "sin() takes 1 argument, got 2"},
    {"atan2 arity", "state x\nder(x) = atan2(x)\n", 2, 10, "atan2() takes 2 arguments, got 1"},
    {"unknown function", "state x\nder(x) = foo(x)\n", 2, 10, "unknown function 'foo'"},
    {"der of control", "state x\ncontrol u\nder(u) = x\n", 3, 5, "der() of 'u', which is not a state"},
    {"der of expression", "state x\nder(x + 1) = x\n", 2, 5, "der() takes a state name"},
    {"der der", "state x\nder(der(x)) = x\n", 2, 5, "der(der(...)) is not allowed"},
    {"missing equation", "state x y\nder(x) = y\n", 1, 9, "no equation determines der(y)"},
    {"duplicate equation", "state x\nder(x) = 1\nder(x) = 2\n", 3, 1, "der(x) is already determined by the equation at 2:1"},
    {"constant division by zero", "state x\nconst z = 0\nder(x) = x/z\n", 3, 11, "division by zero"},
    {"folded division by zero", "state x\nder(x) = x/(x - x)\n", 2, 11, "division by zero"},
    {"non-finite constant", "state x\nconst c = log(0)\nder(x) = c*x\n", 2, 11, "non-finite constant"},
    {"const of a state", "state x\nconst c = 2*x\nder(x) = c\n", 2, 11, "is not a constant expression"},
    {"circular let", "state x\nlet a = b\nlet b = a\nder(x) = a\n", 2, 9, "'b' is used before its declaration at 3:5"},
    {"self-referencing let", "state x\nlet a = a + 1\nder(x) = a\n", 2, 9, "used in its own definition"},
    {"reserved word as name", "state t\nder(t) = 1\n", 1, 7, "'t' is a reserved word"},
    {"function name as name", "state sin\nder(sin) = 1\n", 1, 7, "reserved word"},
    {"keyword as name", "state x\nlet let = 1\nder(x) = 1\n", 2, 5, "'let' is a reserved word"},
    {"missing right-hand side", "state x\nder(x) =\n", 2, 9, "expected an expression, found end of line"},
    {"missing equals", "state x\nder(x) x\n", 2, 8, "expected '=' in an equation, found 'x'"},
    {"unbalanced parenthesis", "state x\nder(x) = (x + 1\n", 2, 16, "expected ')'"},
    {"extra token", "state x\nder(x) = x x\n", 2, 12, "expected end of line, found 'x'"},
    {"binary garbage", std::string("state x\n\x01\x02\n", 11), 2, 1, "unexpected control character"},
    {"non-ASCII name", "state x\nder(x) = \xc3\xa9\n", 2, 10, "non-ASCII character"},
    {"stray character", "state x\nder(x) = x $ 1\n", 2, 12, "unexpected character '$'"},
    {"malformed number", "state x\nder(x) = 1e+\n", 2, 10, "malformed number '1e+': exponent has no digits"},
    {"number followed by letters", "state x\nder(x) = 12abc\n", 2, 10, "malformed number '12a...'"},
    {"huge number", "state x\nder(x) = 1e999*x\n", 2, 10, "too large"},
    {"overflowing constant", "state x\nconst c = 1e300*1e300\nder(x) = c*x\n", 2, 16, "non-finite constant"},
    {"function used as a value", "state x\nder(x) = sin\n", 2, 10, "'sin' is a function"},
    {"name used as a function", "state x\nder(x) = x(1)\n", 2, 10, "'x' is not a function"},
    {"algebraic equation without algebraic state", "state x\nder(x) = 1\n0 = x - 1\n", 3, 1,
     "more algebraic equations than algebraic states: 1 algebraic equations (with no der()) for 0"},
    {"algebraic state without equation", "state x\nalgebraic z\nder(x) = 1\n", 2, 11,
     "fewer algebraic equations than algebraic states"},
    {"more algebraic equations than unknowns", "state x\nalgebraic z\nder(x) = z\n0 = z - 1\n0 = z + x\n", 5, 1,
     "more algebraic equations than algebraic states: 2 algebraic equations"},
    {"fewer algebraic equations than unknowns", "state x\nalgebraic z w\nder(x) = z\n0 = z - w\n", 2, 13,
     "fewer algebraic equations than algebraic states"},
    {"more differential equations than states", "state x\nder(x) = 1\n2*der(x) = 2\n", 3, 1,
     "more differential equations than states: 2 differential equations"},
    {"algebraic state inside der", "state x\nalgebraic z\nder(x) = z\nder(z) = 1\n", 4, 5,
     "der() of the algebraic state 'z'"},
    {"der in a let", "state x\nlet a = der(x)\nder(x) = a\n", 2, 9, "may only appear in equations"},
    {"index 3 pendulum", "state px py vx vy\nalgebraic lambda\nder(px) = vx\nder(py) = vy\n"
     "der(vx) = -lambda*px\nder(vy) = -lambda*py - 9.81\n0 = px^2 + py^2 - 1\n", 2, 11,
     "not index 1: lambda appears in no algebraic equations, so d g/d z is structurally singular; reduce the index"},
    {"algebraic states one equation short", "state x\nalgebraic a b\nder(x) = a + b\n0 = a + b - x\n0 = x - 1\n", 4, 1,
     "a, b appear only in the equation at 4:1 (1 for 2 unknowns) among the algebraic equations"},
    {"singular mass matrix", "state x y w\nder(x) + der(y) + der(w) = 1\n2*der(x) = y\n3*der(x) = w\n", 2, 1,
     "der(y), der(w) appear only in the equation at 2:1 (1 for 2 unknowns) among the differential equations, so d "
     "f/d der(x) is structurally singular"},
    {"der cancelling out", "state x\nder(x) = 1 + der(x)\n", 1, 7, "not index 1: der(x) appears in no differential"},
    {"output of an unknown name", "state x\nder(x) = 1\noutput y = x, v\n", 3, 15, "unknown name 'v'"},
    {"output group used as a value", "state x\noutput y = x\nder(x) = y\n", 3, 10,
     "'y' is an output group (declared at 2:8), not a value"},
    {"output group named like a state", "state x\nder(x) = 1\noutput x = 2*x\n", 3, 8,
     "duplicate name 'x' (first declared at 1:7)"},
    {"output group twice", "state x\nder(x) = 1\noutput y = x\noutput y = 2*x\n", 4, 8, "duplicate name 'y'"},
    {"output of der() of an algebraic state", "state x\nalgebraic z\nder(x) = z\n0 = z - x\noutput y = der(z)\n", 5,
     16, "der() of the algebraic state 'z'"},
    {"output without values", "state x\nder(x) = 1\noutput y =\n", 3, 11, "expected an expression, found end of line"},
    {"output does not determine der()", "state x w\nder(x) = 1\noutput y = der(w)\n", 1, 9,
     "no equation determines der(w)"},
    {"der with two arguments", "state x\nder(x, x) = 1\n", 2, 1, "der() takes exactly one argument, got 2"},
    {"der without argument", "state x\nder(x) = der()\n", 2, 10, "der() takes exactly one argument, got 0"},
    {"number too large for double", "state x\nder(x) = 1e400*x\n", 2, 10, "too large for double precision"},
    {"model without a name", "model\nstate x\nder(x) = 1\n", 1, 6, "expected a model name after 'model'"},
    {"const without equals", "state x\nconst k 2\nder(x) = k\n", 2, 9, "expected '=', found"},
    {"let without a name", "state x\nlet = 2\nder(x) = x\n", 2, 5, "expected a name after 'let'"},
    {"unclosed argument list", "state x\nder(x) = sin(x\n", 2, 15, "expected ')' to close the argument list"},
    {"output group without a name", "state x\nder(x) = 1\noutput = x\n", 3, 8, "expected an output group name"},
    {"number in a declaration list", "state x, 1\nder(x) = 1\n", 1, 10, "expected a name, found"},
    {"model name twice", "model a\nmodel b\nstate x\nder(x) = 1\n", 2, 7, "model name is given twice"},
    {"declaration without names", "state\n", 1, 6, "expected a name after 'state'"},
    {"deep nesting", std::string("state x\nder(x) = ") + std::string(300, '(') + "x" + std::string(300, ')') + "\n", 2,
     266, "nested too deeply"},
    {"very long line", "state x\nder(x) = x" + [] {
       std::string s;
       for (int i = 0; i < 2500; ++i) s += " + x";
       return s;
     }() + "\n",
     2, 8008, "expression too long"},  // at the 2000th plus sign
    {"too many states", "state" + [] {
       std::string s;
       for (int i = 0; i < 10000; ++i) s += " x" + std::to_string(i);
       return s;
     }() + "\n",
     1, 23473, "too many symbols"},  // at the 4097th name, x4096
    {"name too long", "state " + std::string(64, 'a') + "\n", 1, 7, "name longer than 63 characters"},
};

class MalformedModel : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedModel, ReportsMessageAndPosition) {
  const Malformed& m = GetParam();
  try {
    check_text(m.text);
    FAIL() << "accepted: " << m.name;
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(m.message), std::string::npos) << e.formatted();
    EXPECT_EQ(e.loc().line, m.line) << e.formatted();
    EXPECT_EQ(e.loc().col, m.col) << e.formatted();
    EXPECT_EQ(e.formatted().rfind("m.irk:" + std::to_string(m.line) + ":" + std::to_string(m.col) + ": error: ", 0), 0u);
  }
}

std::string test_name(const ::testing::TestParamInfo<Malformed>& info) {
  std::string n;
  for (const char* p = info.param.name; *p; ++p) n += std::isalnum(static_cast<unsigned char>(*p)) ? *p : '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Table, MalformedModel, ::testing::ValuesIn(kMalformed), test_name);

TEST(Frontend, MissingFileIsAnErrorAtFirstLine) {
  try {
    irkgen::model::load("/nonexistent/model.irk");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_EQ(e.formatted(), "/nonexistent/model.irk:1:1: error: cannot read the model file");
  }
}

TEST(Frontend, ShippedModelsLoad) {
  const auto crane = irkgen::model::load(std::string(IRKGEN_MODELS) + "/crane.irk");
  EXPECT_EQ(crane.name, "crane");
  EXPECT_EQ(crane.nx(), 8);
  EXPECT_EQ(crane.nu(), 2);
  EXPECT_EQ(crane.np(), 0);
  const auto kite = irkgen::model::load(std::string(IRKGEN_MODELS) + "/powerkite.irk");
  EXPECT_EQ(kite.nx(), 10);
  EXPECT_EQ(kite.nu(), 3);
  const auto vdp = irkgen::model::load(std::string(IRKGEN_MODELS) + "/vanderpol.irk");
  EXPECT_EQ(vdp.nx(), 2);
}

TEST(Frontend, PrecedenceOfPowerAndUnaryMinus) {
  // -x^2 is -(x^2) and 2^3^2 is 2^(3^2) = 512.
  const auto m = irkgen::model::check(irkgen::model::parse("m.irk", "state x\nconst c = -2^3^2\nder(x) = c\n"));
  ASSERT_TRUE(m.graph.is_constant(m.equations[0].value));
  EXPECT_EQ(m.graph.node(m.equations[0].value).value, -512);
}

TEST(Frontend, DefaultModelNameIsTheFileStem) {
  const auto m = irkgen::model::check(irkgen::model::parse("dir/my-model.irk", "state x\nder(x) = 1\n"));
  EXPECT_EQ(m.name, "my_model");
}

}  // namespace
