// When a step's modified Newton iterations count as converged, and what a
// step does when they do not (Hairer and Wanner, Solving ODEs II, IV.8):
// the contraction rate of the last two corrections, the estimated remaining
// error against NEWTON_TOL, and a bounded recovery that refactorises M at
// the current iterate. Also the per-call diagnostics the integrator keeps.
#pragma once

#include <vector>

#include "codegen/context/emit_context.h"
#include "codegen/print/code_writer.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {

class NewtonSystem;

// The bound on theta/(1 - theta) |delta| (--newton-tol, else the precision's
// default).
long double newton_tolerance(const EmitContext& ctx);
// The diagnostics members of the memory struct (implicit methods).
void add_newton_diagnostics(const EmitContext& ctx, std::vector<MemoryMember>& memory);
// NEWTON_TOL, NEWTON_FLOOR and NEWTON_RECOVER with their documentation.
void emit_newton_macros(const EmitContext& ctx, CodeWriter& out);

class NewtonConvergence {
 public:
  NewtonConvergence(const EmitContext& ctx, const NewtonSystem& system) : ctx_(ctx), system_(system) {}

  // P_newton_converged and, with --newton-recover, P_newton_recover.
  void emit_functions(CodeWriter& out) const;
  // Locals of P_integrate; the diagnostics reset at the start of every call
  // (before its inputs are checked); the count of the first step's extra
  // iterations, after them.
  void emit_declarations(CodeWriter& out) const;
  void emit_reset(CodeWriter& out) const;
  void emit_first_step_count(CodeWriter& out) const;
  // A step's Newton iterations, the convergence test and the recovery
  // (solves_stages_in_sequence: those of each stage in turn).
  void emit_iterations(CodeWriter& out) const;

 private:
  void emit_stage_iterations(int stage, CodeWriter& out) const;
  // NEWTON iterations, `first` the first call and `later` the others, their
  // count, and emit_test.
  void emit_tested_iterations(const std::string& first, const std::string& later,
                              const std::string& stage_argument, CodeWriter& out) const;
  // The convergence test of the last two corrections and the recovery;
  // `stage_argument` (", i") the recovery's stage when the stages are solved
  // in sequence.
  void emit_test(const std::string& stage_argument, CodeWriter& out) const;
  bool checked() const { return ctx_.newton_check(); }
  bool recovers() const { return checked() && ctx_.options.newton_recover > 0; }
  // IFT-R's steps iterate with the last step's M (the others factorise M at
  // their initial guess): after a step that needed a recovery, the next one
  // factorises M at its initial guess first.
  bool refactorises_after_recovery() const { return recovers() && ctx_.factorises_converged_stages(); }

  const EmitContext& ctx_;
  const NewtonSystem& system_;
};

}  // namespace irkgen::codegen
