#include "libsolver/levelset/shapes.hpp"

#include <algorithm>
#include <cmath>

namespace gisim::solver {

double signed_distance(const Shape& s, const Eigen::Vector3d& x) {
  switch (s.type) {
    case Shape::Type::HalfSpace:
      return s.normal.dot(x - s.point) - s.amplitude * std::cos(s.wavenumber.dot(x));
    case Shape::Type::Sphere:
      return (x - s.point).norm() - s.radius;
    case Shape::Type::Box: {
      const Eigen::Vector3d centre = 0.5 * (s.point + s.point2), half = 0.5 * (s.point2 - s.point);
      const Eigen::Vector3d q = (x - centre).cwiseAbs() - half;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case Shape::Type::Capsule: {
      const Eigen::Vector3d ab = s.point2 - s.point, ap = x - s.point;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
      return (ap - ab * t).norm() - s.radius;
    }
    case Shape::Type::Union: {
      double d = HUGE_VAL;
      for (const Shape& c : s.children) d = std::min(d, signed_distance(c, x));
      return d;
    }
    case Shape::Type::Difference: {
      double d = s.children.empty() ? HUGE_VAL : signed_distance(s.children[0], x);
      for (std::size_t i = 1; i < s.children.size(); ++i) d = std::max(d, -signed_distance(s.children[i], x));
      return d;
    }
  }
  return HUGE_VAL;
}

void sample_level_set(const Grid& grid, const Shape& shape, Field& phi) {
  phi.assign(grid.size(), 0.0);
#pragma omp parallel for schedule(static) if (grid.threaded())
  for (int k = -kGhost; k <= grid.n[2] + kGhost; ++k)
    for (int j = -kGhost; j <= grid.n[1] + kGhost; ++j)
      for (int i = -kGhost; i <= grid.n[0] + kGhost; ++i) {
        const auto p = grid.position(i, j, k, -1);
        phi[grid.index(i, j, k)] = signed_distance(shape, Eigen::Vector3d(p[0], p[1], p[2]));
      }
}

}  // namespace gisim::solver
