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

/// The centerline from the fundus end (s = 0, the end TubeEnds picks) to the other end,
/// sampled at P >= 201 points about 1 mm apart with unit tangents (the planes file's Centerline).
/// - two loops: from one loop's centroid to the other's, leaving each along the loop's normal, so
///   that at s = 0 and L a flat end loop is the section (fit_section);
/// - one loop: between the loop's centroid and the closed end's apex;
/// - no loop (closed): between the two ends' apexes.
/// A closed end's apex is the vertex where the tube's axis leaves through it: starting from the
/// peak of the torsion-like field -Laplace(phi) = 1 (phi = 0 at the other end), it is moved to
/// where a quadratic through the centroids of the level loops one to two loop widths in meets
/// the surface, until it stays put. (Far points by any distance from the other end lie on the
/// outside of a bent dome, which is longer: on the tests' bent ellipsoid the farthest vertex by
/// edge paths is 40 mm from the pole and the torsion peak 17 mm, the apex found 3 to 5.4 mm.)
/// The field is the cotangent-Laplacian harmonic function, 0 at the fundus end (loop or apex
/// vertex) and 1 at the other; `levels` level curves (closed loops around the tube) give the
/// interior points, their area-weighted centroids, smoothed by a least-squares cubic spline
/// (one knot interval per 5 points, knots at the points' quantiles, the ends kept exactly).
/// Throws std::runtime_error naming `source` when a level curve is not one closed loop (the
/// surface is not a tube: a branch, a handle or an opening other than the ends), when the
/// surface is not one connected manifold or the field cannot be solved.
Centerline tube_centerline(const TriSurface& surface, const TubeEnds& ends, const std::string& source, int levels = 80);

/// The section of `surface` by the plane normal to the centerline at arc length s: the closed
/// loop of cut segments whose centroid is nearest the centerline point there, and the ellipse
/// with the same area, centroid and second moments (semi-axes a >= b). The plane's frame:
/// normal = tangent(s), major_axis = the ellipse's major direction with its sign chosen to point
/// away from the centerline's centre of curvature (toward the greater curvature) where the
/// centerline bends, else continuous with `previous_major` when given. origin = centerline
/// point (not the centroid); `centroid_offset` reports their distance [m]. At s = 0 or L the
/// plane is taken 1e-6 L inside, so that a flat end loop the centerline leaves along its normal
/// is the section there. Throws std::runtime_error naming `source` when s is off the centerline
/// or the plane cuts no closed loop.
struct FittedSection {
  SectionPlane plane;  // index and name left for the caller; semi-axes of the fitted ellipse
  double area = 0;     // enclosed area of the section loop [m^2]
  double perimeter = 0;
  double centroid_offset = 0;
  std::vector<Eigen::Vector3d> loop;  // the section polygon [m]
};
FittedSection fit_section(const TriSurface& surface, const Centerline& centerline, double s, const std::string& source,
                          const Eigen::Vector3d* previous_major = nullptr);

/// The point and unit tangent of a sampled centerline at arc length s [m], linear between its
/// samples (s clamped to [0, length]).
void centerline_at(const Centerline& c, double s, Eigen::Vector3d& point, Eigen::Vector3d& tangent);

/// The arc-length fractions s_k / L of the parametric model's planes (from the apex, L to the
/// last plane), which an imported surface's planes reuse.
std::vector<double> plane_fractions(const StomachLayout& layout);

}  // namespace gisim::geom
