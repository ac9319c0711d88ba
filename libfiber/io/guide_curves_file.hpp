#pragma once
// The LM guide-curve file (format "gisim-lm-guide-curves", version 1; default
// data/lm_guide_curves.json). Control points are given either parametrically, so that they
// follow the geometry when it changes, or as explicit points:
//   {"plane": k, "angle_deg": a}         section plane k (1-based) of the planes file,
//   {"arc_fraction": f, "angle_deg": a}  the centerline normal plane at arc length f * L,
//   {"point": [x, y, z]}                 an explicit point [m] near the surface.
// The angle is measured in the section plane from the major axis (greater curvature, 0 deg)
// toward the minor axis (90 deg); 180 deg is the lesser curvature. A parametric point is the
// first hit of the ray from the centerline in that direction with the projection surface; an
// explicit point is moved to its closest point on the surface.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gisim::fiber {

struct ControlPointSpec {
  enum class Kind { plane, arc_fraction, point } kind = Kind::plane;
  int plane = 0;                                    // Kind::plane: 1-based plane index
  double arc_fraction = 0.0;                        // Kind::arc_fraction: in [0, 1]
  double angle = 0.0;                               // plane and arc_fraction: angle from the major axis [rad]
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // Kind::point [m]
};

struct GuideCurveSpec {
  std::string name;
  std::vector<ControlPointSpec> control_points;  // in order along the curve, at least 4
};

struct GuideCurvesFile {
  std::string path;                    // for messages
  std::vector<GuideCurveSpec> curves;  // at least 2
};

/// Reads and validates a guide-curve file (known keys only, exactly one of plane /
/// arc_fraction / point per control point, at least 2 curves of at least 4 points).
/// Plane indices are checked against the planes file later, when the points are placed.
/// Throws core::InputError "PATH: field 'a.b' = VALUE: what is allowed".
GuideCurvesFile read_guide_curves_file(const std::string& path);

}  // namespace gisim::fiber
