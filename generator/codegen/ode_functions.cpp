#include "codegen/ode_functions.h"

#include "codegen/straight_line.h"
#include "graph/derivative.h"

namespace irkgen::codegen {

using graph::InputKind;
using graph::NodeId;

OdeFunctions analyse(model::Model& m) {
  OdeFunctions fns;
  fns.nx = m.nx();
  fns.nu = m.nu();
  fns.np = m.np();
  fns.rhs = m.ode_rhs;
  std::vector<NodeId> vars;
  for (int i = 0; i < fns.nx; ++i) vars.push_back(m.graph.input(InputKind::State, i));
  for (int i = 0; i < fns.nu; ++i) vars.push_back(m.graph.input(InputKind::Control, i));
  for (int i = 0; i < fns.np; ++i) vars.push_back(m.graph.input(InputKind::Parameter, i));
  const auto jac = graph::jacobian(m.graph, fns.rhs, vars);
  const int nw = fns.nw();
  fns.jac_index.assign(static_cast<std::size_t>(fns.nx), std::vector<int>(static_cast<std::size_t>(nw), -1));
  for (int r = 0; r < fns.nx; ++r)
    for (int c = 0; c < nw; ++c)
      if (!m.graph.is_zero(jac[r][c])) {
        const NodeId node = jac[r][c];
        const bool constant = m.graph.is_constant(node);
        fns.jac_index[r][c] = static_cast<int>(fns.jac.size());
        fns.jac.push_back({r, c, node, constant, constant ? m.graph.node(node).value : 0,
                           constant ? -1 : fns.varying++});
      }

  // Fixed point of S <- S + J_x S + [0 J_u J_p], starting from [I 0 0].
  fns.sens.assign(static_cast<std::size_t>(fns.nx), std::vector<bool>(static_cast<std::size_t>(nw), false));
  for (int i = 0; i < fns.nx; ++i) fns.sens[i][i] = true;
  for (bool changed = true; changed;) {
    changed = false;
    for (const OdeFunctions::Entry& e : fns.jac)
      for (int w = 0; w < nw; ++w) {
        const bool reaches = e.col < fns.nx ? fns.sens[e.col][w] : e.col == w;
        if (reaches && !fns.sens[e.row][w]) {
          fns.sens[e.row][w] = true;
          changed = true;
        }
      }
  }
  return fns;
}

namespace {

std::string input_spelling(const graph::Node& n) {
  switch (n.input_kind) {
    case InputKind::Time: return "t";
    case InputKind::State: return "x[" + std::to_string(n.input_index) + "]";
    case InputKind::Control: return "u[" + std::to_string(n.input_index) + "]";
    case InputKind::Parameter: return "p[" + std::to_string(n.input_index) + "]";
  }
  return "?";
}

std::string signature(const CPrinter& pr, const std::string& name, const std::string& outputs) {
  const std::string r = pr.real();
  return name + "(" + r + " t, const " + r + "* x, const " + r + "* u, const " + r + "* p, " + outputs + ")";
}

void function(const model::Model& m, const CPrinter& pr, const std::string& head,
              const std::vector<Assignment>& outputs, CodeWriter& out) {
  const StraightLine body = lower(m.graph, outputs, input_spelling, pr);
  out.line(head);
  out.open("");
  out.block(body.declarations.str());
  // One signature for all model functions; inputs a model does not read are
  // cast away to keep -Wunused-parameter quiet.
  static const char* const names[] = {"t", "x", "u", "p"};
  for (int k = 0; k < 4; ++k)
    if (!body.reads[k]) out.line(std::string("(void)") + names[k] + ";");
  out.block(body.assignments.str());
  out.close();
  out.line("");
}

}  // namespace

void emit_ode_functions(const model::Model& m, const OdeFunctions& fns, bool jac_with_f,
                        const CPrinter& pr, CodeWriter& out) {
  const std::string r = pr.real();
  std::vector<Assignment> f;
  for (int i = 0; i < fns.nx; ++i) f.push_back({"f[" + std::to_string(i) + "]", fns.rhs[i]});
  std::vector<Assignment> jac;
  for (const auto& e : fns.jac)
    if (!e.constant) jac.push_back({"jac[" + std::to_string(e.slot) + "]", e.node});

  out.comment("Right-hand side f(t, x, u, p) of der(x) = f.");
  function(m, pr, "static void " + signature(pr, pr.name("ode"), r + "* f"), f, out);

  if (!jac.empty()) {
    std::string layout = "Entries of df/d(x, u, p) that vary, as (row, column):";
    for (const auto& e : fns.jac)
      if (!e.constant) layout += " (" + std::to_string(e.row) + "," + std::to_string(e.col) + ")";
    out.comment(layout + (jac_with_f ? "; f as in " + pr.name("ode") + "." : "."));
    std::vector<Assignment> both = jac;
    if (jac_with_f) both.insert(both.begin(), f.begin(), f.end());
    const std::string outs = jac_with_f ? r + "* f, " + r + "* jac" : r + "* jac";
    function(m, pr, "static void " + signature(pr, pr.name("ode_jac"), outs), both, out);
  }

  // Public, dense versions for callers (references, MPC cost terms).
  out.line("void " + signature(pr, pr.name("rhs"), r + "* f"));
  out.open("");
  out.line(pr.name("ode") + "(t, x, u, p, f);");
  out.close();
  out.line("");
  out.line("void " + signature(pr, pr.name("rhs_jacobian"), r + "* jac"));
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
      const OdeFunctions::Entry* e = fns.entry(i, j);
      const std::string v = !e ? pr.literal(0) : e->constant ? pr.literal(e->value) : "nz[" + std::to_string(e->slot) + "]";
      out.line("jac[" + std::to_string(i * nw + j) + "] = " + v + ";");
    }
  out.close();
  out.line("");
}

void declare_public_ode_functions(const CPrinter& pr, CodeWriter& out) {
  const std::string r = pr.real();
  out.comment("Evaluates the model's right-hand side: f[i] = der(x_i) at (t, x, u, p).");
  out.line("void " + signature(pr, pr.name("rhs"), r + "* f") + ";");
  out.line("");
  out.comment("Evaluates df/d(x, u, p) densely: jac[i*" + pr.macro("NW") +
              " + j] = d f_i / d w_j, w = (x, u, p).");
  out.line("void " + signature(pr, pr.name("rhs_jacobian"), r + "* jac") + ";");
  out.line("");
}

}  // namespace irkgen::codegen
