#pragma once
// The centerline of a tube-like cavity surface (a stomach from a segmentation) and its section
// planes: a harmonic field on the surface between its two ends, whose level curves ring the
// tube; their centroids, smoothed, are the centerline. The planes are placed along it by arc
// length fractions and fitted with ellipses from their sections' second moments.
// All lengths in metres.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "libgeom/io/planes_file.hpp"
#include "libgeom/io/surface_io.hpp"
#include "libgeom/stomach/stomach_layout.hpp"

namespace gisim::geom {

/// Where the tube's centerline starts and ends.
struct TubeEnds {
  /// 0, 1 or 2 boundary loops of the surface (CavitySurface::ends), vertex indices in order.
  std::vector<std::vector<int>> loops;
  /// Which end is the fundus (s = 0): the end nearest this point [m]; when not finite, the
  /// end with the larger z (the fundus is up, as in the parametric model).
  Eigen::Vector3d fundus_hint = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

/// The centerline from the fundus end (s = 0) to the other end, sampled at P >= 200 points
/// about 1 mm apart with unit tangents (the planes file's Centerline).
/// - two loops: from one loop's centroid to the other's;
/// - one loop: from the surface vertex farthest (in edge-path distance) from it, the closed
///   fundus' apex, to the loop's centroid;
/// - no loop (closed): between the two vertices farthest apart in edge-path distance.
/// The field is the cotangent-Laplacian harmonic function, 0 at the fundus end (loop or apex
/// vertex) and 1 at the other; `levels` level curves (closed loops around the tube) give the
/// interior points, their area-weighted centroids, smoothed by a least-squares cubic spline.
/// Throws std::runtime_error naming `source` when a level curve is not one closed loop (the
/// surface is not a tube: a branch or a handle) or the field cannot be solved.
Centerline tube_centerline(const TriSurface& surface, const TubeEnds& ends, const std::string& source, int levels = 80);

/// The section of `surface` by the plane normal to the centerline at arc length s: the closed
/// loop of cut segments whose centroid is nearest the centerline point there, and the ellipse
/// with the same area, centroid and second moments (semi-axes a >= b). The plane's frame:
/// normal = tangent(s), major_axis = the ellipse's major direction with its sign chosen to point
/// away from the centerline's centre of curvature (toward the greater curvature) where the
/// centerline bends, else continuous with `previous_major` when given. origin = centerline
/// point (not the centroid); `centroid_offset` reports their distance [m].
struct FittedSection {
  SectionPlane plane;  // index and name left for the caller; semi-axes of the fitted ellipse
  double area = 0;     // enclosed area of the section loop [m^2]
  double perimeter = 0;
  double centroid_offset = 0;
  std::vector<Eigen::Vector3d> loop;  // the section polygon [m]
};
FittedSection fit_section(const TriSurface& surface, const Centerline& centerline, double s, const std::string& source,
                          const Eigen::Vector3d* previous_major = nullptr);

/// The arc-length fractions s_k / L of the parametric model's planes (from the apex, L to the
/// last plane), which an imported surface's planes reuse.
std::vector<double> plane_fractions(const StomachLayout& layout);

}  // namespace gisim::geom
