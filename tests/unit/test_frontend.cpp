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
    // Arrays and loops.
    {"size not constant", "state x\nstate y[x]\nder(x) = 1\n", 2, 9, "the size of 'y' must be a constant integer"},
    {"size not an integer", "state x[2.5]\n", 1, 9, "the size of 'x' must be an integer, not 2.5"},
    {"size zero", "const N = 1\nstate x[N-1]\n", 2, 9, "the size of 'x' must be at least 1, not 0"},
    {"subscript out of range", "state x[3]\nfor i in 1:3\nder(x[i]) = x[i+1]\nend\n", 3, 15,
     "subscript 4 is out of range 1..3 (dimension 1 of 'x')"},
    {"subscript zero", "state x[3]\nder(x[0]) = 1\n", 2, 7, "subscript 0 is out of range 1..3"},
    {"subscript of a state", "state x[2] y\nder(y) = x[y]\nder(x[1]) = 1\nder(x[2]) = 1\n", 2, 12,
     "a subscript of 'x' must be a constant integer expression"},
    {"wrong subscript count", "state x[2, 2]\nder(x[1]) = 1\n", 2, 5, "'x' has 2 dimensions [2, 2], given 1 subscript"},
    {"array without subscripts", "state x[2]\nder(x[1]) = x\n", 2, 13, "'x' is an array of shape [2]: give its subscripts, as in x[1]"},
    {"subscripts on a scalar", "state x\nder(x) = x[1]\n", 2, 10, "'x' is not an array and takes no subscripts"},
    {"equation missing for an element", "state x[2]\nder(x[1]) = 1\n", 1, 7, "no equation determines der(x[2])"},
    {"loop variable shadows", "const i = 2\nstate x[2]\nfor i in 1:2\nder(x[i]) = 1\nend\n", 3, 5,
     "the loop variable 'i' shadows the name declared at 1:7"},
    {"nested loop variable shadows", "state x[2]\nfor i in 1:2\nfor i in 1:2\nend\nder(x[i]) = 1\nend\n", 3, 5,
     "the loop variable 'i' shadows"},
    {"reserved loop variable", "state x\nfor t in 1:2\nend\nder(x) = 1\n", 2, 5, "'t' is a reserved word"},
    {"range not constant", "state x\nfor i in 1:x\nend\nder(x) = 1\n", 2, 12, "the last value of a range must be a constant"},
    {"range without colon", "state x\nfor i in 1 2\nend\n", 2, 12, "expected ':' in the range first:last"},
    {"for without in", "state x\nfor i 1:2\nend\n", 2, 7, "expected 'in' after the loop variable"},
    {"for without end", "state x\nfor i in 1:2\nder(x) = 1\n", 2, 1, "this 'for' has no 'end'"},
    {"end without for", "state x\nder(x) = 1\nend\n", 3, 1, "'end' without a 'for'"},
    {"declaration in a loop", "for i in 1:2\nstate x\nend\n", 2, 1, "declarations cannot be inside a 'for'"},
    {"output in a loop", "state x\nder(x) = 1\nfor i in 1:2\noutput y = x\nend\n", 4, 1,
     "output groups (use {value for i in first:last} in the group) cannot be inside a 'for'"},
    {"loop-local let used after the loop", "state x\nfor i in 1:2\nlet a = i\nend\nder(x) = a\n", 5, 10,
     "'a' is used before its declaration at 3:5"},
    {"equation repeated by a loop", "state x\nfor i in 1:2\nder(x) = i\nend\n", 3, 1, "der(x) is already determined"},
    {"let element twice", "state x\nlet a[1] = 1\nlet a[1] = 2\nder(x) = a[1]\n", 3, 5, "a[1] is already defined"},
    {"let element not defined", "state x\nlet a[1] = 1\nder(x) = a[2]\n", 3, 10, "a[2] is not defined (yet)"},
    {"let element rank", "state x\nlet a[1] = 1\nlet a[1, 2] = 2\nder(x) = 1\n", 3, 5, "'a' has 1 subscript"},
    {"sum without range", "state x\nder(x) = sum(x)\n", 2, 10, "sum() takes a term and a range"},
    {"sum with two terms", "state x\nder(x) = sum(x for i in 1:2, x)\n", 2, 10, "sum() takes one term"},
    {"comprehension outside an output", "state x\nder(x) = 1\nlet a = {x for i in 1:2}\n", 3, 9,
     "expected an expression, found '{'"},
    {"comprehension without for", "state x\nder(x) = 1\noutput y = {x}\n", 3, 14, "expected 'for' in {value for"},
    {"unclosed subscripts", "state x[2\n", 1, 10, "expected ']' to close the subscripts"},
    {"unroll limit", "state x\nlet a = sum(x for i in 1:1000000)\nder(x) = a\n", 2, 19, "unroll to more than 200000"},
    {"nested unroll limit", "state x\nfor i in 1:1000\nfor j in 1:1000\nend\nend\nder(x) = 1\n", 3, 5,
     "unroll to more than 200000"},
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

