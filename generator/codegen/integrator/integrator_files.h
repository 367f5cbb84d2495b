// The text of <prefix>integrator.h and <prefix>integrator.c: the sizes,
// status codes and memory struct of the header, and the source around the
// step's code (StepCode, codegen/step/step_code.h): the model's functions,
// the output groups and <prefix>integrate with its step loop.
#pragma once

#include <string>
#include <vector>

#include "codegen/budget/budget.h"
#include "codegen/context/emit_context.h"
#include "codegen/outputs/continuous_output.h"
#include "codegen/print/code_writer.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {

// `step.memory` is the whole memory struct, `budget` gives the worst-case
// bounds; `companion` is the error estimate's companion header (empty
// without --error-estimate), placed before the main integrator's declarations.
void emit_header(const EmitContext& ctx, const StepCode& step, const ContinuousOutput& outputs, const Budget& budget,
                 const std::string& guard, const std::string& companion, CodeWriter& out);
// `companion` is the companion's source, placed before the main integrator's.
void emit_source(const EmitContext& ctx, const StepCode& step, const ContinuousOutput& outputs,
                 const std::vector<OutputGroupPlan>& plans, const std::string& header_name,
                 const std::string& companion, CodeWriter& out);

}  // namespace irkgen::codegen
