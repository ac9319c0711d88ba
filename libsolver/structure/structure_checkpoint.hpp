#pragma once
// Binary checkpoint of the structure's state (current positions and velocities), next to the
// fluid's checkpoint (io/checkpoint.hpp): together they restart an IBFE run bit for bit on
// the same machine and thread count. Written to "<path>.tmp" and renamed.
#include <string>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::solver {

/// Writes positions x [m] and velocities u [m/s] (both N x 3) to `path`, plus the run's
/// accumulated diagnostics (e.g. the cumulative outflow [m^3]) that a restart must continue.
void write_structure_checkpoint(const std::string& path, const geom::Points3& x, const geom::Points3& u,
                                const std::vector<double>& accumulators = {});

/// Reads `path` into x and u for a structure of node_count nodes. Throws std::runtime_error
/// "PATH: ..." if it is not a gisim structure checkpoint, has another node count, is truncated
/// or holds non-finite values.
/// `accumulators`, if given, receives the values written with the state.
void read_structure_checkpoint(const std::string& path, Eigen::Index node_count, geom::Points3& x, geom::Points3& u,
                               std::vector<double>* accumulators = nullptr);

}  // namespace gisim::solver
