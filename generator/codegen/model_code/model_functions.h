// The model's equations as the integrators see them, with their Jacobian
// and its structural sparsity, and the C functions that evaluate them.
//
// Rows are ordered by the model's index-1 matching: row q determines stage
// unknown q, which is der(x_q) (the stage derivative k_q) for q < nx and the
// algebraic state z_{q-nx} otherwise. A row is either explicit, value = f_q
// in der(x_q) = f_q, or implicit, value = rhs - lhs = 0 (thesis eq. 4.2).
#pragma once

#include <string>
#include <vector>

#include "codegen/print/c_printer.h"
#include "codegen/print/code_writer.h"
#include "codegen/print/straight_line.h"
#include "graph/pattern.h"
#include "model/model.h"

namespace irkgen::codegen {

using graph::Pattern;

struct ModelFunctions {
  int nx = 0, nz = 0, nu = 0, np = 0;
  bool ode_form = true;  // explicit ODE: functions take (t, x, u, p), else (t, xdot, x, z, u, p)
  int ny() const { return nx + nz; }  // unknowns (and equations) per stage
  int nw() const { return nx + nu + np; }
  // Jacobian columns: the sensitivity directions w = (x, u, p) first, then
  // der(x), then z.
  int xdot_column(int c) const { return nw() + c; }
  int z_column(int c) const { return nw() + nx + c; }
  int columns() const { return nw() + nx + nz; }

  // A structural nonzero of d value/d column. Constant entries are folded
  // into the code that uses them; the others are computed into an array at `slot`.
  struct Entry {
    int row, col;
    graph::NodeId node;
    bool constant;
    long double value;  // constant entries
    int slot;           // varying entries: index in the computed array, else -1
  };
  std::vector<graph::NodeId> values;  // per row
  std::vector<bool> explicit_row;     // per row
  std::vector<int> equation;          // per row: index into model.equations
  std::vector<Entry> jac;             // nonzeros, row-major
  std::vector<std::vector<int>> jac_index;  // [row][column] -> index into jac, or -1
  int varying = 0;                    // entries with a slot
  int algebraic_slots_begin = 0;      // the algebraic rows' slots are [this, varying)

  const Entry* entry(int row, int col) const {
    const int k = jac_index[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)];
    return k < 0 ? nullptr : &jac[static_cast<std::size_t>(k)];
  }
  // The stage residual of row q is F_q = k_q - f_q for explicit rows and
  // F_q = value otherwise: d F_q / d(x, xdot, z, u, p) = sign(q) * jac.
  long double sign(int row) const { return explicit_row[static_cast<std::size_t>(row)] ? -1 : 1; }
  // Whether row q's equation contains stage unknown c (der(x_c) directly or
  // through x_c, or z_{c-nx}).
  bool depends(int row, int unknown) const {
    if (unknown >= nx) return entry(row, z_column(unknown - nx)) != nullptr;
    return entry(row, unknown) || entry(row, xdot_column(unknown)) ||
           (explicit_row[static_cast<std::size_t>(row)] && row == unknown);
  }
  // Structural pattern of d(x, z)(t)/dw for every t: sens[q][w] for q < nx is
  // dx_q/dw (which covers dk_q/dw), for q >= nx dz_{q-nx}/dw. It is the
  // transitive closure of the Jacobian's dependencies.
  Pattern sens;
  // Whether the value in a Jacobian column can depend on direction w.
  bool reaches(int col, int w) const;
  // Whether some stage residual depends on direction w; dK/dw is computed
  // (and may be read) only for these, and only where sens is set.
  bool direction_used(int w) const;
};

ModelFunctions analyse(model::Model& m);

// The Input nodes of the Jacobian columns (x, u, p, xdot, z), in order.
std::vector<graph::NodeId> jacobian_columns(model::Model& m);

// An argument of a generated function over the model's inputs.
struct FunctionInput {
  graph::InputKind kind;
  const char* name;
};

// The inputs of the model functions, in argument order: (t, x, u, p), or
// (t, xdot, x, z, u, p) in DAE form, without xdot for the algebraic rows alone.
std::vector<FunctionInput> model_function_inputs(const ModelFunctions& fns, bool algebraic_rows);

