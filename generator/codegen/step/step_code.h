// What a step emitter gives the integrator (codegen/integrator): the
// static functions the step loop in <prefix>integrate() calls, its memory,
// and what the loop body looks like. Each method's emitter (collocation/,
// explicit/) returns a StepCode; the integrator places its parts and never
// calls back into the emitter.
#pragma once

#include <string>
#include <vector>

#include "codegen/context/emit_context.h"
#include "codegen/print/code_writer.h"

namespace irkgen::codegen {

// A member of the generated memory struct.
struct MemoryMember {
  std::string type;  // "real" for the real type, "int" or "long"
  std::string name;
  int size;
  std::string doc;
  bool scalar = false;  // a single value, declared without [1]
};

struct StepCode {
  std::vector<MemoryMember> memory;  // arrays the step functions need in the memory struct
  CodeWriter functions;              // static helper functions
  CodeWriter after_outputs;          // ... that read the output groups' tables (the adjoint's sweep)
  CodeWriter declarations;           // locals of <prefix>integrate the step code uses
  CodeWriter call_start;             // statements at the start of every call, before its inputs are checked
  CodeWriter before_loop;            // statements before the step loop
  // The loop body in three parts, t the step's start time; the continuous
  // output of the step goes between them.
  CodeWriter solve;    // the stages K (and dK/dw); x_n, z_n and their sensitivities unchanged
  CodeWriter advance;  // x_{n+1}, z_{n+1} and their sensitivities
  CodeWriter next;     // the next step's initial stages
  CodeWriter after_loop;  // statements after the last step, before the outputs are written (the adjoint's sweep)
  std::vector<graph::Op> math;  // math functions the step's own code calls (QR's sqrt)
};

// mem->sens, dx_n/dw: every entry with loops over the directions, else only
// those of its structural pattern (the integrator starts, checks and stores
// them; the others keep [I 0 0] and dx_end gets them as constants).
MemoryMember sensitivity_member(const EmitContext& ctx);

}  // namespace irkgen::codegen
