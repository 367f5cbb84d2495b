// Structural sparsity: pattern[i][j] is true where entry (i, j) of a matrix
// may be nonzero (a Jacobian's, a factorisation's fill).
#pragma once

#include <vector>

namespace irkgen::graph {

using Pattern = std::vector<std::vector<bool>>;

}  // namespace irkgen::graph
