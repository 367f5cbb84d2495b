// The --output argument and the assignment of output points to steps at
// generation time (codegen/outputs/continuous_output.h), and the requests the
// generator refuses.
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "codegen/integrator/integrator.h"
#include "codegen/outputs/continuous_output.h"
#include "model/model.h"
#include "model/parser.h"

namespace irkgen::codegen {
namespace {

TEST(OutputRequest, CountAndTimes) {
  const OutputRequest n = parse_output_request("pos:1000");
  EXPECT_EQ(n.group, "pos");
  EXPECT_EQ(n.count, 1000);
  EXPECT_TRUE(n.times.empty());
  const OutputRequest t = parse_output_request("speed:0.01,0.5,1e0");
  EXPECT_EQ(t.count, 0);
  ASSERT_EQ(t.times.size(), 3u);
  EXPECT_EQ(t.times[1], 0.5L);
  const OutputRequest one = parse_output_request("a:1.0");
  EXPECT_EQ(one.count, 0);
  EXPECT_EQ(one.times.size(), 1u);
  EXPECT_EQ(parse_output_request("a:1").count, 1);
}

std::string rejection(const std::string& text) {
  try {
    parse_output_request(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(OutputRequest, MalformedArgumentsSayWhy) {
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"pos", "no ':' after the group name"},
      {":10", "'' is not a group name"},
      {"1x:10", "'1x' is not a group name"},
      {"pos:", "no points after ':'"},
      {"pos:0", "between 1 and 1000000"},
      {"pos:1000001", "between 1 and 1000000"},
      {"pos:99999999999999999999999", "between 1 and 1000000"},
      {"pos:-1", "'-1' is not a positive time"},
      {"pos:0.0", "'0.0' is not a positive time"},
      {"pos:0.1,abc", "'abc' is not a positive time"},
      {"pos:0.1,,0.2", "'' is not a positive time"},
      {"pos:0.1,", "'' is not a positive time"},
      {"pos:nan", "'nan' is not a positive time"},
      {"pos:inf", "'inf' is not a positive time"},
      {"pos:0.2,0.1", "the times must increase ('0.1' does not)"},
      {"pos:0.1,0.1", "the times must increase"},
  };
  for (const auto& c : cases) {
    const std::string m = rejection(c.text);
    EXPECT_NE(m.find(c.message), std::string::npos) << c.text << ": " << m;
    EXPECT_NE(m.find(std::string("--output '") + c.text + "'"), std::string::npos) << m;
  }
}

std::vector<OutputPoint> points(const std::string& text, long double horizon, long steps) {
  return assign_points(parse_output_request(text), horizon, steps);
}

TEST(OutputPoints, EquidistantGridMoreAndFewerPointsThanSteps) {
  // 7 points in 5 steps: t_j = j/7, step n holds (n/5, (n+1)/5].
  const auto more = points("y:7", 1, 5);
  ASSERT_EQ(more.size(), 7u);
  const long steps[] = {0, 1, 2, 2, 3, 4, 4};
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_EQ(more[j].step, steps[j]) << j;
    EXPECT_NEAR(static_cast<double>(more[j].tau), 5.0 * (j + 1) / 7 - steps[j], 1e-15) << j;
    EXPECT_EQ(more[j].end, j == 6);
  }
  // 3 points in 6 steps: at the ends of steps 1, 3, 5 exactly.
  const auto fewer = points("y:3", 0.3L, 6);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(fewer[j].step, static_cast<long>(2 * j + 1));
    EXPECT_TRUE(fewer[j].end);
  }
  const auto one = points("y:1", 1, 4);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].step, 3);
  EXPECT_TRUE(one[0].end);
}

TEST(OutputPoints, GivenTimesAtBoundariesAreStepEnds) {
  // 0.3 * 100 steps is 30 up to rounding: the end of step 29.
  const auto p = points("y:0.05,0.3,1", 1, 100);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].step, 4);
  EXPECT_TRUE(p[0].end);
  EXPECT_EQ(p[1].step, 29);
  EXPECT_TRUE(p[1].end);
  EXPECT_EQ(p[2].step, 99);
  EXPECT_TRUE(p[2].end);
  const auto inside = points("y:0.0125", 0.1L, 4);
  EXPECT_EQ(inside[0].step, 0);
  EXPECT_FALSE(inside[0].end);
  EXPECT_NEAR(static_cast<double>(inside[0].tau), 0.5, 1e-15);
}

TEST(OutputPoints, TimeBeyondTheHorizonIsRefused) {
  try {
    points("y:0.05,0.2", 0.1L, 4);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--output 'y:0.05,0.2': time 0.2 is beyond the horizon 0.1 (--horizon)"),
              std::string::npos)
        << e.what();
  }
}

std::string generation_error(const std::string& model_text, Options o) {
  model::Model m = model::check(model::parse("m.irk", model_text));
  try {
    generate(m, o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "accepted";
}

TEST(OutputRequest, GeneratorRefusesWhatTheModelCannotServe) {
  const std::string model = "state x\nder(x) = -x\noutput a = x\noutput b = der(x)\n";
  Options o;
  o.outputs = {parse_output_request("c:3")};
  EXPECT_NE(generation_error(model, o).find("--output 'c:3': the model has no output group 'c' (its groups: a, b)"),
            std::string::npos);
  o.outputs = {parse_output_request("a:3"), parse_output_request("a:0.05")};
  EXPECT_NE(generation_error(model, o).find("--output 'a:0.05': the group 'a' is requested twice"), std::string::npos);
  o.outputs = {parse_output_request("b:3")};
  o.method = "erk4";
  EXPECT_NE(generation_error(model, o).find("continuous output needs an implicit method"), std::string::npos);
  o.method = "gl4";
  o.outputs = {parse_output_request("a:0.5")};
  EXPECT_NE(generation_error(model, o).find("is beyond the horizon"), std::string::npos);
  o.outputs = {parse_output_request("a:3"), parse_output_request("b:0.05,0.1")};
  EXPECT_EQ(generation_error(model, o), "accepted");
}

}  // namespace
}  // namespace irkgen::codegen
