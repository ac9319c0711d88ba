#include "libgeom/stomach/stomach_layout.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace gisim::geom {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> plane_arc_lengths(const StomachParams& p, double spline_length) {
  std::vector<double> s;
  for (const auto& sec : p.sections) s.push_back(p.fundus_cap_depth + sec.position * spline_length);
  return s;
}

std::vector<double> collect(const StomachParams& p, double SectionParams::*field) {
  std::vector<double> v;
  for (const auto& sec : p.sections) v.push_back(sec.*field);
  return v;
}

double curve_length(const std::function<Eigen::Vector3d(double)>& f, double s0, double s1, int n) {
  double length = 0;
  Eigen::Vector3d prev = f(s0);
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d next = f(s0 + (s1 - s0) * i / n);
    length += (next - prev).norm();
    prev = next;
  }
  return length;
}

}  // namespace

StomachLayout::StomachLayout(const StomachParams& params, const std::string& source)
    : centerline_([&] {
        try {
          return PlanarCurve(params.centerline_xz);
        } catch (const std::invalid_argument& e) {
          throw std::runtime_error(source + ": stomach.centerline_xz: " + e.what());
        }
      }()),
      cap_depth_(params.fundus_cap_depth),
      pylorus_plane_(params.pylorus_plane),
      semi_major_(plane_arc_lengths(params, centerline_.length()), collect(params, &SectionParams::semi_major), true),
      semi_minor_(plane_arc_lengths(params, centerline_.length()), collect(params, &SectionParams::semi_minor), true),
      cm_thickness_(plane_arc_lengths(params, centerline_.length()), collect(params, &SectionParams::cm_thickness)),
      lm_thickness_(plane_arc_lengths(params, centerline_.length()), collect(params, &SectionParams::lm_thickness)) {
  const auto s_planes = plane_arc_lengths(params, centerline_.length());
  for (std::size_t i = 0; i < params.sections.size(); ++i) {
    const auto& sec = params.sections[i];
    SectionPlane pl;
    pl.index = static_cast<int>(i) + 1;
    pl.name = sec.name;
    pl.arc_length = s_planes[i];
    pl.origin = center(pl.arc_length);
    pl.normal = tangent(pl.arc_length);
    pl.major_axis = major_axis(pl.arc_length);
    pl.minor_axis = pl.normal.cross(pl.major_axis);
    pl.semi_major = sec.semi_major;
    pl.semi_minor = sec.semi_minor;
    pl.cm_thickness = sec.cm_thickness;
    pl.lm_thickness = sec.lm_thickness;
    planes_.push_back(pl);
  }

  // Sections normal to a bending centerline overlap on the inner side when the in-plane
  // half-width (cavity plus wall) exceeds the local radius of curvature.
  const int samples = 2000;
  for (int k = 0; k <= samples; ++k) {
    const double u = centerline_.length() * k / samples;
    const double s = cap_depth_ + u;
    double wall = params.cm_thickness + params.lm_thickness;
    for (const auto& pl : planes_) wall = std::max(wall, pl.cm_thickness + pl.lm_thickness);
    const double half_width = semi_major(s) + wall;
    const double kappa = std::abs(centerline_.curvature(u));
    if (half_width * kappa > 0.95) {
      int after = 1;
      while (after < static_cast<int>(planes_.size()) && planes_[after].arc_length < s) ++after;
      std::ostringstream m;
      m << source << ": stomach.sections[" << after - 1 << ".." << after << "] self-intersect near s = " << s
        << " m: section half-width with wall " << half_width
        << " m exceeds 95% of the centerline's radius of curvature " << 1.0 / kappa
        << " m there; reduce semi_major or straighten stomach.centerline_xz";
      throw std::runtime_error(m.str());
    }
  }
}

Eigen::Vector3d StomachLayout::center(double s) const {
  if (s >= cap_depth_) return centerline_.point(s - cap_depth_);
  return centerline_.point(0) - (cap_depth_ - s) * centerline_.tangent(0);
}

Eigen::Vector3d StomachLayout::tangent(double s) const { return centerline_.tangent(std::max(s - cap_depth_, 0.0)); }

Eigen::Vector3d StomachLayout::major_axis(double s) const {
  // Toward the greater curvature: opposite the tangent turned +90 degrees, since the default
  // centerline turns that way (the lesser curvature is on the inside of the bend).
  return -centerline_.left_normal(std::max(s - cap_depth_, 0.0));
}

double StomachLayout::semi_major(double s) const { return semi_major_.value(s); }
double StomachLayout::cm_thickness(double s) const { return cm_thickness_.value(s); }
double StomachLayout::lm_thickness(double s) const { return lm_thickness_.value(s); }

