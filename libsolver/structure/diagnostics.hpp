#pragma once
// Structure diagnostics for the per-step report: enclosed volume of a deformed surface and
// the element health (smallest det F, inverted elements).
#include <Eigen/Core>
#include <array>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::solver {

/// Volume [m^3] enclosed by a closed triangle set at positions x (N x 3 [m]):
/// (1/6) sum_t a . (b x c). Positive when the triangles' right-hand normals point out of the
/// enclosed region; triangles oriented out of a solid that surrounds a cavity (as
/// oriented_boundary_triangles gives them) point into the cavity, so the cavity volume is
/// minus this value.
double enclosed_volume(const geom::Points3& x, const std::vector<std::array<int, 3>>& triangles);

struct ElementHealth {
  double min_J = 0;           ///< smallest det F over the elements
  Eigen::Index inverted = 0;  ///< elements with det F <= 0
};

/// Smallest det F and number of inverted elements from per-element det F values (M entries).
ElementHealth element_health(const Eigen::VectorXd& J);

}  // namespace gisim::solver
