#include "libfiber/circular/circular_fibers.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace gisim::fiber {

namespace {
// Below this |n_plane x n_wall| the wall is within 2 degrees of parallel to the section plane.
const double kParallelWallSine = std::sin(2.0 * M_PI / 180.0);
}  // namespace

long assign_circular_fibers(const geom::Points3& centroids, const std::vector<int>& elements,
                            const geom::Points3& section_normals, const geom::Points3& centerline_points,
                            const SurfaceLocator& wall, geom::Points3& fibers, geom::Points3& wall_normals) {
  long fallbacks = 0;
  const long n = static_cast<long>(elements.size());
#pragma omp parallel reduction(+ : fallbacks)
  {
    SurfaceHit hit;  // the last element's: a near start for the next search
#pragma omp for schedule(dynamic, 256)
    for (long i = 0; i < n; ++i) {
      const int e = elements[static_cast<std::size_t>(i)];
      const Eigen::Vector3d c = centroids.row(e).transpose();
      const Eigen::Vector3d normal = section_normals.row(e).transpose();
      hit = hit.face < 0 ? wall.closest(c) : wall.closest(c, hit);
      wall_normals.row(e) = hit.face_normal.transpose();
      Eigen::Vector3d f = normal.cross(hit.smooth_normal);
      if (f.norm() < kParallelWallSine) {
        ++fallbacks;
        Eigen::Vector3d radial = c - centerline_points.row(e).transpose();
        radial -= radial.dot(normal) * normal;
        f = radial.norm() > 0 ? normal.cross(radial) : normal.unitOrthogonal();
      }
      fibers.row(e) = f.normalized().transpose();
    }
  }
  return fallbacks;
}

}  // namespace gisim::fiber
