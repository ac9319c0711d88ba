#include "libfiber/activation/activation_planes.hpp"

#include <cmath>

namespace gisim::fiber {

ActivationBands assign_activation_planes(const geom::Points3& centroids, const std::vector<int>& elements,
                                         const std::vector<geom::SectionPlane>& planes, double band_half_width,
                                         double section_margin) {
  const long m = centroids.rows();
  const int np = static_cast<int>(planes.size());
  ActivationBands out;
  out.plane = Eigen::VectorXi::Zero(m);
  out.distance = Eigen::VectorXd::Zero(m);
  out.plane_elements.assign(static_cast<std::size_t>(np), 0);
  const long n = static_cast<long>(elements.size());
  long overlaps = 0;
#pragma omp parallel for schedule(static) reduction(+ : overlaps)
  for (long i = 0; i < n; ++i) {
    const int e = elements[static_cast<std::size_t>(i)];
    const Eigen::Vector3d c = centroids.row(e).transpose();
    int best = 0, other = 0, candidates = 0;
    double best_abs = INFINITY, best_signed = 0.0;
    for (int k = 0; k < np; ++k) {
      const geom::SectionPlane& p = planes[static_cast<std::size_t>(k)];
      const Eigen::Vector3d r = c - p.origin;
      const double d = r.dot(p.normal);
      if (std::abs(d) > band_half_width) continue;
      const double u = r.dot(p.major_axis) / (p.semi_major + section_margin);
      const double v = r.dot(p.minor_axis) / (p.semi_minor + section_margin);
      if (u * u + v * v > 1.0) continue;
      ++candidates;
      if (std::abs(d) < best_abs) {
        other = best;
        best = p.index;
        best_abs = std::abs(d);
        best_signed = d;
      } else {
        other = p.index;
      }
    }
    out.plane(e) = best;
    out.distance(e) = best_signed;
    if (candidates > 1) {
      ++overlaps;
#pragma omp critical
      if (out.overlap_element < 0 || e < out.overlap_element) {
        out.overlap_element = e;
        out.overlap_planes[0] = std::min(best, other);
        out.overlap_planes[1] = std::max(best, other);
      }
    }
  }
  out.elements_in_two_bands = overlaps;
  for (long e = 0; e < m; ++e)
    if (out.plane(e) > 0) ++out.plane_elements[static_cast<std::size_t>(out.plane(e) - 1)];
  return out;
}

}  // namespace gisim::fiber