irkgen::model::Model checked(const std::string& text, const irkgen::model::ConstOverrides& overrides = {}) {
  return irkgen::model::check(irkgen::model::parse("m.irk", text), overrides);
}

TEST(Arrays, DeclarationsAreRowMajorAndLoopsUnroll) {
  const auto m = checked("const N = 3\nstate p[2, N]\ncontrol u[2]\nfor i in 1:2\nfor j in 1:N\n"
                         "der(p[i, j]) = u[i]*j\nend\nend\n");
  ASSERT_EQ(m.nx(), 6);
  const char* names[] = {"p[1,1]", "p[1,2]", "p[1,3]", "p[2,1]", "p[2,2]", "p[2,3]"};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m.states[static_cast<std::size_t>(i)].name, names[i]);
  EXPECT_EQ(m.controls[1].name, "u[2]");
  ASSERT_EQ(m.equations.size(), 6u);
  EXPECT_EQ(m.equations[4].explicit_state, 4);  // p[2,2], the fifth equation
}

TEST(Arrays, SumAddsInOrderLikeTheWrittenSum) {
  const auto a = checked("state x[3]\nlet s = sum(x[i]^2 for i in 1:3)\nfor i in 1:3\nder(x[i]) = s\nend\n");
  const auto b = checked("state x[3]\nlet s = x[1]^2 + x[2]^2 + x[3]^2\nfor i in 1:3\nder(x[i]) = s\nend\n");
  EXPECT_EQ(a.graph.size(), b.graph.size());
  EXPECT_EQ(a.equations[0].value, b.equations[0].value);
  const auto empty = checked("state x\nder(x) = sum(x for i in 1:0)\n");
  ASSERT_TRUE(empty.graph.is_constant(empty.equations[0].value));
  EXPECT_EQ(empty.graph.node(empty.equations[0].value).value, 0);
}

TEST(Arrays, OutputGroupsTakeArraysAndComprehensions) {
  auto m = checked("state x[2, 2]\nfor i in 1:2\nfor j in 1:2\nder(x[i, j]) = 1\nend\nend\n"
                         "output all = x, {x[j, i] for i in 1:2, j in 1:2}\n");
  ASSERT_EQ(m.outputs[0].values.size(), 8u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(m.outputs[0].values[static_cast<std::size_t>(k)], m.graph.input(irkgen::graph::InputKind::State, k));
  // the comprehension's first iterator is the outer one: x[1,1], x[2,1], x[1,2], x[2,2]
  const int transposed[] = {0, 2, 1, 3};
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(m.outputs[0].values[static_cast<std::size_t>(4 + k)],
              m.graph.input(irkgen::graph::InputKind::State, transposed[k]));
}

TEST(Arrays, ConstOverridesReplaceSizes) {
  const std::string text = "const N = 2\nstate x[N]\nfor i in 1:N\nder(x[i]) = -x[i]\nend\n";
  EXPECT_EQ(checked(text).nx(), 2);
  EXPECT_EQ(checked(text, {{"N", 5}}).nx(), 5);
  EXPECT_THROW(checked(text, {{"M", 5}}), std::invalid_argument);
}

TEST(Arrays, ChainHasSixNMinusNineStates) {
  for (int n : {3, 4, 5, 6, 7}) {
    const auto m = irkgen::model::load(std::string(IRKGEN_MODELS) + "/chain.irk", {{"N", n}});
    EXPECT_EQ(m.nx(), 6 * n - 9) << "N = " << n;
    EXPECT_EQ(m.nu(), 3);
  }
}

TEST(Frontend, DefaultModelNameIsTheFileStem) {
  const auto m = irkgen::model::check(irkgen::model::parse("dir/my-model.irk", "state x\nder(x) = 1\n"));
  EXPECT_EQ(m.name, "my_model");
}

}  // namespace