// "NAME(real t, const real* x, ..., OUTPUTS)" for the inputs given.
std::string function_signature(const CPrinter& printer, const std::vector<FunctionInput>& inputs,
                               const std::string& name, const std::string& outputs);

// A function whose first line is `head` and whose body is the straight-line
// program for `outputs`; the inputs it does not read are cast to void.
void emit_function(const model::Model& m, const CPrinter& printer, const std::vector<FunctionInput>& inputs,
                   const std::string& head, const std::vector<Assignment>& outputs, CodeWriter& out);

// The static helpers the integrators call, with the inputs of the model's
// form ((t, x, u, p) or (t, xdot, x, z, u, p)):
//   static void P_ode(..., real* f)           values of the rows, ("dae" in DAE form)
//   static void P_ode_jac(..., [real* f,] real* jac)   varying entries only,
//                                                       f too when jac_with_f
// (P_ode_jac only if some entry varies); with `algebraic` also P_alg(t, x, z,
// u, p, g) and P_alg_jac for the algebraic rows alone, and P_alg_jac_z for
// the entries of N = dg/dz alone when they are not all; and the public
// functions declare_public_model_functions documents.
void emit_model_functions(const model::Model& m, const ModelFunctions& fns, bool jac_with_f, bool algebraic,
                          const CPrinter& printer, CodeWriter& out);

// The varying entries of the algebraic rows' Jacobian dg/d(x, u, p, z), or
// with `n_only` those of N = dg/dz alone, which is all the Newton iterations
// on z read (P_alg_jac_z evaluates them when they are fewer).
std::vector<ModelFunctions::Entry> varying_algebraic_entries(const ModelFunctions& fns, bool n_only);

// Whether a varying Jacobian entry, or a value of the model, depends on t.
bool jacobian_reads_time(const graph::Graph& g, const ModelFunctions& fns);
bool values_read_time(const graph::Graph& g, const ModelFunctions& fns);

// Prototype lines of the public functions, for the header.
void declare_public_model_functions(const ModelFunctions& fns, const CPrinter& printer, CodeWriter& out);

// The helpers' names and argument lists, for the emitters that call them.
std::string values_function(const ModelFunctions& fns, const CPrinter& printer);    // P_ode or P_dae
std::string jacobian_function(const ModelFunctions& fns, const CPrinter& printer);  // P_ode_jac or P_dae_jac
// "t, X, u, p" or "t, xdot, X, Z, u, p" with the given C expressions.
std::string model_arguments(const ModelFunctions& fns, const std::string& t, const std::string& xdot,
                            const std::string& x, const std::string& z);

// Operations of a program computing the model's values and/or its varying
// Jacobian entries (P_ode: values; P_ode_jac: jacobian; both for ERK's).
long program_operations(const graph::Graph& g, const ModelFunctions& fns, bool values, bool jacobian,
                        bool math_only = false);

// A stage's evaluation of the model (the Newton iteration's values, the
// Newton matrix's Jacobians) prints the function's statements in place of
// the call when they are at most this many operations. GCC -O2 does not
// inline functions of this size, and the call passes X through memory and
// reads f back (crane NMPC on the Cortex-M4F: 10% of the integration).
constexpr long kInPlaceOperations = 64;
bool values_in_place(const graph::Graph& g, const ModelFunctions& fns);
bool jacobian_in_place(const graph::Graph& g, const ModelFunctions& fns);

// Where a stage evaluation reads its inputs: the time (a C expression of
// the variable `time`), the state array, and for DAEs der(x) and z in array
// k from k_offset and k_offset + NX; u and p are the arrays of those names.
// Statements in place cast the variables (time, x, u, p) they do not read
// to void.
struct StageArguments {
  std::string t, time, x, k;
  int k_offset = 0;
};
// The model's values at `args` into f[offset + q], or the varying Jacobian
// entries into jac[offset + slot]: a call, or the statements in place
// (values_in_place, jacobian_in_place) in a block of their own.
void emit_values_at(const model::Model& m, const ModelFunctions& fns, const CPrinter& printer,
                    const StageArguments& args, const std::string& f, int offset, CodeWriter& out);
void emit_jacobian_at(const model::Model& m, const ModelFunctions& fns, const CPrinter& printer,
                      const StageArguments& args, const std::string& jac, int offset, CodeWriter& out);

}  // namespace irkgen::codegen
