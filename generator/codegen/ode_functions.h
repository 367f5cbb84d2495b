// The model's right-hand side f(t, x, u, p) and its Jacobian df/dw,
// w = (x, u, p), as graph nodes with their structural sparsity, and the C
// functions that evaluate them.
#pragma once

#include <string>
#include <vector>

#include "codegen/c_printer.h"
#include "codegen/code_writer.h"
#include "model/model.h"

namespace irkgen::codegen {

using Pattern = std::vector<std::vector<bool>>;

struct OdeFunctions {
  int nx = 0, nu = 0, np = 0;
  int nw() const { return nx + nu + np; }

  // A structural nonzero of df/dw. Constant entries are folded into the
  // code that uses them; the others are computed into an array at `slot`.
  struct Entry {
    int row, col;
    graph::NodeId node;
    bool constant;
    long double value;  // constant entries
    int slot;           // varying entries: index in the computed array, else -1
  };
  std::vector<graph::NodeId> rhs;      // f, one node per state
  std::vector<Entry> jac;              // nonzeros of df/dw, row-major
  std::vector<std::vector<int>> jac_index;  // [row][col] -> index into jac, or -1
  int varying = 0;                     // entries with a slot

  const Entry* entry(int row, int col) const {
    const int k = jac_index[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)];
    return k < 0 ? nullptr : &jac[static_cast<std::size_t>(k)];
  }
  // Structural pattern of dx(t)/dw for every t: x_i depends on w_j through
  // the Jacobian's dependency graph (its transitive closure).
  Pattern sens;
};

OdeFunctions analyse(model::Model& m);

// Emits the static helpers used by integrators:
//   static void P_ode(real t, const real* x, const real* u, const real* p, real* f);
//   static void P_ode_jac(..., [real* f,] real* jac)   varying entries only,
//                                                       f too when jac_with_f
// (P_ode_jac only if some entry varies) and the public P_rhs /
// P_rhs_jacobian (dense) documented in the header.
void emit_ode_functions(const model::Model& m, const OdeFunctions& fns, bool jac_with_f,
                        const CPrinter& printer, CodeWriter& out);

// Prototype lines of the public functions, for the header.
void declare_public_ode_functions(const CPrinter& printer, CodeWriter& out);

}  // namespace irkgen::codegen
