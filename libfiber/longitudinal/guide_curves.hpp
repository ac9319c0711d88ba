#pragma once
// LM guide curves: control points placed on the outer stomach surface, joined by an
// interpolating cubic B-spline (Eigen's unsupported Splines module) and sampled at equal arc
// length, with unit tangents oriented fundus -> pylorus.

#include <string>
#include <vector>

#include "libfiber/geometry/centerline_projector.hpp"
#include "libfiber/geometry/surface_locator.hpp"
#include "libfiber/io/fiber_params.hpp"
#include "libfiber/io/guide_curves_file.hpp"
#include "libgeom/io/planes_file.hpp"

namespace gisim::fiber {

struct GuideCurve {
  std::string name;
  geom::Points3 control_points;  // K x 3, on the surface [m]
  geom::Points3 samples;         // P x 3, equally spaced in arc length [m]
  geom::Points3 tangents;        // P x 3 unit, oriented so that the centerline arc length grows
  double length = 0.0;           // [m]
};

/// The guide-curve limits of one model in metres.
struct GuideCurveLimits {
  int widest_plane = 0;                   ///< index of the plane with the largest semi_major
  double model_length = 0.0;              ///< that section's outer half-width: cavity semi-major axis plus wall [m]
  double max_control_point_offset = 0.0;  ///< [m]
  double max_element_distance = 0.0;      ///< [m]
};

/// The limits of `params` for one model: each factor times the model length, the distance from the origin of the
/// widest plane of `planes` (largest semi_major) along its major axis to the guide-curve surface (`rays`, named
/// `surface_name`). The LM lies within the wall under the curves, so its distance to them grows with the
/// cavity's width and with the wall, and so does this length (the default stomach: 47.5 + 5.5 mm).
/// Throws std::runtime_error naming `planes_path` when that ray misses the surface.
GuideCurveLimits guide_curve_limits(const GuideCurveParams& params, const geom::PlanesFile& planes,
                                    const std::string& planes_path, const SurfaceRayCaster& rays,
                                    const std::string& surface_name);

/// Places the control points of every curve of `file` on the projection surface, given as
/// `surface` (closest points, for explicit points) and `rays` (ray hits, for parametric points;
/// see guide_curves_file.hpp),
/// fits the splines and samples them every `sample_spacing` metres (at least 8 samples).
/// `max_control_point_offset` [m] (GuideCurveLimits) bounds how far an explicit point may lie from the surface.
/// Throws std::runtime_error naming the guide-curve file and field when a plane index does not
/// exist in `planes` (`planes_path`), a ray misses the surface (`surface_name`), an explicit
/// point is too far from it, two consecutive control points coincide, or a curve does not
/// advance along the centerline.
std::vector<GuideCurve> build_guide_curves(const GuideCurvesFile& file, const geom::PlanesFile& planes,
                                           const std::string& planes_path, const CenterlineProjector& centerline,
                                           const SurfaceLocator& surface, const SurfaceRayCaster& rays,
                                           const std::string& surface_name, double sample_spacing,
                                           double max_control_point_offset);

}  // namespace gisim::fiber
