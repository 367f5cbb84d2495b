// Continuous output (thesis chapter 5): the order of the collocation
// polynomial between the nodes (thesis Table 6.8), values on 100-point grids
// against CVODES and IDAS, output sensitivities against central
// differences, and the grid's edge cases.
#include <cmath>
#include <cstdio>

#include "scenarios.h"

namespace irkgen_test {
namespace {

struct OutputRun {
  RunResult end;
  std::vector<double> y, dy;
};

OutputRun run_output(const GeneratedIntegrator& g, const Scenario& s, bool status_may_fail = false) {
  OutputRun r;
  RunResult& e = r.end;
  e.x.assign(static_cast<std::size_t>(g.nx), 0.0);
  e.dx.assign(static_cast<std::size_t>(g.nx * g.nw()), 0.0);
  e.z.assign(static_cast<std::size_t>(g.nz), 0.0);
  e.dz.assign(static_cast<std::size_t>(g.nz * g.nw()), 0.0);
  r.y.assign(static_cast<std::size_t>(g.output_points * g.output_ny), 0.0);
  r.dy.assign(static_cast<std::size_t>(g.output_points * g.output_ny * g.nw()), 0.0);
  e.status = g.integrate_output(0.0, s.x0.data(), s.z0.data(), s.u.data(), s.p.data(), e.x.data(), e.dx.data(),
                                e.z.data(), e.dz.data(), r.y.data(), r.dy.data());
  if (!status_may_fail) {
    EXPECT_EQ(e.status, 0) << g.name;
  }
  return r;
}

OutputRun run_output(const GeneratedIntegrator& g) { return run_output(g, scenario(g.model)); }

// The group's values at the given times on a tight CVODES (explicit ODEs,
// one solve per time) or IDAS solution (one solve, interpolated).
std::vector<std::vector<double>> reference_outputs(const GeneratedIntegrator& g, const std::vector<double>& times) {
  const Scenario s = scenario(g.model);
  ReferenceOptions o;
  o.rtol = o.atol = g.residual ? 1e-12 : 1e-13;
  std::vector<DaeReferenceResult> states;
  if (g.residual) {
    IdasSolver solver(g.dae_problem(), o);
    states = solver.solve_at(0.0, times, s.x0, s.z0, s.u, s.p);
  } else {
    for (double t : times) {
      DaeReferenceResult r;
      r.x = cvodes_solve(g.problem(), 0.0, t, s.x0, s.u, s.p, o).x;
      r.xdot.assign(r.x.size(), 0.0);
      g.rhs(t, r.x.data(), s.u.data(), s.p.data(), r.xdot.data());
      r.z.assign(1, 0.0);
      states.push_back(r);
    }
  }
  std::vector<std::vector<double>> y;
  for (std::size_t j = 0; j < times.size(); ++j) {
    y.emplace_back(static_cast<std::size_t>(g.output_ny));
    g.output(times[j], states[j].xdot.data(), states[j].x.data(), states[j].z.data(), s.u.data(), s.p.data(),
             y.back().data());
  }
  return y;
}

std::vector<double> grid_times(const GeneratedIntegrator& g) {
  std::vector<double> t;
  for (int j = 0; j < g.output_points; ++j) t.push_back(g.horizon * (j + 1) / g.output_points);
  return t;
}

// max_i |y_j,i - reference_i| over the points j that `take` selects.
template <class Take>
double max_error(const GeneratedIntegrator& g, const std::vector<double>& y, Take take) {
  std::vector<double> times;
  std::vector<int> points;
  for (int j = 0; j < g.output_points; ++j)
    if (take(j)) {
      times.push_back(g.horizon * (j + 1) / g.output_points);
      points.push_back(j);
    }
  const auto ref = reference_outputs(g, times);
  double e = 0;
  for (std::size_t k = 0; k < points.size(); ++k)
    for (int i = 0; i < g.output_ny; ++i)
      e = std::fmax(e, std::fabs(y[static_cast<std::size_t>(points[k] * g.output_ny + i)] - ref[k][static_cast<std::size_t>(i)]));
  return e;
}

struct DenseCase {
  const char* method;
  int dense;  // order of the continuous output: the stages of a collocation method, the extension's of a DIRK
  int order;  // of the method
  int n;      // smallest step count of the global-order integrators
};

const DenseCase kMethods[] = {
    {"gl2", 1, 2, 16},     {"gl4", 2, 4, 4},      {"gl6", 3, 6, 2},      {"gl8", 4, 8, 2},
    {"radau1", 1, 1, 40}, {"radau3", 2, 3, 8},   {"radau5", 3, 5, 3},
    {"sdirk2", 2, 2, 16}, {"esdirk3", 3, 3, 8},  {"esdirk4", 3, 4, 4},
};

std::string method_name(const ::testing::TestParamInfo<DenseCase>& i) { return i.param.method; }

class DenseOutputOrder : public ::testing::TestWithParam<DenseCase> {};

// One step of size h from the exact initial value: the collocation
// polynomial is within O(h^{s+1}) of the solution inside the step (thesis
// Table 6.8's p* = s + 1), whatever the method's order at the nodes; a
// DIRK's continuous extension of order q within O(h^{q+1}).
TEST_P(DenseOutputOrder, LocalErrorInsideAStepIsOneAboveTheOutputsOrder) {
  const DenseCase& c = GetParam();
  double e[3];
  const char* tags[3] = {"h01", "h005", "h0025"};
  for (int k = 0; k < 3; ++k) {
    const GeneratedIntegrator& g = integrator(std::string("smooth_") + c.method + "_" + tags[k] + "_dense");
    const OutputRun r = run_output(g);
    e[k] = max_error(g, r.y, [&](int j) { return j + 1 < g.output_points; });  // h/3 and 2h/3
  }
  ASSERT_GT(e[2], 1e-12) << "errors at round-off level: the test cannot measure the order";
  const double order = std::log2(e[1] / e[2]);  // the smallest steps: the most asymptotic
  RecordProperty("order", std::to_string(order));
  EXPECT_NEAR(order, c.dense + 1, 0.3) << c.method << ": errors " << e[0] << ", " << e[1] << ", " << e[2];
}

// N steps over T: inside a step the global error of x_n (order p) adds to the
// polynomial's, so the order is min(p, s + 1).
TEST_P(DenseOutputOrder, GlobalErrorInsideStepsIsOfOrderMinOfMethodAndOutputPlusOne) {
  const DenseCase& c = GetParam();
  double e[3];
  for (int k = 0; k < 3; ++k) {
    const GeneratedIntegrator& g = integrator(std::string("smooth_") + c.method + "_n" + std::to_string(c.n << k) + "_dense");
    const OutputRun r = run_output(g);
    e[k] = max_error(g, r.y, [](int j) { return j % 3 != 2; });  // at h/3 and 2h/3 of every step
  }
  ASSERT_GT(e[2], 1e-12) << "errors at round-off level: the test cannot measure the order";
  const double order = std::log2(e[1] / e[2]);
  RecordProperty("order", std::to_string(order));
  EXPECT_NEAR(order, std::min(c.order, c.dense + 1), 0.3)
      << c.method << ": errors " << e[0] << ", " << e[1] << ", " << e[2];
}

// Points at the step ends are the step's end values: the last is x_end, bit for bit.
TEST_P(DenseOutputOrder, LastPointIsTheEndState) {
  const DenseCase& c = GetParam();
  for (int k = 0; k < 3; ++k) {
    const GeneratedIntegrator& g = integrator(std::string("smooth_") + c.method + "_n" + std::to_string(c.n << k) + "_dense");
    const OutputRun r = run_output(g);
    for (int i = 0; i < g.nx; ++i)
      EXPECT_EQ(r.y[static_cast<std::size_t>((g.output_points - 1) * g.nx + i)], r.end.x[static_cast<std::size_t>(i)])
          << g.name << ", state " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, DenseOutputOrder, ::testing::ValuesIn(kMethods), method_name);

struct GridCase {
  const char* name;
  double tolerance;  // on max |y - reference| over the 100 points, relative to max |reference|
};

// What a multi-rate estimator needs of its simulated measurements, set before
// measuring: 1e-4 of the output's scale, 1e-3 for groups that read der()
// (its polynomial is one degree lower).
constexpr double kValues = 1e-4, kDerivatives = 1e-3;

class HundredPointGrid : public ::testing::TestWithParam<GridCase> {};

// 100 points in 10 or 20 steps, so most points lie inside a step.
TEST_P(HundredPointGrid, AgreesWithTightReference) {
  const GeneratedIntegrator& g = integrator(GetParam().name);
  const OutputRun r = run_output(g);
  double scale = 0, error = 0;
  const auto refs = reference_outputs(g, grid_times(g));
  for (int j = 0; j < g.output_points; ++j) {
    const std::vector<double>& ref = refs[static_cast<std::size_t>(j)];
    for (int i = 0; i < g.output_ny; ++i) {
      scale = std::fmax(scale, std::fabs(ref[static_cast<std::size_t>(i)]));
      error = std::fmax(error, std::fabs(r.y[static_cast<std::size_t>(j * g.output_ny + i)] - ref[static_cast<std::size_t>(i)]));
    }
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", error / scale);
  RecordProperty("relative_error", text);
  EXPECT_LE(error, GetParam().tolerance * scale) << g.name;
}

const GridCase kGrids[] = {
    {"crane_gl4_n10_load100", kValues},          {"smooth_gl4_n40_rate100", kDerivatives},
    {"crane_radau5_n10_load100", kValues},       {"pendulum_gl4_n20_forces100", kDerivatives},
    {"pendulum_radau5_n20_forces100", kDerivatives}, {"pendulum_gl4_n20_position100", kValues},
    {"kite_dae_gl4_n20_position100", kValues},   {"crane_esdirk4_n10_load100", kValues},
    {"pendulum_esdirk4_n20_forces100", kDerivatives},
};

std::string grid_name(const ::testing::TestParamInfo<GridCase>& i) { return i.param.name; }

INSTANTIATE_TEST_SUITE_P(Models, HundredPointGrid, ::testing::ValuesIn(kGrids), grid_name);

class OutputFiniteDifferences : public ::testing::TestWithParam<const char*> {};

// dy/dw (thesis Alg. 5.2) against central differences of y from the same code.
TEST_P(OutputFiniteDifferences, AgreeToOneInAMillion) {
  const GeneratedIntegrator& g = integrator(GetParam());
  const Scenario s = scenario(g.model);
  const OutputRun r = run_output(g, s);
  const int nw = g.nw(), rows = g.output_points * g.output_ny;
  std::vector<double> fd(static_cast<std::size_t>(rows * nw));
  for (int w = 0; w < nw; ++w) {
    Scenario plus = s, minus = s;
    std::vector<double>* vp = w < g.nx ? &plus.x0 : w < g.nx + g.nu ? &plus.u : &plus.p;
    std::vector<double>* vm = w < g.nx ? &minus.x0 : w < g.nx + g.nu ? &minus.u : &minus.p;
    const std::size_t k = static_cast<std::size_t>(w < g.nx ? w : w < g.nx + g.nu ? w - g.nx : w - g.nx - g.nu);
    const double h = 1e-5 * std::fmax(1.0, std::fabs((*vp)[k]));
    (*vp)[k] += h;
    (*vm)[k] -= h;
    const OutputRun rp = run_output(g, plus), rm = run_output(g, minus);
    for (int i = 0; i < rows; ++i)
      fd[static_cast<std::size_t>(i * nw + w)] =
          (rp.y[static_cast<std::size_t>(i)] - rm.y[static_cast<std::size_t>(i)]) / (2 * h);
  }
  expect_close(r.dy, fd, rows, nw, 1e-6, g.name);
}

INSTANTIATE_TEST_SUITE_P(Integrators, OutputFiniteDifferences,
                         ::testing::Values("crane_gl4_n5_load7_newton6", "crane_radau5_n5_rates3_newton6",
                                           "crane_esdirk4_n5_load7_newton6", "pendulum_esdirk4_n5_forces3_newton6",
                                           "pendulum_gl4_n5_forces7_newton6", "pendulum_radau5_n5_forces3_newton6",
                                           "pendulum_gl6_n5_position7_newton6", "kite_dae_gl4_n20_position7_newton6"));

TEST(OutputGrid, OnePointIsTheEndState) {
  const GeneratedIntegrator& g = integrator("smooth_gl4_n4_one_point");
  const OutputRun r = run_output(g);
  ASSERT_EQ(g.output_points, 1);
  for (int i = 0; i < g.nx; ++i) EXPECT_EQ(r.y[static_cast<std::size_t>(i)], r.end.x[static_cast<std::size_t>(i)]);
}

// state:0.1,0.25,0.5,0.8,1 with 4 steps of 0.25: 0.25, 0.5 and 1 are step
// ends, 0.1 and 0.8 inside steps.
TEST(OutputGrid, GivenTimesInsideStepsAndAtTheirEnds) {
  const GeneratedIntegrator& g = integrator("smooth_gl4_n4_times");
  const OutputRun r = run_output(g);
  const std::vector<double> times = {0.1, 0.25, 0.5, 0.8, 1.0};
  ASSERT_EQ(g.output_points, 5);
  const auto refs = reference_outputs(g, times);
  for (int j = 0; j < 5; ++j) {
    const std::vector<double>& ref = refs[static_cast<std::size_t>(j)];
    for (int i = 0; i < g.nx; ++i)
      EXPECT_NEAR(r.y[static_cast<std::size_t>(j * g.nx + i)], ref[static_cast<std::size_t>(i)], 1e-3)
          << "t = " << times[static_cast<std::size_t>(j)] << ", state " << i;
  }
  for (int i = 0; i < g.nx; ++i) EXPECT_EQ(r.y[static_cast<std::size_t>(4 * g.nx + i)], r.end.x[static_cast<std::size_t>(i)]);
}

TEST(OutputGrid, NonFiniteOutputIsReported) {
  const GeneratedIntegrator& g = integrator("smooth_gl4_n4_nan");
  const OutputRun r = run_output(g, scenario(g.model), true);
  EXPECT_EQ(r.end.status, 2) << "STATUS_NONFINITE";
}

}  // namespace
}  // namespace irkgen_test
