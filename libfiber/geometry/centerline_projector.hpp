#pragma once
// Nearest-point projection onto the stomach centerline polyline, and the section frame
// (tangent, major and minor axis) at any arc length, interpolated between the section planes.

#include <Eigen/Core>
#include <memory>

#include "libgeom/io/planes_file.hpp"

namespace gisim::fiber {

struct CenterlinePoint {
  double s = 0.0;           // arc length of the projection [m]
  Eigen::Vector3d point;    // projection on the centerline [m]
  Eigen::Vector3d tangent;  // unit tangent there, interpolated between samples
};

class CenterlineProjector {
 public:
  /// Builds an AABB tree over the P - 1 centerline segments.
  explicit CenterlineProjector(const geom::Centerline& centerline);
  ~CenterlineProjector();
  CenterlineProjector(const CenterlineProjector&) = delete;
  CenterlineProjector& operator=(const CenterlineProjector&) = delete;

  /// Closest point of the centerline to p [m]. Thread-safe, no allocation.
  CenterlinePoint project(const Eigen::Vector3d& p) const;
  /// Point and tangent at arc length s (clamped to the centerline).
  CenterlinePoint at(double s) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// In-plane axes of the section normal to the centerline at arc length s: the planes' major axes
/// interpolated linearly in arc length between the two planes around s (the first or last plane's
/// axis outside them), made orthogonal to `tangent`. Outputs unit major and minor = tangent x major.
void section_axes_at(const geom::PlanesFile& planes, double s, const Eigen::Vector3d& tangent, Eigen::Vector3d& major,
                     Eigen::Vector3d& minor);

}  // namespace gisim::fiber
