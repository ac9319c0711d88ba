#pragma once
// Binary checkpoints of the complete FlowState (bit-exact restart on the same
// machine and thread count). Written to "<path>.tmp" and renamed.
#include <string>

#include "libsolver/fluid/flow_solver.hpp"

namespace gisim::solver {

/// Writes the state of a solver on `grid` to `path`.
void write_checkpoint(const std::string& path, const Grid& grid, const FlowState& state);

/// Reads `path` into state (sized for grid). Throws std::runtime_error naming the
/// file and the mismatch if it is not a gisim checkpoint of this grid.
void read_checkpoint(const std::string& path, const Grid& grid, FlowState& state);

}  // namespace gisim::solver
