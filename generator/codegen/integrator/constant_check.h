// The last check before printing: every constant the generated code would
// contain is finite in the target precision. The front end refuses non-finite
// constants in the model's expressions; this catches what differentiation
// folds (d/dx 0^x = 0^x log 0) and what only overflows in single precision,
// which would otherwise print `nan` or `inff` into the C source.
#pragma once

#include <vector>

#include "codegen/model_code/model_functions.h"
#include "codegen/outputs/continuous_output.h"
#include "codegen/print/c_printer.h"
#include "model/model.h"

namespace irkgen::codegen {

// Throws model::ModelError at the equation or output group whose value or
// Jacobian entry reaches the first offending constant.
void check_constants(const model::Model& m, const ModelFunctions& fns, const std::vector<OutputGroupPlan>& plans,
                     Precision precision);

}  // namespace irkgen::codegen
