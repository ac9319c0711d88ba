#pragma once
// The boundary of a linear-tet structure: faces that belong to exactly one tet, oriented so
// their right-hand normal points out of the solid, each with the tet it bounds.
#include <array>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::solver {

struct StructureFace {
  std::array<int, 3> nodes;  ///< node ids, counter-clockwise seen from outside the solid
  int tet = 0;               ///< the one tet the face belongs to
};

/// Boundary faces of `tets` (M x 4 node ids into `nodes`, N x 3 [m]), sorted by their node
/// triple. A face shared by more than two tets is a broken mesh: throws std::runtime_error
/// naming the three nodes.
std::vector<StructureFace> boundary_faces(const geom::Points3& nodes, const geom::Tets& tets);

}  // namespace gisim::solver
