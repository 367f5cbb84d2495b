// The index-1 check: which equation determines which stage unknown.
//
// A model is index 1 when d f/d der(x) (differential equations against the
// state derivatives) and d g/d z (algebraic equations against the algebraic
// states) are structurally nonsingular, i.e. each has a perfect matching on
// its sparsity pattern (thesis chapter 4 assumes both are invertible).
#pragma once

#include "model/model.h"

namespace irkgen::model {

// Fills model.matching. Throws ModelError naming the equations and unknowns
// of a structurally singular part (a set of unknowns that appear in fewer
// equations than there are unknowns), with a hint to reduce the index.
void match_unknowns(Model& model);

}  // namespace irkgen::model
