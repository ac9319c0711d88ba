#include "libsolver/structure/diagnostics.hpp"

#include <Eigen/Geometry>
#include <limits>

namespace gisim::solver {

double enclosed_volume(const geom::Points3& x, const std::vector<std::array<int, 3>>& triangles) {
  double sum = 0;
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = x.row(t[0]).transpose(), b = x.row(t[1]).transpose(), c = x.row(t[2]).transpose();
    sum += a.dot(b.cross(c));
  }
  return sum / 6;
}

ElementHealth element_health(const Eigen::VectorXd& J) {
  ElementHealth h;
  h.min_J = J.size() ? J.minCoeff() : std::numeric_limits<double>::quiet_NaN();
  h.inverted = (J.array() <= 0).count();
  return h;
}

}  // namespace gisim::solver
