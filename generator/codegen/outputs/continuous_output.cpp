#include "codegen/outputs/continuous_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "codegen/step/second_order.h"
#include "graph/derivative.h"
#include "methods/tableau.h"

namespace irkgen::codegen {

using graph::InputKind;
using graph::NodeId;

std::vector<OutputPoint> assign_points(const OutputRequest& request, long double horizon, long steps) {
  std::vector<OutputPoint> points;
  const auto place = [&](long step, long double tau) {
    OutputPoint p;
    p.step = step;
    p.tau = tau;
    p.end = tau == 1;
    points.push_back(p);
  };
  if (request.count > 0) {
    // t_j = j T/N lies at j S/N steps: exact in integers.
    const unsigned long long n = static_cast<unsigned long long>(request.count);
    const unsigned long long s = static_cast<unsigned long long>(steps);
    for (unsigned long long j = 1; j <= n; ++j) {
      const unsigned long long q = j * s;
      const unsigned long long step = (q + n - 1) / n - 1;
      place(static_cast<long>(step), static_cast<long double>(q - step * n) / static_cast<long double>(n));
    }
    return points;
  }
  for (long double t : request.times) {
    const long double q = t / horizon * static_cast<long double>(steps);
    const long double nearest = std::round(q);
    if (std::fabs(q - nearest) <= 1e-12L * std::fmax(1.0L, q) && nearest >= 1) {
      if (nearest > static_cast<long double>(steps)) break;  // reported below
      place(static_cast<long>(nearest) - 1, 1);
      continue;
    }
    if (q > static_cast<long double>(steps)) break;
    const long double step = std::floor(q);
    place(static_cast<long>(step), q - step);
  }
  if (points.size() < request.times.size()) {
    char text[128];
    std::snprintf(text, sizeof text, "time %.17Lg is beyond the horizon %.17Lg (--horizon)",
                  request.times[points.size()], horizon);
    throw std::invalid_argument("--output '" + request.spec() + "': " + text);
  }
  return points;
}

namespace {

// Which Input nodes the roots read.
std::vector<const graph::Node*> inputs_read(const graph::Graph& g, const std::vector<NodeId>& roots) {
  std::vector<bool> seen(g.size(), false);
  std::vector<NodeId> stack(roots);
  std::vector<const graph::Node*> found;
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    if (n < 0 || seen[static_cast<std::size_t>(n)]) continue;
    seen[static_cast<std::size_t>(n)] = true;
    const graph::Node& node = g.node(n);
    if (node.op == graph::Op::Input) found.push_back(&node);
    stack.push_back(node.a);
    stack.push_back(node.b);
  }
  return found;
}

std::string group_names(const model::Model& m) {
  std::string s;
  for (const model::OutputGroup& g : m.outputs) s += (s.empty() ? "" : ", ") + g.name;
  return s.empty() ? "none" : s;
}

// The smallest unsigned C type that holds 0..max.
const char* index_type(unsigned long max) {
  if (max <= 255) return "unsigned char";
  if (max <= 65535) return "unsigned short";
  return "unsigned long";
}

}  // namespace

std::vector<OutputGroupPlan> plan_outputs(model::Model& m, const ModelFunctions& fns, const Options& options,
                                          bool implicit) {
  std::vector<OutputGroupPlan> plans;
  const std::vector<NodeId> columns = jacobian_columns(m);
  for (const OutputRequest& r : options.outputs) {
    const std::string arg = "--output '" + r.spec() + "': ";
    if (!implicit)
      throw std::invalid_argument(arg + "continuous output needs an implicit method (" +
                                  methods::implicit_method_names() + "), not " + options.method);
    const model::OutputGroup* group = m.output(r.group);
    if (!group)
      throw std::invalid_argument(arg + "the model has no output group '" + r.group + "' (its groups: " +
                                  group_names(m) + ")");
    const bool adjoint = options.sens == Sensitivities::Adjoint || options.hessian;
    for (const OutputGroupPlan& p : plans)
      if (p.group == group) throw std::invalid_argument(arg + "the group '" + r.group + "' is requested twice");
    OutputGroupPlan plan;
    plan.group = group;
    plan.request = r;
    plan.points = assign_points(r, options.horizon, options.steps);
    std::map<long double, int> rows;
    for (OutputPoint& p : plan.points) {
      if (p.end) {
        plan.has_end = true;
        continue;
      }
      const auto it = rows.emplace(p.tau, static_cast<int>(plan.taus.size())).first;
      if (it->second == static_cast<int>(plan.taus.size())) plan.taus.push_back(p.tau);
      p.row = it->second;
    }

    plan.reads.assign(columns.size(), false);
    for (const graph::Node* n : inputs_read(m.graph, group->values)) {
      for (std::size_t c = 0; c < columns.size(); ++c)
        if (&m.graph.node(columns[c]) == n) plan.reads[c] = true;
    }
    for (int c = 0; c < fns.nz && adjoint; ++c)
      if (plan.reads[static_cast<std::size_t>(fns.z_column(c))])
        throw std::invalid_argument(arg + (options.hessian ? "--hessian" : "--sens adjoint") +
                                    " does not take a group that reads algebraic states yet (z "
                                    "inside a step interpolates z_n of the previous step): use a forward "
                                    "scheme (ift-r) with it" + (options.hessian ? ", without --hessian" : ""));
    const auto jac = graph::jacobian(m.graph, group->values, columns);
    for (int i = 0; i < plan.ny(); ++i)
      for (int c = 0; c < fns.columns(); ++c) {
        const NodeId node = jac[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)];
        if (m.graph.is_zero(node)) continue;
        const bool constant = m.graph.is_constant(node);
        plan.jac.push_back({i, c, node, constant, constant ? m.graph.node(node).value : 0,
                            constant ? -1 : plan.varying++});
      }
    if (options.hessian) plan.d2 = second_derivatives(m, plan.jac);
    plans.push_back(plan);
  }
  return plans;
}

