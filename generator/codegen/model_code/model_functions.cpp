#include "codegen/model_code/model_functions.h"

#include "codegen/print/straight_line.h"
#include "graph/derivative.h"

namespace irkgen::codegen {

using graph::InputKind;
using graph::NodeId;

bool ModelFunctions::reaches(int col, int w) const {
  if (col < nx) return sens[static_cast<std::size_t>(col)][static_cast<std::size_t>(w)];
  if (col < nw()) return col == w;
  // der(x_c) and z_c: columns nw + c and nw + nx + c, sens rows c and nx + c.
  return sens[static_cast<std::size_t>(col - nw())][static_cast<std::size_t>(w)];
}

bool ModelFunctions::direction_used(int w) const {
  for (const Entry& e : jac)
    if (reaches(e.col, w)) return true;
  return false;
}

std::vector<NodeId> jacobian_columns(model::Model& m) {
  std::vector<NodeId> vars;
  for (int i = 0; i < m.nx(); ++i) vars.push_back(m.graph.input(InputKind::State, i));
  for (int i = 0; i < m.nu(); ++i) vars.push_back(m.graph.input(InputKind::Control, i));
  for (int i = 0; i < m.np(); ++i) vars.push_back(m.graph.input(InputKind::Parameter, i));
  for (int i = 0; i < m.nx(); ++i) vars.push_back(m.graph.input(InputKind::StateDerivative, i));
  for (int i = 0; i < m.nz(); ++i) vars.push_back(m.graph.input(InputKind::Algebraic, i));
  return vars;
}

ModelFunctions analyse(model::Model& m) {
  ModelFunctions fns;
  fns.nx = m.nx();
  fns.nz = m.nz();
  fns.nu = m.nu();
  fns.np = m.np();
  fns.ode_form = m.is_ode();
  for (int q = 0; q < fns.ny(); ++q) {
    const int e = m.matching[static_cast<std::size_t>(q)];
    const model::Equation& eq = m.equations[static_cast<std::size_t>(e)];
    fns.values.push_back(eq.value);
    fns.explicit_row.push_back(eq.explicit_state >= 0);
    fns.equation.push_back(e);
  }
  const auto jac = graph::jacobian(m.graph, fns.values, jacobian_columns(m));
  const int ny = fns.ny(), cols = fns.columns();
  fns.jac_index.assign(static_cast<std::size_t>(ny), std::vector<int>(static_cast<std::size_t>(cols), -1));
  for (int r = 0; r < ny; ++r) {
    if (r == fns.nx) fns.algebraic_slots_begin = fns.varying;
    for (int c = 0; c < cols; ++c)
      if (!m.graph.is_zero(jac[r][c])) {
        const NodeId node = jac[r][c];
        const bool constant = m.graph.is_constant(node);
        fns.jac_index[r][c] = static_cast<int>(fns.jac.size());
        fns.jac.push_back({r, c, node, constant, constant ? m.graph.node(node).value : 0,
                           constant ? -1 : fns.varying++});
      }
  }
  if (fns.nz == 0) fns.algebraic_slots_begin = fns.varying;

  // Fixed point of "row q's unknown reaches what its equation's columns
  // reach", starting from dx/dw = [I 0 0]; x_q reaches what k_q does.
  const int nw = fns.nw();
  fns.sens.assign(static_cast<std::size_t>(ny), std::vector<bool>(static_cast<std::size_t>(nw), false));
  for (int i = 0; i < fns.nx; ++i) fns.sens[i][i] = true;
  for (bool changed = true; changed;) {
    changed = false;
    for (const ModelFunctions::Entry& e : fns.jac)
      for (int w = 0; w < nw; ++w)
        if (fns.reaches(e.col, w) && !fns.sens[e.row][w]) {
          fns.sens[e.row][w] = true;
          changed = true;
        }
  }
  return fns;
}

std::vector<FunctionInput> model_function_inputs(const ModelFunctions& fns, bool algebraic_rows) {
  if (fns.ode_form) return {{InputKind::Time, "t"}, {InputKind::State, "x"}, {InputKind::Control, "u"}, {InputKind::Parameter, "p"}};
  std::vector<FunctionInput> in = {{InputKind::Time, "t"}};
  if (!algebraic_rows) in.push_back({InputKind::StateDerivative, "xdot"});
  for (const FunctionInput& i : std::vector<FunctionInput>{{InputKind::State, "x"}, {InputKind::Algebraic, "z"},
                                           {InputKind::Control, "u"}, {InputKind::Parameter, "p"}})
    in.push_back(i);
  return in;
}

namespace {

std::string input_spelling(const graph::Node& n) {
  const std::string i = std::to_string(n.input_index);
  switch (n.input_kind) {
    case InputKind::Time: return "t";
    case InputKind::State: return "x[" + i + "]";
    case InputKind::Control: return "u[" + i + "]";
    case InputKind::Parameter: return "p[" + i + "]";
    case InputKind::StateDerivative: return "xdot[" + i + "]";
    case InputKind::Algebraic: return "z[" + i + "]";
  }
  return "?";
}

}  // namespace

std::string function_signature(const CPrinter& pr, const std::vector<FunctionInput>& in, const std::string& name,
                      const std::string& outputs) {
  const std::string r = pr.real();
  std::string s = name + "(";
  for (const FunctionInput& i : in) s += i.kind == InputKind::Time ? r + " t, " : "const " + r + "* " + i.name + ", ";
  return s + outputs + ")";
}

void emit_function(const model::Model& m, const CPrinter& pr, const std::vector<FunctionInput>& in, const std::string& head,
              const std::vector<Assignment>& outputs, CodeWriter& out) {
  const StraightLine body = lower(m.graph, outputs, input_spelling, pr);
  out.line(head);
  out.open("");
  out.block(body.declarations.str());
  // One signature for all model functions; inputs a model does not read are
  // cast away to keep -Wunused-parameter quiet.
  for (const FunctionInput& i : in)
    if (!body.reads[static_cast<int>(i.kind)]) out.line(std::string("(void)") + i.name + ";");
  out.block(body.assignments.str());
  out.close();
  out.line("");
}

namespace {

std::string row_list(const ModelFunctions& fns, int first, int last) {
  std::string s;
  for (int r = first; r < last; ++r)
    s += (s.empty() ? "" : ", ") + std::to_string(fns.equation[static_cast<std::size_t>(r)]);
  return s;
}

std::string entry_layout(const ModelFunctions& fns, int first_row, int slot_offset) {
  std::string layout;
  for (const auto& e : fns.jac)
    if (!e.constant && e.row >= first_row)
      layout += " " + std::to_string(e.slot - slot_offset) + ":(" + std::to_string(e.row) + "," + std::to_string(e.col) + ")";
  return layout;
}

void emit_public_ode(const ModelFunctions& fns, bool jac_with_f, const CPrinter& pr, CodeWriter& out) {
  const std::string r = pr.real();
  const auto in = model_function_inputs(fns, false);
  out.line("void " + function_signature(pr, in, pr.name("rhs"), r + "* f"));
  out.open("");
  out.line(pr.name("ode") + "(t, x, u, p, f);");
  out.close();
  out.line("");
  out.line("void " + function_signature(pr, in, pr.name("rhs_jacobian"), r + "* jac"));
  out.open("");
  const int nw = fns.nw();
  if (fns.varying == 0) {
    out.line("(void)t; (void)x; (void)u; (void)p;");
  } else {
    if (jac_with_f) out.line(r + " f[" + pr.macro("NX") + "];");
    out.line(r + " nz[" + std::to_string(fns.varying) + "];");
    out.line(pr.name("ode_jac") + "(t, x, u, p, " + (jac_with_f ? "f, " : "") + "nz);");
  }
  for (int i = 0; i < fns.nx; ++i)
    for (int j = 0; j < nw; ++j) {
      const ModelFunctions::Entry* e = fns.entry(i, j);
      const std::string v = !e ? pr.literal(0) : e->constant ? pr.literal(e->value) : "nz[" + std::to_string(e->slot) + "]";
      out.line("jac[" + std::to_string(i * nw + j) + "] = " + v + ";");
    }
  out.close();
  out.line("");
}

// The residual lhs - rhs of every equation in file order: -value for
// implicit rows, xdot - f for explicit ones; its Jacobian by the same signs.
void emit_public_dae(const model::Model& m, const ModelFunctions& fns, const CPrinter& pr, CodeWriter& out) {
  const std::string r = pr.real();
  const auto in = model_function_inputs(fns, false);
  const int ny = fns.ny(), nv = 2 * fns.nx + fns.nz + fns.nu + fns.np;
  out.line("void " + function_signature(pr, in, pr.name("residual"), r + "* res"));
  out.open("");
  out.line(r + " f[" + std::to_string(ny) + "];");
  out.line(pr.name("dae") + "(t, xdot, x, z, u, p, f);");
  for (int q = 0; q < ny; ++q) {
    const int eq = fns.equation[static_cast<std::size_t>(q)];
    const int s = m.equations[static_cast<std::size_t>(eq)].explicit_state;
    out.line(element("res", eq) + " = " + (s >= 0 ? element("xdot", s) + " - " : "-") + element("f", q) + ";");
  }
  out.close();
  out.line("");
  out.line("void " + function_signature(pr, in, pr.name("residual_jacobian"), r + "* jac"));
  out.open("");
  if (fns.varying == 0) {
    out.line("(void)t; (void)xdot; (void)x; (void)z; (void)u; (void)p;");
  } else {
    out.line(r + " nz[" + std::to_string(fns.varying) + "];");
    out.line(pr.name("dae_jac") + "(t, xdot, x, z, u, p, nz);");
  }
  // Public column v of (xdot, x, z, u, p) -> internal column.
  std::vector<int> column;
  for (int c = 0; c < fns.nx; ++c) column.push_back(fns.xdot_column(c));
  for (int c = 0; c < fns.nx; ++c) column.push_back(c);
  for (int c = 0; c < fns.nz; ++c) column.push_back(fns.z_column(c));
  for (int c = 0; c < fns.nu + fns.np; ++c) column.push_back(fns.nx + c);
  for (int q = 0; q < ny; ++q) {
    const int eq = fns.equation[static_cast<std::size_t>(q)];
    const int s = m.equations[static_cast<std::size_t>(eq)].explicit_state;
    for (int v = 0; v < nv; ++v) {
      const ModelFunctions::Entry* e = fns.entry(q, column[static_cast<std::size_t>(v)]);
      std::string value = !e ? "" : e->constant ? pr.literal(-e->value) : "-nz[" + std::to_string(e->slot) + "]";
      if (s >= 0 && v == s) value = pr.literal(1);  // explicit rows' values do not contain der()
      out.line(element("jac", eq * nv + v) + " = " + (value.empty() ? pr.literal(0) : value) + ";");
    }
  }
  out.close();
  out.line("");
}

}  // namespace

std::vector<ModelFunctions::Entry> varying_algebraic_entries(const ModelFunctions& fns, bool n_only) {
  std::vector<ModelFunctions::Entry> entries;
  for (const auto& e : fns.jac)
    if (!e.constant && e.row >= fns.nx && (!n_only || e.col >= fns.z_column(0))) entries.push_back(e);
  return entries;
}

bool jacobian_reads_time(const graph::Graph& g, const ModelFunctions& fns) {
  std::vector<graph::NodeId> roots;
  for (const auto& e : fns.jac)
    if (!e.constant) roots.push_back(e.node);
  return reads_input(g, roots, graph::InputKind::Time);
}

bool values_read_time(const graph::Graph& g, const ModelFunctions& fns) {
  return reads_input(g, fns.values, graph::InputKind::Time);
}

long program_operations(const graph::Graph& g, const ModelFunctions& fns, bool values, bool jacobian,
                        bool math_only) {
  std::vector<bool> used(g.size());
  for (NodeId v : fns.values)
    if (values) used[static_cast<std::size_t>(v)] = true;
  for (const ModelFunctions::Entry& e : fns.jac)
    if (jacobian && !e.constant) used[static_cast<std::size_t>(e.node)] = true;
  return operations(g, used, math_only);
}

bool values_in_place(const graph::Graph& g, const ModelFunctions& fns) {
  return program_operations(g, fns, true, false) <= kInPlaceOperations;
}

bool jacobian_in_place(const graph::Graph& g, const ModelFunctions& fns) {
  return program_operations(g, fns, false, true) <= kInPlaceOperations;
}

namespace {

std::string pointer(const std::string& array, int offset) {
  return offset == 0 ? array : array + " + " + std::to_string(offset);
}

// The call's arguments spelled into the statements: X[i] for x[i], k[...]
// for xdot and z, the time parenthesised when it is more than its variable.
std::string spelling_at(const StageArguments& args, int nx, const graph::Node& n) {
  switch (n.input_kind) {
    case InputKind::Time: return args.t == args.time ? args.t : "(" + args.t + ")";
    case InputKind::State: return element(args.x, n.input_index);
    case InputKind::StateDerivative: return element(args.k, args.k_offset + n.input_index);
    case InputKind::Algebraic: return element(args.k, args.k_offset + nx + n.input_index);
    default: return input_spelling(n);
  }
}

std::string call_arguments(const ModelFunctions& fns, const StageArguments& args) {
  return model_arguments(fns, args.t, pointer(args.k, args.k_offset), args.x, pointer(args.k, args.k_offset + fns.nx));
}

// A call of `function` writing through `output`, or with `in_place` the
// statements of `outputs` in a block, the arguments spelled in.
void emit_stage_evaluation(const model::Model& m, const ModelFunctions& fns, const CPrinter& pr,
                           const StageArguments& args, bool in_place, const std::string& function,
                           const std::string& output, const std::vector<Assignment>& outputs, CodeWriter& out) {
  if (!in_place) {
    out.line(function + "(" + call_arguments(fns, args) + ", " + output + ");");
    return;
  }
  const StraightLine body =
      lower(m.graph, outputs, [&](const graph::Node& n) { return spelling_at(args, m.nx(), n); }, pr);
  out.open("");
  out.comment(function + "'s statements in place of its call");
  out.block(body.declarations.str());
  const std::pair<InputKind, std::string> variables[] = {
      {InputKind::Time, args.time}, {InputKind::State, args.x}, {InputKind::Control, "u"}, {InputKind::Parameter, "p"}};
  for (const auto& [kind, name] : variables)
    if (!body.reads[static_cast<int>(kind)]) out.line("(void)" + name + ";");
  out.block(body.assignments.str());
  out.close();
}

}  // namespace

void emit_values_at(const model::Model& m, const ModelFunctions& fns, const CPrinter& pr, const StageArguments& args,
                    const std::string& f, int offset, CodeWriter& out) {
  std::vector<Assignment> outputs;
  for (int q = 0; q < fns.ny(); ++q)
    outputs.push_back({element(f, offset + q), fns.values[static_cast<std::size_t>(q)]});
  emit_stage_evaluation(m, fns, pr, args, values_in_place(m.graph, fns), values_function(fns, pr), pointer(f, offset),
                        outputs, out);
}

void emit_jacobian_at(const model::Model& m, const ModelFunctions& fns, const CPrinter& pr, const StageArguments& args,
                      const std::string& jac, int offset, CodeWriter& out) {
  std::vector<Assignment> outputs;
  for (const auto& e : fns.jac)
    if (!e.constant) outputs.push_back({element(jac, offset + e.slot), e.node});
  emit_stage_evaluation(m, fns, pr, args, jacobian_in_place(m.graph, fns), jacobian_function(fns, pr),
                        pointer(jac, offset), outputs, out);
}

std::string values_function(const ModelFunctions& fns, const CPrinter& pr) {
  return pr.name(fns.ode_form ? "ode" : "dae");
}

std::string jacobian_function(const ModelFunctions& fns, const CPrinter& pr) {
  return pr.name(fns.ode_form ? "ode_jac" : "dae_jac");
}

std::string model_arguments(const ModelFunctions& fns, const std::string& t, const std::string& xdot,
                            const std::string& x, const std::string& z) {
  return fns.ode_form ? t + ", " + x + ", u, p" : t + ", " + xdot + ", " + x + ", " + z + ", u, p";
}

void emit_model_functions(const model::Model& m, const ModelFunctions& fns, bool jac_with_f, bool algebraic,
                          const CPrinter& pr, CodeWriter& out) {
  const std::string r = pr.real();
  const int ny = fns.ny();
  std::vector<Assignment> f;
  for (int q = 0; q < ny; ++q) f.push_back({element("f", q), fns.values[static_cast<std::size_t>(q)]});
  std::vector<Assignment> jac;
  for (const auto& e : fns.jac)
    if (!e.constant) jac.push_back({element("jac", e.slot), e.node});
  const auto in = model_function_inputs(fns, false);

  if (fns.ode_form) {
    out.comment("Right-hand side f(t, x, u, p) of der(x) = f.");
  } else {
    std::string doc = "Row q of the model's equations (file order: equations " + row_list(fns, 0, ny) +
                      "), ordered so that row q determines stage unknown q (der(x_q), then z): f[q] is the "
                      "right-hand side of der(x_q) = f for the explicit rows";
    std::string explicit_rows;
    for (int q = 0; q < ny; ++q)
      if (fns.explicit_row[static_cast<std::size_t>(q)]) explicit_rows += " " + std::to_string(q);
    out.comment(doc + (explicit_rows.empty() ? " (none)" : " (" + explicit_rows.substr(1) + ")") +
                ", rhs - lhs of the equation otherwise.");
  }
  emit_function(m, pr, in, "static void " + function_signature(pr, in, values_function(fns, pr), r + "* f"), f, out);

  if (!jac.empty()) {
    const std::string cols = fns.ode_form ? "(x, u, p)" : "(x, u, p, xdot, z)";
    out.comment("Entries of d f/d" + cols + " that vary, slot:(row,column):" + entry_layout(fns, 0, 0) +
                (jac_with_f ? "; f as in " + values_function(fns, pr) + "." : "."));
    std::vector<Assignment> both = jac;
    if (jac_with_f) both.insert(both.begin(), f.begin(), f.end());
    const std::string outs = jac_with_f ? r + "* f, " + r + "* jac" : r + "* jac";
    emit_function(m, pr, in, "static void " + function_signature(pr, in, jacobian_function(fns, pr), outs), both, out);
  }

  if (algebraic) {
    const auto alg_in = model_function_inputs(fns, true);
    std::vector<Assignment> g, g_jac, n_jac;
    for (int q = fns.nx; q < ny; ++q)
      g.push_back({element("g", q - fns.nx), fns.values[static_cast<std::size_t>(q)]});
    for (const auto& e : varying_algebraic_entries(fns, false))
      g_jac.push_back({element("jac", e.slot - fns.algebraic_slots_begin), e.node});
    for (const auto& e : varying_algebraic_entries(fns, true))
      n_jac.push_back({element("jac", e.slot - fns.algebraic_slots_begin), e.node});
    out.comment("The algebraic rows alone, g = rows " + std::to_string(fns.nx) + ".." + std::to_string(ny - 1) +
                " of " + values_function(fns, pr) + ", for the end-point consistency (thesis eq. 4.3d).");
    emit_function(m, pr, alg_in, "static void " + function_signature(pr, alg_in, pr.name("alg"), r + "* g"), g, out);
    if (!g_jac.empty()) {
      out.comment("Their varying Jacobian entries, slot:(row,column) as in " + jacobian_function(fns, pr) + ":" +
                  entry_layout(fns, fns.nx, fns.algebraic_slots_begin) + ".");
      emit_function(m, pr, alg_in, "static void " + function_signature(pr, alg_in, pr.name("alg_jac"), r + "* jac"), g_jac, out);
    }
    if (!n_jac.empty() && n_jac.size() < g_jac.size()) {
      out.comment("Only the entries of N = dg/dz among them, in the same slots, for the Newton iterations on z.");
      emit_function(m, pr, alg_in, "static void " + function_signature(pr, alg_in, pr.name("alg_jac_z"), r + "* jac"), n_jac, out);
    }
  }

  // Public, dense versions for callers (references, MPC cost terms).
  if (fns.ode_form)
    emit_public_ode(fns, jac_with_f, pr, out);
  else
    emit_public_dae(m, fns, pr, out);
}

void declare_public_model_functions(const ModelFunctions& fns, const CPrinter& pr, CodeWriter& out) {
  const std::string r = pr.real();
  const auto in = model_function_inputs(fns, false);
  const auto declare = [&](const std::string& doc, const std::string& name, const std::string& result) {
    out.comment(doc);
    out.line("void " + function_signature(pr, in, pr.name(name), r + "* " + result) + ";");
    out.line("");
  };
  if (fns.ode_form) {
    declare("Evaluates the model's right-hand side: f[i] = der(x_i) at (t, x, u, p).", "rhs", "f");
    declare("Evaluates df/d(x, u, p) densely: jac[i*" + pr.macro("NW") + " + j] = d f_i / d w_j, w = (x, u, p).",
            "rhs_jacobian", "jac");
    return;
  }
  declare("Evaluates the residuals res[e] = lhs - rhs of the model's NX + NZ equations in file order (0 on a "
          "solution; der(x) is xdot).",
          "residual", "res");
  declare("Evaluates d res/d v densely, v = (xdot, x, z, u, p): jac[e*" + pr.macro("NV") + " + j] = d res_e / d v_j.",
          "residual_jacobian", "jac");
}

}  // namespace irkgen::codegen