SectionPlane StomachLayout::section_at(double s) const {
  SectionPlane p;
  p.arc_length = s;
  p.origin = center(s);
  p.normal = tangent(s);
  p.major_axis = major_axis(s);
  p.minor_axis = p.normal.cross(p.major_axis);
  p.semi_major = semi_major(s);
  p.semi_minor = semi_minor(s);
  p.cm_thickness = cm_thickness(s);
  p.lm_thickness = lm_thickness(s);
  return p;
}
double StomachLayout::semi_minor(double s) const { return semi_minor_.value(s); }

Eigen::Vector3d StomachLayout::lesser_point(double s) const { return center(s) - semi_major(s) * major_axis(s); }
Eigen::Vector3d StomachLayout::greater_point(double s) const { return center(s) + semi_major(s) * major_axis(s); }

Eigen::Vector3d StomachLayout::dome_point(double psi) const {
  const auto& p1 = planes_.front();
  return p1.origin - p1.semi_major * std::cos(psi) * p1.major_axis - cap_depth_ * std::sin(psi) * p1.normal;
}

double StomachLayout::dome_angle(const Eigen::Vector3d& p) const {
  const auto& p1 = planes_.front();
  const Eigen::Vector3d d = p - p1.origin;
  return std::atan2(-d.dot(p1.normal) / cap_depth_, -d.dot(p1.major_axis) / p1.semi_major);
}

double design_cavity_volume(const StomachLayout& layout) {
  // Sections are normal to the centerline and centred on it, so the swept volume is the
  // integral of the section area (the first moment about the centerline vanishes).
  const double s1 = layout.plane(1).arc_length, s_end = layout.planes().back().arc_length;
  const int n = 4000;
  double volume = 0;
  for (int i = 0; i < n; ++i) {
    const double s = s1 + (s_end - s1) * (i + 0.5) / n;
    volume += kPi * layout.semi_major(s) * layout.semi_minor(s) * (s_end - s1) / n;
  }
  const auto& p1 = layout.plane(1);
  return volume + 2.0 / 3.0 * kPi * p1.semi_major * p1.semi_minor * layout.cap_depth();
}

double design_wall_volume(const StomachLayout& layout) {
  const double s1 = layout.plane(1).arc_length, sp = layout.plane(layout.pylorus_plane()).arc_length;
  const int n = 4000;
  const double h = 1e-4;  // [m], the CAD's step for the wall's inclination
  double volume = 0;
  for (int i = 0; i < n; ++i) {
    const double s = s1 + (sp - s1) * (i + 0.5) / n;
    const double a = layout.semi_major(s), b = layout.semi_minor(s);
    const double da = (layout.semi_major(s + h) - layout.semi_major(s - h)) / (2 * h);
    const double db = (layout.semi_minor(s + h) - layout.semi_minor(s - h)) / (2 * h);
    // A wall of normal thickness t crosses the section plane over t / cos(inclination), as the CAD builds it.
    const double t = layout.cm_thickness(s) + layout.lm_thickness(s);
    volume += kPi * ((a + t * std::sqrt(1 + da * da)) * (b + t * std::sqrt(1 + db * db)) - a * b) * (sp - s1) / n;
  }
  // The dome's shells grow its semi-axes (plane 1's circle and the cap depth) by the wall at plane 1.
  const auto& p1 = layout.plane(1);
  const double a = p1.semi_major, c = layout.cap_depth(), t = p1.cm_thickness + p1.lm_thickness;
  return volume + 2.0 / 3.0 * kPi * ((a + t) * (a + t) * (c + t) - a * a * c);
}

Table1Figures design_table1(const StomachLayout& layout, const StomachParams& params, double junction_angle) {
  Table1Figures t;
  const double s1 = layout.plane(1).arc_length, sp = layout.plane(layout.pylorus_plane()).arc_length;
  const int n = 4000;
  auto dome = [&](double psi) { return layout.dome_point(psi); };
  t.lesser_curvature = curve_length(dome, junction_angle, 0.0, n) +
                       curve_length([&](double s) { return layout.lesser_point(s); }, s1, sp, n);
  t.greater_curvature = curve_length(dome, junction_angle, kPi, n) +
                        curve_length([&](double s) { return layout.greater_point(s); }, s1, sp, n);
  t.centerline = sp;
  t.cavity_volume = design_cavity_volume(layout);
  for (const auto& pl : layout.planes())
    if (pl.index <= layout.pylorus_plane()) t.widest_diameter = std::max(t.widest_diameter, 2 * pl.semi_major);
  const auto& pp = layout.plane(layout.pylorus_plane());
  t.pyloric_diameter = pp.semi_major + pp.semi_minor;
  t.cm_thickness = params.cm_thickness;
  t.lm_thickness = params.lm_thickness;
  return t;
}

}  // namespace gisim::geom