bool reads_algebraic(const std::vector<OutputGroupPlan>& plans, const ModelFunctions& fns) {
  for (const OutputGroupPlan& p : plans)
    for (int c = 0; c < fns.nz; ++c)
      if (p.reads[static_cast<std::size_t>(fns.z_column(c))]) return true;
  return false;
}

namespace {

// What a group reads of xdot, x and z, by state or algebraic index.
struct Reads {
  std::vector<int> xdot, x, z;
};

Reads reads_of(const OutputGroupPlan& g, const ModelFunctions& f) {
  Reads r;
  for (int c = 0; c < f.nx; ++c) {
    if (g.reads[static_cast<std::size_t>(f.xdot_column(c))]) r.xdot.push_back(c);
    if (g.reads[static_cast<std::size_t>(c)]) r.x.push_back(c);
  }
  for (int c = 0; c < f.nz; ++c)
    if (g.reads[static_cast<std::size_t>(f.z_column(c))]) r.z.push_back(c);
  return r;
}

// Offsets of the parts of a weight-table row: tau*h at 0, then l_m(tau)
// (if xdot is read), h int_0^tau l_m (if x is), P_0..P_s (if z is).
struct WeightLayout {
  int xdot = -1, x = -1, z = -1, width = 1;
};

WeightLayout layout_of(const Reads& r, int stages) {
  WeightLayout w;
  if (!r.xdot.empty()) w.xdot = w.width, w.width += stages;
  if (!r.x.empty()) w.x = w.width, w.width += stages;
  if (!r.z.empty()) w.z = w.width, w.width += stages + 1;
  return w;
}

std::string weight(int index, const std::string& term) { return element("c", index) + " * " + term; }

// "1 value", "25 values".
std::string counted(std::size_t count, const std::string& noun) {
  return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

}  // namespace

void ContinuousOutput::emit_header(CodeWriter& out) const {
  for (const OutputGroupPlan& g : plans_) {
    const std::string& n = g.group->name;
    std::string grid;
    if (g.request.count > 0) {
      grid = counted(static_cast<std::size_t>(g.request.count), "equidistant point") + ", point j = 0.." +
             std::to_string(g.request.count - 1) +
             " at t0 + (j + 1) * HORIZON / " + std::to_string(g.request.count);
    } else {
      grid = counted(g.points.size(), "point") + " at t0 + " + g.request.spec().substr(n.size() + 1);
    }
    out.comment("Output group '" + n + "' (" + ctx_.model.file_name() + ":" + std::to_string(g.group->loc.line) + ":" +
                std::to_string(g.group->loc.col) + "), --output " + g.request.spec() + ": " +
                counted(static_cast<std::size_t>(g.ny()), "value") + " at " + grid + ". y_" + n + "[j*" + ctx_.macro(n + "_NY") +
                " + i] is value i (declaration order) at point j" +
                (ctx_.sensitivities() ? "; dy_" + n + "[(j*" + ctx_.macro(n + "_NY") + " + i)*NW + w] is its derivative by w = (x0, u, p)" : "") +
                ".");
    out.line("#define " + ctx_.macro(n + "_NY") + " " + std::to_string(g.ny()));
    out.line("#define " + ctx_.macro(n + "_POINTS") + " " + std::to_string(g.points.size()));
  }
  if (!plans_.empty()) out.line("");
}

std::string ContinuousOutput::parameters() const {
  const std::string r = ctx_.pr.real();
  std::string s;
  for (const OutputGroupPlan& g : plans_) s += ", " + r + "* y_" + g.group->name + ", " + r + "* dy_" + g.group->name;
  return s;
}

std::string ContinuousOutput::documentation() const {
  if (plans_.empty()) return "";
  std::string names;
  for (const OutputGroupPlan& g : plans_) names += (names.empty() ? "" : ", ") + g.group->name;
  return " Continuous output (thesis Alg. 5.1" + std::string(ctx_.sensitivities() ? "-5.2" : "") +
         ") of the groups " + names + " into y_NAME[NAME_POINTS*NAME_NY]" +
         (ctx_.sensitivities() ? " and dy_NAME[NAME_POINTS*NAME_NY*NW]" : " (dy_NAME is not written and may be NULL)") +
         ", laid out as the group's comment above says; on a nonzero status they may hold the points before the "
         "failure and are otherwise unchanged.";
}

std::vector<FunctionInput> ContinuousOutput::inputs() const {
  std::vector<FunctionInput> in = {{InputKind::Time, "t"}, {InputKind::StateDerivative, "xdot"}, {InputKind::State, "x"}};
  if (ctx_.nz() > 0) in.push_back({InputKind::Algebraic, "z"});
  in.push_back({InputKind::Control, "u"});
  in.push_back({InputKind::Parameter, "p"});
  return in;
}

void ContinuousOutput::declare_functions(CodeWriter& out) const {
  for (const OutputGroupPlan& g : plans_) {
    out.comment("Evaluates output group '" + g.group->name + "' at given (t, xdot, x, " +
                (ctx_.nz() > 0 ? "z, " : "") + "u, p): y[" + ctx_.macro(g.group->name + "_NY") + "].");
    out.line("void " + function_signature(ctx_.pr, inputs(), ctx_.name(g.group->name + "_output"), ctx_.pr.real() + "* y") + ";");
    out.line("");
  }
}

void ContinuousOutput::emit_values_function(const OutputGroupPlan& g, CodeWriter& out) const {
  const std::string r = ctx_.pr.real();
  const std::vector<FunctionInput> in = inputs();
  std::vector<Assignment> assignments;
  for (int i = 0; i < g.ny(); ++i) assignments.push_back({element("y", i), g.group->values[static_cast<std::size_t>(i)]});
  std::string layout;
  const bool jac = (ctx_.sensitivities() || ctx_.adjoint()) && g.varying > 0;
  if (jac)
    for (const ModelFunctions::Entry& e : g.jac)
      if (!e.constant) {
        assignments.push_back({element("jac", e.slot), e.node});
        layout += " " + std::to_string(e.slot) + ":(" + std::to_string(e.row) + "," + std::to_string(e.col) + ")";
      }
  out.comment("Output group '" + g.group->name + "' at (t, xdot, x, " + (ctx_.nz() > 0 ? "z, " : "") + "u, p): y[i]" +
              (jac ? "; the varying entries of dy/d(x, u, p, xdot, z), slot:(row,column):" + layout : "") + ".");
  emit_function(ctx_.model, ctx_.pr, in,
                "static void " + function_signature(ctx_.pr, in, ctx_.name(g.group->name + "_values"),
                                                    r + "* y" + (jac ? ", " + r + "* jac" : "")),
                assignments, out);
  out.line("void " + function_signature(ctx_.pr, in, ctx_.name(g.group->name + "_output"), r + "* y"));
  out.open("");
  if (jac) out.line(r + " jac[" + std::to_string(g.varying) + "];");
  std::string args;
  for (const FunctionInput& i : in) args += std::string(i.name) + ", ";
  out.line(ctx_.name(g.group->name + "_values") + "(" + args + "y" + (jac ? ", jac" : "") + ");");
  out.close();
  out.line("");
}

void ContinuousOutput::emit_tables(const OutputGroupPlan& g, CodeWriter& out) const {
  const std::string& n = g.group->name;
  const int rows = static_cast<int>(g.taus.size());
  const auto table = [&](const std::string& type, const std::string& name, const std::string& size,
                         const std::vector<std::string>& items, std::size_t per_line) {
    out.line("static const " + type + " " + name + size + " = {");
    std::string line;
    for (std::size_t i = 0; i < items.size(); ++i) {
      line += items[i] + (i + 1 < items.size() ? "," : "");
      if ((i + 1) % per_line == 0 || i + 1 == items.size()) {
        out.line("    " + line);
        line.clear();
      } else {
        line += " ";
      }
    }
    out.line("};");
  };
  std::vector<std::string> steps;
  long last_step = 0;
  for (const OutputPoint& p : g.points) {
    steps.push_back(std::to_string(p.step));
    last_step = p.step;
  }
  out.comment("The step containing each point of '" + n + "' (assigned at generation time).");
  table(index_type(static_cast<unsigned long>(last_step)), ctx_.name(n + "_point_step"),
        "[" + std::to_string(g.points.size()) + "]", steps, 20);
  if (rows == 0) return;
  std::vector<std::string> row_of;
  for (const OutputPoint& p : g.points) row_of.push_back(std::to_string(p.end ? rows : p.row));
  out.comment("Each point's row of " + ctx_.name(n + "_weights") +
              (g.has_end ? "; " + std::to_string(rows) + " marks a step's end point." : "."));
  table(index_type(static_cast<unsigned long>(rows)), ctx_.name(n + "_point_row"),
        "[" + std::to_string(g.points.size()) + "]", row_of, 20);
  const Reads reads = reads_of(g, ctx_.fns);
  const WeightLayout w = layout_of(reads, ctx_.stages());
  std::string doc = "Weights of the collocation polynomial at each distinct place tau of a point in its step: "
                    "[0] tau*h";
  const std::string s = std::to_string(ctx_.stages());
  if (w.xdot >= 0) doc += ", [" + std::to_string(w.xdot) + "..] l_m(tau), m = 1.." + s + " (thesis eq. 2.17)";
  if (w.x >= 0) doc += ", [" + std::to_string(w.x) + "..] h int_0^tau l_m (eq. 2.29)";
  if (w.z >= 0) doc += ", [" + std::to_string(w.z) + "..] P_0(tau)..P_" + s + "(tau) (eq. 4.8, 4.10)";
  out.comment(doc + ".");
  std::vector<std::string> items;
  for (long double tau : g.taus) {
    const methods::DenseOutputWeights dw = methods::dense_output_weights(ctx_.tableau, tau);
    std::string row = "{" + ctx_.lit(tau * ctx_.h);
    if (w.xdot >= 0)
      for (int m = 0; m < ctx_.stages(); ++m) row += ", " + ctx_.lit(dw.derivative(m));
    if (w.x >= 0)
      for (int m = 0; m < ctx_.stages(); ++m) row += ", " + ctx_.lit(ctx_.h * dw.integral(m));
    if (w.z >= 0)
      for (int m = 0; m <= ctx_.stages(); ++m) row += ", " + ctx_.lit(dw.algebraic(m));
    items.push_back(row + "}");
  }
  table(ctx_.pr.real(), ctx_.name(n + "_weights"), "[" + std::to_string(rows) + "][" + std::to_string(w.width) + "]",
        items, 1);
}

// One function per group and kind of point: inside a step (from x_n, z_n
// and the stages, weights c from the table) or at its end (x_{n+1},
// z_{n+1}); then y = psi(t, xdot, x, z, u, p) and dy/dw by the chain rule.
void ContinuousOutput::emit_point_function(const OutputGroupPlan& g, bool end, CodeWriter& out) const {
  const ModelFunctions& f = ctx_.fns;
  const int nx = f.nx, nw = f.nw(), ny = f.ny(), nk = ctx_.nk(), s = ctx_.stages();
  const std::string r = ctx_.pr.real();
  const Reads reads = reads_of(g, f);
  const WeightLayout wl = layout_of(reads, s);
  const methods::DenseOutputWeights at_end = methods::dense_output_weights(ctx_.tableau, 1);
  const bool sens = ctx_.sensitivities();

  // sum_m l_m(tau) K_m[q] over the stages in `array` (k, or dk from `base`):
  // der(x_q) and its sensitivities, weights from the table or at tau = 1.
  const auto derivative_sum = [&](LinearCombination& v, const std::string& array, int base, int q) {
    for (int m = 0; m < s; ++m) {
      const std::string term = element(array, base + m * ny + q);
      if (end)
        v.add(at_end.derivative(m), term);
      else
        v.add(weight(wl.xdot + m, term));
    }
  };
  const auto dk = [&](int w, int q, int m) { return element("mem->dk", w * nk + m * ny + q); };

  CodeWriter body;
  for (int c : reads.xdot) {
    LinearCombination v(ctx_);
    derivative_sum(v, "mem->k", 0, c);
    body.line(element("xdot", c) + " = " + v.str() + ";");
  }
  for (int c : reads.x) {
    LinearCombination v(ctx_);
    v.add(element("mem->x", c));
    if (!end)
      for (int m = 0; m < s; ++m) v.add(weight(wl.x + m, element("mem->k", m * ny + c)));
    body.line(element("x", c) + " = " + v.str() + ";");
  }
  for (int c : reads.z) {
    LinearCombination v(ctx_);
    if (end) {
      v.add(element("mem->z", c));
    } else {
      v.add(weight(wl.z, element("mem->z", c)));
      for (int m = 0; m < s; ++m) v.add(weight(wl.z + 1 + m, element("mem->k", m * ny + nx + c)));
    }
    body.line(element("z", c) + " = " + v.str() + ";");
  }
  const bool jac = (sens || ctx_.adjoint()) && g.varying > 0;
  const std::string point = std::string(end ? "t" : "t + c[0]") + ", " + (reads.xdot.empty() ? "0" : "xdot") + ", " +
                            (reads.x.empty() ? "0" : "x") + ", " +
                            (ctx_.nz() > 0 ? std::string(reads.z.empty() ? "0" : "z") + ", " : "") + "u, p";
  body.line(ctx_.name(g.group->name + "_values") + "(" + point + ", y" + (jac ? ", jac" : "") + ");");

  // dy/dw = dpsi/dx dx/dw + dpsi/dxdot dxdot/dw + dpsi/dz dz/dw + dpsi/d(u, p)
  // (thesis Alg. 5.2), with d(col)/dw computed once into d[].
  int slots = 0;
  if (sens) {
    std::map<std::pair<int, int>, int> slot;  // (column, w) -> index in d
    for (const ModelFunctions::Entry& e : g.jac) {
      if (e.col >= nx && e.col < nw) continue;  // u, p: the identity
      for (int w = 0; w < nw; ++w) {
        if (!f.reaches(e.col, w) || slot.count({e.col, w})) continue;
        const int index = slots++;
        slot.emplace(std::make_pair(e.col, w), index);
        LinearCombination v(ctx_);
        const bool stages = f.direction_used(w);
        if (e.col < nx) {  // x_r
          const int rr = e.col;
          v.add(element("mem->sens", rr * nw + w));
          if (!end && stages)
            for (int m = 0; m < s; ++m) v.add(weight(wl.x + m, dk(w, rr, m)));
        } else if (e.col < nw + nx) {  // xdot_r
          if (stages) derivative_sum(v, "mem->dk", w * nk, e.col - nw);
        } else {  // z_c
          const int c = e.col - nw - nx;
          if (end) {
            v.add(element("mem->sens_z", c * nw + w));
          } else {
            v.add(weight(wl.z, element("mem->sens_z", c * nw + w)));
            if (stages)
              for (int m = 0; m < s; ++m) v.add(weight(wl.z + 1 + m, dk(w, nx + c, m)));
          }
        }
        body.line(element("d", index) + " = " + v.str() + ";");
      }
    }
    for (int i = 0; i < g.ny(); ++i)
      for (int w = 0; w < nw; ++w) {
        LinearCombination v(ctx_);
        for (const ModelFunctions::Entry& e : g.jac) {
          if (e.row != i) continue;
          std::string factor;
          if (e.col >= nx && e.col < nw) {
            if (e.col != w) continue;
          } else {
            const auto it = slot.find({e.col, w});
            if (it == slot.end()) continue;
            factor = element("d", it->second);
          }
          if (e.constant && factor.empty())
            v.add_constant(e.value);
          else if (e.constant)
            v.add(e.value, factor);
          else
            v.add(element("jac", e.slot) + (factor.empty() ? "" : " * " + factor));
        }
        body.line(element("dy", i * nw + w) + " = " + v.str() + ";");
      }
    if (has_hessian_term(g)) {
      body.comment("--hessian: the seed's term ybar^T d^2 psi along d(x(tau), xdot(tau), u, p)/dw = d[], into hess.");
      if (g.d2.varying > 0) body.line(ctx_.name(g.group->name + "_hess") + "(" + point + ", d2);");
      emit_second_order_term(
          ctx_, g.d2.entries, [](int) { return 1.0L; }, [](int row) { return element("seed", row); },
          [&](int column, int w) -> std::string {
            if (column >= nx && column < nw) return column == w ? "1" : "";
            const auto it = slot.find({column, w});
            return it == slot.end() ? "" : element("d", it->second);
          },
          [](int k) { return element("d2", k); }, "hess", body);
    }
  }
  emit_finite_check(ctx_, "y", g.ny(), body);
  if (sens) emit_finite_check(ctx_, "dy", g.ny() * nw, body);
  body.line("return " + ctx_.macro("STATUS_OK") + ";");

  const std::string name = ctx_.name(g.group->name + (end ? "_at_end" : "_inside"));
  out.comment(end ? "Group '" + g.group->name + "' at the end of a step, t = t_{n+1}, from x_{n+1}, xdot_{n+1} = "
                        "sum_m l_m(1) k_m and z_{n+1} (thesis Alg. 5.1 line 9" + std::string(sens ? ", Alg. 5.2 line 9)." : ").")
                  : "Group '" + g.group->name + "' at t = t_n + tau h inside a step (thesis Alg. 5.1 lines 4-7" +
                        std::string(sens ? ", Alg. 5.2 lines 4-7" : "") + "), c the point's row of " +
                        ctx_.name(g.group->name + "_weights") + "; only what the group reads is computed.");
  out.line("static int " + name + "(const " + ctx_.name("memory") + "* mem, " + r + " t, const " + r + "* u, const " + r +
           "* p, " + (end ? "" : "const " + r + "* c, ") + r + "* y" + (sens ? ", " + r + "* dy" : "") +
           (ctx_.adjoint() && jac ? ", " + r + "* jac" : "") +
           (has_hessian_term(g) ? ", const " + r + "* seed, " + r + "* hess" : "") + ")");
  out.open("");
  if (has_hessian_term(g) && g.d2.varying > 0) out.line(r + " d2[" + std::to_string(g.d2.varying) + "];");
  if (!reads.xdot.empty()) out.line(r + " xdot[" + std::to_string(nx) + "];");
  if (!reads.x.empty()) out.line(r + " x[" + std::to_string(nx) + "];");
  if (!reads.z.empty()) out.line(r + " z[" + std::to_string(ctx_.nz()) + "];");
  if (jac && !ctx_.adjoint()) out.line(r + " jac[" + std::to_string(g.varying) + "];");
  if (slots > 0) out.line(r + " d[" + std::to_string(slots) + "];");
  if (reads.xdot.empty() && reads.x.empty() && reads.z.empty() && slots == 0) out.line("(void)mem;");
  out.block(body.str());
  out.close();
  out.line("");
}

void ContinuousOutput::emit_functions(CodeWriter& out) const {
  for (const OutputGroupPlan& g : plans_) {
    emit_values_function(g, out);
    if (has_hessian_term(g))
      emit_second_derivatives_function(ctx_.model, g.d2, inputs(), ctx_.name(g.group->name + "_hess"),
                                       "output group '" + g.group->name + "'", ctx_.pr, out);
    emit_tables(g, out);
    out.line("");
    if (!g.taus.empty()) emit_point_function(g, false, out);
    if (g.has_end) emit_point_function(g, true, out);
  }
}

void ContinuousOutput::emit_declarations(CodeWriter& out) const {
  for (const OutputGroupPlan& g : plans_) out.line("long next_" + g.group->name + " = 0;  /* next point of " + g.group->name + " */");
}

// The call of the group's point function for its next point, the status
// check and the cursor's advance.
void ContinuousOutput::emit_point_call(const OutputGroupPlan& g, bool end, CodeWriter& out) const {
  const std::string& n = g.group->name;
  const std::string next = "next_" + n;
  out.line("status = " + ctx_.name(n + (end ? "_at_end" : "_inside")) + "(mem, " +
           (end ? "t + " + ctx_.macro("STEP_SIZE") : "t") + ", u, p, " +
           (end ? "" : ctx_.name(n + "_weights") + "[" + ctx_.name(n + "_point_row") + "[" + next + "]], ") + "y_" +
           n + " + " + next + " * " + ctx_.macro(n + "_NY") +
           (ctx_.sensitivities() ? ", dy_" + n + " + " + next + " * " + ctx_.macro(n + "_NY") + " * " + ctx_.macro("NW")
                                 : "") +
           (ctx_.adjoint() && g.varying > 0
                ? ", mem->adjoint_" + n + "_jac + " + next + " * " + std::to_string(g.varying)
                : "") +
           (has_hessian_term(g) ? ", mem->lambda + " + std::to_string(seed_offset(g)) + " + " + next + " * " +
                                      ctx_.macro(n + "_NY") + ", mem->hessian_outputs"
                                : "") +
           ");");
  out.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
  out.line("++" + next + ";");
}

void ContinuousOutput::emit_inside_step(CodeWriter& out) const {
  for (const OutputGroupPlan& g : plans_) {
    if (g.taus.empty()) continue;
    const std::string& n = g.group->name;
    const std::string next = "next_" + n;
    std::string condition = next + " < " + ctx_.macro(n + "_POINTS") + " && (long)" + ctx_.name(n + "_point_step") +
                            "[" + next + "] == step";
    if (g.has_end) condition += " && " + ctx_.name(n + "_point_row") + "[" + next + "] < " + std::to_string(g.taus.size());
    out.comment("Points of '" + n + "' inside this step, from x_n, z_n and the stages.");
    out.open("while (" + condition + ")");
    emit_point_call(g, false, out);
    out.close();
  }
}

void ContinuousOutput::emit_step_end(CodeWriter& out) const {
  for (const OutputGroupPlan& g : plans_) {
    if (!g.has_end) continue;
    const std::string& n = g.group->name;
    const std::string next = "next_" + n;
    out.comment("A point of '" + n + "' at this step's end.");
    out.open("if (" + next + " < " + ctx_.macro(n + "_POINTS") + " && (long)" + ctx_.name(n + "_point_step") + "[" + next +
             "] == step)");
    emit_point_call(g, true, out);
    out.close();
  }
}

int ContinuousOutput::seeds() const {
  int n = 0;
  for (const OutputGroupPlan& g : plans_) n += static_cast<int>(g.points.size()) * g.ny();
  return n;
}

void ContinuousOutput::add_adjoint_memory(std::vector<MemoryMember>& memory) const {
  for (const OutputGroupPlan& g : plans_)
    if (g.varying > 0)
      memory.push_back({"real", "adjoint_" + g.group->name + "_jac", static_cast<int>(g.points.size()) * g.varying,
                        "the varying entries of group " + g.group->name + "'s dpsi/d(x, u, p, xdot) at each point, "
                        "for the sweep"});
  if (hessian_terms())
    memory.push_back({"real", "hessian_outputs", ctx_.hessian_size(),
                      "--hessian: the output groups' seeds' term ybar^T d^2 psi, summed at their points in the "
                      "forward pass; the sweep adds the stages' terms to it"});
}

int ContinuousOutput::seed_offset(const OutputGroupPlan& g) const {
  int offset = ctx_.ny();
  for (const OutputGroupPlan& p : plans_) {
    if (&p == &g) break;
    offset += static_cast<int>(p.points.size()) * p.ny();
  }
  return offset;
}

bool ContinuousOutput::hessian_terms() const {
  return std::any_of(plans_.begin(), plans_.end(), [&](const OutputGroupPlan& g) { return has_hessian_term(g); });
}

void ContinuousOutput::emit_hessian_start(CodeWriter& out) const {
  if (!hessian_terms()) return;
  out.line("{ int i; for (i = 0; i < " + ctx_.macro("HESS_SIZE") + "; ++i) mem->hessian_outputs[i] = " + ctx_.lit(0) +
           "; }  /* the groups' seeds' second-order term, summed at their points */");
}

void ContinuousOutput::emit_adjoint_functions(CodeWriter& out) const {
  const ModelFunctions& f = ctx_.fns;
  const int nx = f.nx, nw = f.nw(), ny = f.ny(), s = ctx_.stages();
  const std::string r = ctx_.pr.real();
  const methods::DenseOutputWeights at_end = methods::dense_output_weights(ctx_.tableau, 1);
  for (const OutputGroupPlan& g : plans_) {
    const WeightLayout wl = layout_of(reads_of(g, f), s);
    std::vector<int> columns;  // the columns psi depends on, in order
    for (const ModelFunctions::Entry& e : g.jac)
      if (std::find(columns.begin(), columns.end(), e.col) == columns.end()) columns.push_back(e.col);
    std::sort(columns.begin(), columns.end());
    for (bool end : {false, true}) {
      if (end ? !g.has_end : g.taus.empty()) continue;
      CodeWriter body;
      bool reads_adj = false, reads_extra = false, reads_xbar = false;
      for (std::size_t k = 0; k < columns.size(); ++k) {  // bar_k = sum_i dpsi_i/dcol_k seed_i
        LinearCombination v(ctx_);
        for (const ModelFunctions::Entry& e : g.jac) {
          if (e.col != columns[k]) continue;
          if (e.constant)
            v.add(e.value, element("seed", e.row));
          else
            v.add(element("jac", e.slot) + " * " + element("seed", e.row));
        }
        body.line(element("bar", static_cast<int>(k)) + " = " + v.str() + ";");
      }
      for (std::size_t k = 0; k < columns.size(); ++k) {
        const int col = columns[k];
        const std::string bar = element("bar", static_cast<int>(k));
        if (col < nw && (col >= nx || end)) {  // (u, p), or x_{n+1}
          body.line(element("adj", col) + " += " + bar + ";");
          reads_adj = true;
          continue;
        }
        reads_extra = true;
        if (col < nx) {  // x(tau) = x_n + sum_m c_m k_m
          reads_xbar = true;
          body.line(element("xbar", col) + " += " + bar + ";");
          for (int m = 0; m < s; ++m)
            body.line(element("extra", m * ny + col) + " += " + weight(wl.x + m, bar) + ";");
          continue;
        }
        const int c = col - nw;  // xdot(tau) = sum_m l_m(tau) k_m
        for (int m = 0; m < s; ++m) {
          if (end && at_end.derivative(m) == 0) continue;
          body.line(element("extra", m * ny + c) + " += " +
                    (end ? ctx_.lit(at_end.derivative(m)) + " * " + bar : weight(wl.xdot + m, bar)) + ";");
        }
      }
      const std::string& n = g.group->name;
      out.comment("--sens adjoint: a seed of group '" + n + "' at a point " +
                  (end ? std::string("at a step's end: x_{n+1} into adj (lambda_{n+1}), der(x) = sum_m l_m(1) k_m "
                                     "into extra")
                       : std::string("inside a step, c its row of ") + ctx_.name(n + "_weights") +
                             ": x_n into xbar, the stages through the polynomial's weights into extra") +
                  ", (u, p) into adj; jac the point's kept entries.");
      out.line("static void " + ctx_.name(n + (end ? "_adjoint_at_end" : "_adjoint_inside")) + "(" +
               (g.varying > 0 ? "const " + r + "* jac, " : "") + (end ? "" : "const " + r + "* c, ") + "const " + r +
               "* seed, " + (end ? "" : r + "* xbar, ") + r + "* extra, " + r + "* adj)");
      out.open("");
      if (!columns.empty()) out.line(r + " bar[" + std::to_string(columns.size()) + "];");
      std::string unused = std::string(columns.empty() ? "(void)seed; " : "") +
                           (!end && !reads_extra ? "(void)c; " : "") + (!end && !reads_xbar ? "(void)xbar; " : "") +
                           (!reads_extra ? "(void)extra; " : "") + (!reads_adj ? "(void)adj; " : "");
      if (!unused.empty()) out.line(unused.substr(0, unused.size() - 1));
      out.block(body.str());
      out.close();
      out.line("");
    }
  }
}

void ContinuousOutput::emit_adjoint_declarations(CodeWriter& out) const {
  for (const OutputGroupPlan& g : plans_)
    out.line("long point_" + g.group->name + " = " + ctx_.macro(g.group->name + "_POINTS") + " - 1;  /* the sweep's "
             "next point of " + g.group->name + " */");
}

void ContinuousOutput::emit_adjoint_points(CodeWriter& out) const {
  for (const OutputGroupPlan& g : plans_) {
    const std::string& n = g.group->name;
    const std::string point = "point_" + n;
    const std::string jac = g.varying > 0 ? "mem->adjoint_" + n + "_jac + " + point + " * " + std::to_string(g.varying) + ", " : "";
    const std::string seed =
        "mem->lambda + " + std::to_string(seed_offset(g)) + " + " + point + " * " + ctx_.macro(n + "_NY");
    const std::string inside = ctx_.name(n + "_adjoint_inside") + "(" + jac + ctx_.name(n + "_weights") + "[" +
                               ctx_.name(n + "_point_row") + "[" + point + "]], " + seed + ", xbar, extra, adj);";
    const std::string at_end = ctx_.name(n + "_adjoint_at_end") + "(" + jac + seed + ", extra, adj);";
    out.open("while (" + point + " >= 0 && (long)" + ctx_.name(n + "_point_step") + "[" + point + "] == step)");
    if (g.taus.empty()) {
      out.line(at_end);
    } else if (!g.has_end) {
      out.line(inside);
    } else {
      out.open("if (" + ctx_.name(n + "_point_row") + "[" + point + "] == " + std::to_string(g.taus.size()) + ")");
      out.line(at_end);
      out.close();
      out.open("else");
      out.line(inside);
      out.close();
    }
    out.line("--" + point + ";");
    out.close();
  }
}

}  // namespace irkgen::codegen
