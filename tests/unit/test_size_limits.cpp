// Size limits (codegen/budget/size_estimate.h): the estimate of the generated source
// is within a factor of 1.5 of what is generated, and generation above
// --max-unknowns or --max-code-kb refuses with the figure, the cheapest
// change that fits and the option that raises the limit.
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "codegen/integrator/integrator.h"
#include "model/model.h"
#include "model/parser.h"
#include "support/dense_model.h"

namespace irkgen::codegen {
namespace {

std::string refusal(model::Model& m, const Options& o) {
  try {
    generate(m, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "generated";
}

struct Case {
  std::string model;  // a file in models/ or tests/models, or "dense N"
  std::string method;
  Sensitivities sens;
  std::string output;  // a --output argument, or empty
  LinearSolver solver = LinearSolver::Lu;
};

model::Model load(const std::string& name) {
  if (name.rfind("dense ", 0) == 0) return model::check(model::parse("dense.irk", dense_model(std::stoi(name.substr(6)))));
  const std::string dir = name.rfind("test:", 0) == 0 ? IRKGEN_TEST_MODELS : IRKGEN_MODELS;
  return model::load(dir + "/" + (name.rfind("test:", 0) == 0 ? name.substr(5) : name) + ".irk");
}

TEST(SizeEstimate, WithinAFactorOfOneAndAHalfOfTheGeneratedSource) {
  std::vector<Case> cases;
  for (const char* m : {"crane", "powerkite", "vanderpol", "pendulum", "kite_dae", "test:smooth", "test:mass_matrix",
                        "test:fully_implicit", "dense 8"})
    for (const char* method : {"erk4", "gl2", "gl4", "gl8", "radau5"})
      for (Sensitivities sens : {Sensitivities::IftR, Sensitivities::None}) cases.push_back({m, method, sens, ""});
  cases.push_back({"kite_dae", "gl4", Sensitivities::IftR, "position:1000"});
  cases.push_back({"crane", "radau5", Sensitivities::IftR, "rates:0.01,0.05,0.1"});
  cases.push_back({"dense 20", "gl4", Sensitivities::IftR, ""});
  cases.push_back({"crane", "gl4", Sensitivities::IftR, "", LinearSolver::Qr});
  cases.push_back({"kite_dae", "radau5", Sensitivities::IftR, "", LinearSolver::Qr});
  cases.push_back({"dense 20", "gl4", Sensitivities::IftR, "", LinearSolver::Qr});
  for (Sensitivities sens : {Sensitivities::Ift, Sensitivities::IndAd, Sensitivities::Fd}) {
    cases.push_back({"crane", "gl4", sens, ""});
    cases.push_back({"pendulum", "radau5", sens, "forces:4"});
    cases.push_back({"dense 20", "gl4", sens, ""});
  }
  int checked = 0;
  for (const Case& c : cases) {
    model::Model m = load(c.model);
    if (c.method == "erk4" && !m.is_ode()) continue;
    Options o;
    o.method = c.method;
    o.sens = c.sens;
    o.linear_solver = c.solver;
    o.steps = 5;
    if (!c.output.empty()) o.outputs.push_back(parse_output_request(c.output));
    o.max_code_kb = 1L << 30;
    const GeneratedIntegrator g = generate(m, o);
    const long actual = static_cast<long>(g.header.text.size() + g.source.text.size());
    const double ratio = static_cast<double>(g.budget.code.source_bytes) / static_cast<double>(actual);
    EXPECT_LE(ratio, 1.5) << c.model << " " << c.method << " " << to_string(c.sens) << " " << c.output;
    EXPECT_GE(ratio, 1 / 1.5) << c.model << " " << c.method << " " << to_string(c.sens) << " " << c.output;
    ++checked;
  }
  EXPECT_GT(checked, 80);
}

TEST(SizeLimits, TooManyUnknownsIsRefusedBeforeAnyAnalysis) {
  // 4096 states (the front end's limit) with gl8: 16384 unknowns per step.
  model::Model m = model::check(model::parse("big.irk", [] {
    std::string text = "state";
    for (int i = 0; i < 4096; ++i) text += " x" + std::to_string(i);
    text += "\n";
    for (int i = 0; i < 4096; ++i) text += "der(x" + std::to_string(i) + ") = -x" + std::to_string(i) + "\n";
    return text;
  }()));
  Options o;
  o.method = "gl8";
  EXPECT_EQ(refusal(m, o),
            "gl8 on this model has 4 stages x 4096 states = 16384 unknowns per step, more than 4 times the limit of "
            "60 on the largest block of the Newton matrix factorised at run time, so it is refused before any "
            "analysis: fully unrolled code grows with the cube of a block's unknowns. Use a method with fewer "
            "stages, or raise the limit with --max-unknowns 16384");
  o.method = "esdirk4";  // blocks of one stage
  EXPECT_EQ(refusal(m, o),
            "esdirk4 on this model has 4096 states = 4096 unknowns per stage, more than 4 times the limit of 60 on "
            "the largest block of the Newton matrix factorised at run time, so it is refused before any analysis: "
            "fully unrolled code grows with the cube of a block's unknowns. Its blocks are one stage's: raise the "
            "limit with --max-unknowns 4096");
}

// The limit counts what is factorised at run time: the chain of 5 masses
// (21 states) with radau5 has 63 stage unknowns, but its end's position is
// a block of its own, its other positions are eliminated (der(q) = v) and
// its run-time block is 3 stages x 9 velocities.
TEST(SizeLimits, TheLimitCountsTheLargestRunTimeBlock) {
  model::Model m = model::load(std::string(IRKGEN_MODELS) + "/chain.irk", {{"N", 5}});
  Options o;
  o.method = "radau5";
  EXPECT_EQ(refusal(m, o), "generated");
  o.max_unknowns = 26;
  EXPECT_EQ(refusal(m, o),
            "radau5 on this model factorises a block of 27 unknowns at run time (the largest diagonal block of the "
            "Newton matrix after structure analysis), above the limit of 26: fully unrolled code grows with the cube "
            "of a block's unknowns. Use a method with fewer stages, or raise the limit with --max-unknowns 27");
  o.structure = Structure::None;  // positions and velocities whole: 3 stages x 18
  o.max_unknowns = 53;
  EXPECT_NE(refusal(m, o).find("factorises a block of 54 unknowns at run time"), std::string::npos) << refusal(m, o);
  o.structure = Structure::Eliminate;
  o.method = "esdirk4";  // one stage's 9 velocities
  o.max_unknowns = 9;
  EXPECT_EQ(refusal(m, o), "generated");
  o.max_unknowns = 8;
  EXPECT_NE(refusal(m, o).find("factorises a block of 9 unknowns at run time"), std::string::npos) << refusal(m, o);
}

TEST(SizeLimits, DefaultsAcceptEveryShippedModelWithEveryMethod) {
  for (const char* name : {"crane", "powerkite", "vanderpol", "pendulum", "kite_dae"})
    for (const char* method : {"gl2", "gl4", "gl6", "gl8", "radau1", "radau3", "radau5", "sdirk2", "esdirk3", "esdirk4"}) {
      model::Model m = load(name);
      Options o;
      o.method = method;
      EXPECT_EQ(refusal(m, o), "generated") << name << " " << method;
    }
}

TEST(SizeLimits, UnknownsAtTheLimitPassAndTheCodeSizeLimitDecides) {
  model::Model m = load("dense 30");  // gl4: 60 unknowns, the default limit
  Options o;
  o.method = "gl4";
  const std::string message = refusal(m, o);
  EXPECT_NE(message.find("the generated source would be about "), std::string::npos) << message;
  EXPECT_NE(message.find("KB, above the limit of 2048 KB"), std::string::npos) << message;
  EXPECT_NE(message.find("raise the limit with --max-code-kb "), std::string::npos) << message;
  o.method = "gl6";
  EXPECT_NE(refusal(m, o).find("factorises a block of 90 unknowns at run time"), std::string::npos);
  o.max_unknowns = 90;
  EXPECT_NE(refusal(m, o).find("--max-code-kb"), std::string::npos);
}

// The refusal names the first of fewer stages, --sens none, or both, that
// fits, and what it names does fit.
TEST(SizeLimits, TheRefusalNamesAChangeThatFits) {
  model::Model m = load("dense 8");  // gl6 about 320 KB, gl4 150, gl2 65; --sens none: 270, 115, 48
  Options o;
  o.method = "gl6";
  o.max_code_kb = 200;
  const std::string message = refusal(m, o);
  const std::string lead = "the cheapest way to fit is ";
  const std::size_t at = message.find(lead);
  ASSERT_NE(at, std::string::npos) << message;
  const std::string change = message.substr(at + lead.size(), message.find(" (about", at) - at - lead.size());
  EXPECT_EQ(change, "--method gl4") << message;  // the same family, one stage less
  o.method = "gl4";
  EXPECT_EQ(refusal(m, o), "generated");
  o.max_code_kb = 55;  // neither gl2 nor gl4 --sens none fit; gl2 --sens none does
  const std::string smaller = refusal(m, o);
  EXPECT_NE(smaller.find(lead + "--method gl2 --sens none (about "), std::string::npos) << smaller;
  o.method = "gl2";
  o.sens = Sensitivities::None;
  EXPECT_EQ(refusal(m, o), "generated");
  o.method = "gl4";
  o.max_code_kb = 30;
  EXPECT_NE(refusal(m, o).find("neither fewer stages nor --sens none fits it"), std::string::npos);
}

TEST(SizeLimits, LimitsMustBePositive) {
  model::Model m = load("vanderpol");
  Options o;
  o.max_unknowns = 0;
  EXPECT_EQ(refusal(m, o), "--max-unknowns must be positive");
  o.max_unknowns = 60;
  o.max_code_kb = 0;
  EXPECT_EQ(refusal(m, o), "--max-code-kb must be positive");
}

}  // namespace
}  // namespace irkgen::codegen
