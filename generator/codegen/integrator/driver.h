// The hosted C89 test driver written by --emit-driver.
#pragma once

#include <string>
#include <vector>

#include "codegen/context/emit_context.h"
#include "codegen/outputs/continuous_output.h"

namespace irkgen::codegen {

// Reads t0, x0, u, p from stdin and prints the result of one call, output
// groups included (or, with --bench N, the median time per call).
std::string emit_driver(const EmitContext& ctx, const std::vector<OutputGroupPlan>& outputs,
                        const std::string& header_name);

}  // namespace irkgen::codegen
