#pragma once
// The stomach's construction geometry, derived from its parameters: the centerline, the 14
// section planes normal to it with their elliptical sections, and the lesser- and
// greater-curvature guide curves. Arc length s is measured from the fundus apex (s = 0), so
// plane 1 sits at s = fundus_cap_depth.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "libgeom/curves/planar_curve.hpp"
#include "libgeom/stomach/geometry_params.hpp"

namespace gisim::geom {

struct SectionPlane {
  int index = 0;  // 1-based
  std::string name;
  Eigen::Vector3d origin, normal, major_axis,
      minor_axis;                             // normal = centerline tangent; major toward greater curvature
  double semi_major = 0, semi_minor = 0;      // cavity (inner) semi-axes [m]
  double arc_length = 0;                      // s from the fundus apex [m]
  double cm_thickness = 0, lm_thickness = 0;  // wall layers at this plane [m]
};

class StomachLayout {
 public:
  /// Validates feasibility (sections must not overlap where the centerline bends) and throws
  /// std::runtime_error naming params.source and the offending field otherwise.
  StomachLayout(const StomachParams& params, const std::string& source);

  const std::vector<SectionPlane>& planes() const { return planes_; }
  const SectionPlane& plane(int index) const { return planes_.at(index - 1); }
  const PlanarCurve& centerline() const { return centerline_; }
  double cap_depth() const { return cap_depth_; }
  int pylorus_plane() const { return pylorus_plane_; }
  /// Arc length from the apex to the last plane [m].
  double total_length() const { return cap_depth_ + centerline_.length(); }

  /// Point, unit tangent and frame at arc length s (s >= cap_depth: on the spline; below it:
  /// on the straight cap axis, which continues plane 1's normal backwards to the apex).
  Eigen::Vector3d center(double s) const;
  Eigen::Vector3d tangent(double s) const;
  Eigen::Vector3d major_axis(double s) const;  // in-plane unit vector toward greater curvature
  double semi_major(double s) const;           // interpolated cavity semi-axes between planes [m]
  double semi_minor(double s) const;
  double cm_thickness(double s) const;  // interpolated like the semi-axes [m]
  double lm_thickness(double s) const;
  /// The section at any arc length between plane 1 and the last plane (index 0, no name):
  /// frame from the centerline, semi-axes and wall from the monotone profiles.
  SectionPlane section_at(double s) const;
  Eigen::Vector3d lesser_point(double s) const;   // cavity boundary in the symmetry plane, lesser side
  Eigen::Vector3d greater_point(double s) const;  // ... greater side
  /// Point of the fundus dome's profile in the symmetry plane at angle psi [rad]: psi = 0 is
  /// plane 1's lesser-curvature point, pi/2 the apex, pi plane 1's greater-curvature point.
  Eigen::Vector3d dome_point(double psi) const;
  /// Dome angle psi of a point above plane 1 (inverse of dome_point for points on the profile).
  double dome_angle(const Eigen::Vector3d& p) const;

 private:
  PlanarCurve centerline_;
  double cap_depth_;
  int pylorus_plane_;
  std::vector<SectionPlane> planes_;
  MonotoneProfile semi_major_, semi_minor_, cm_thickness_, lm_thickness_;
};

/// Table 1 of the paper: the figures the default model must reproduce.
/// The curvatures are measured in the symmetry plane on the cavity wall, anatomically: the
/// lesser from the cardia (the esophageal junction on the fundus dome) down the inside of the
/// bend to the pylorus plane, the greater from the cardia over the fundus and down the outside
/// to the pylorus plane; the centerline from the fundus apex to the pylorus plane.
struct Table1Figures {
  double lesser_curvature = 0;                // [m]
  double greater_curvature = 0;               // [m]
  double centerline = 0;                      // [m]
  double cavity_volume = 0;                   // [m^3]
  double widest_diameter = 0;                 // largest section major diameter [m]
  double pyloric_diameter = 0;                // inner diameter at the pylorus plane (mean of both axes) [m]
  double cm_thickness = 0, lm_thickness = 0;  // [m]
};

/// Design cavity volume [m^3]: the swept section area from plane 1 to the last plane (midpoint quadrature in arc
/// length, 4000 steps) plus the half-spheroid fundus dome.
double design_cavity_volume(const StomachLayout& layout);

/// Design volume of the wall (CM + LM) from the fundus apex to the pylorus plane [m^3]: the area between each
/// section's cavity ellipse and the ellipse grown by the wall's reach in the section plane (thickness over the
/// cosine of the wall's inclination to the plane), swept along the centerline (midpoint quadrature, 4000 steps),
/// plus the dome's two half-spheroidal shells. The CAD's eccentricity and bend corrections are left out.
double design_wall_volume(const StomachLayout& layout);

/// The Table 1 figures of the construction curves (quadrature of the guide curves and of the
/// swept section area, plus the fundus dome), before any CAD or meshing.
/// `junction_angle`: dome angle psi of the cardia [rad] (EsophagusParams::junction_angle).
Table1Figures design_table1(const StomachLayout& layout, const StomachParams& params, double junction_angle);

}  // namespace gisim::geom
