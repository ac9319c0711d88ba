#include "libfiber/longitudinal/guide_curves.hpp"

#include <unsupported/Eigen/Splines>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gisim::fiber {

namespace {

using Spline3 = Eigen::Spline<double, 3>;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Eigen::Vector3d place_control_point(const ControlPointSpec& cp, const std::string& field, const GuideCurvesFile& file,
                                    const geom::PlanesFile& planes, const std::string& planes_path,
                                    const CenterlineProjector& centerline, const SurfaceLocator& surface,
                                    const SurfaceRayCaster& rays, const std::string& surface_name, double max_offset) {
  if (cp.kind == ControlPointSpec::Kind::point) {
    const SurfaceHit hit = surface.closest(cp.point);
    if (hit.distance > max_offset)
      throw std::runtime_error(file.path + ": field '" + field + ".point' lies " + num(hit.distance) +
                               " m from surface '" + surface_name + "'; allowed at most " + num(max_offset) +
                               " m (guide_curves.max_control_point_offset_factor x the widest section's outer "
                               "half-width)");
    return hit.point;
  }
  Eigen::Vector3d origin, tangent, major, minor;
  std::string where;
  if (cp.kind == ControlPointSpec::Kind::plane) {
    const int count = static_cast<int>(planes.planes.size());
    if (cp.plane > count)
      throw std::runtime_error(file.path + ": field '" + field + ".plane' = " + std::to_string(cp.plane) +
                               ": allowed 1.." + std::to_string(count) + " (the planes of " + planes_path + ")");
    const geom::SectionPlane& p = planes.planes[static_cast<std::size_t>(cp.plane - 1)];
    origin = p.origin;
    major = p.major_axis;
    minor = p.minor_axis;
    where = "plane " + std::to_string(cp.plane);
  } else {
    const CenterlinePoint q = centerline.at(cp.arc_fraction * planes.centerline.length);
    origin = q.point;
    section_axes_at(planes, q.s, q.tangent, major, minor);
    where = "arc_fraction " + num(cp.arc_fraction);
  }
  const Eigen::Vector3d direction = std::cos(cp.angle) * major + std::sin(cp.angle) * minor;
  Eigen::Vector3d hit;
  if (!rays.first_hit(origin, direction, hit))
    throw std::runtime_error(file.path + ": field '" + field + "': the ray from the centerline at " + where +
                             ", angle " + num(cp.angle * 180.0 / M_PI) + " deg does not reach surface '" +
                             surface_name + "'");
  return hit;
}

}  // namespace

GuideCurveLimits guide_curve_limits(const GuideCurveParams& params, const geom::PlanesFile& planes,
                                    const std::string& planes_path, const SurfaceRayCaster& rays,
                                    const std::string& surface_name) {
  GuideCurveLimits limits;
  const geom::SectionPlane* widest = nullptr;
  for (const auto& p : planes.planes)
    if (widest == nullptr || p.semi_major > widest->semi_major) widest = &p;
  if (widest == nullptr) throw std::runtime_error(planes_path + ": field 'planes': no plane to size the model by");
  Eigen::Vector3d hit;
  if (!rays.first_hit(widest->origin, widest->major_axis, hit))
    throw std::runtime_error(planes_path + ": field 'planes[" + std::to_string(widest->index - 1) +
                             "]': the ray from the widest plane's origin along its major axis does not reach "
                             "surface '" +
                             surface_name + "', whose distance sizes the guide-curve limits");
  limits.widest_plane = widest->index;
  limits.model_length = (hit - widest->origin).norm();
  limits.max_control_point_offset = params.max_control_point_offset_factor * limits.model_length;
  limits.max_element_distance = params.max_element_distance_factor * limits.model_length;
  return limits;
}

std::vector<GuideCurve> build_guide_curves(const GuideCurvesFile& file, const geom::PlanesFile& planes,
                                           const std::string& planes_path, const CenterlineProjector& centerline,
                                           const SurfaceLocator& surface, const SurfaceRayCaster& rays,
                                           const std::string& surface_name, double sample_spacing,
                                           double max_control_point_offset) {
  std::vector<GuideCurve> curves;
  for (std::size_t c = 0; c < file.curves.size(); ++c) {
    const GuideCurveSpec& spec = file.curves[c];
    const std::string field = "curves[" + std::to_string(c) + "]";
    GuideCurve curve;
    curve.name = spec.name;
    const long k = static_cast<long>(spec.control_points.size());
    curve.control_points.resize(k, 3);
    for (long j = 0; j < k; ++j)
      curve.control_points.row(j) =
          place_control_point(spec.control_points[static_cast<std::size_t>(j)],
                              field + ".control_points[" + std::to_string(j) + "]", file, planes, planes_path,
                              centerline, surface, rays, surface_name, max_control_point_offset)
              .transpose();
    for (long j = 0; j + 1 < k; ++j)
      if ((curve.control_points.row(j + 1) - curve.control_points.row(j)).norm() < 1e-9)
        throw std::runtime_error(file.path + ": field '" + field + ".control_points': points " + std::to_string(j) +
                                 " and " + std::to_string(j + 1) + " coincide on surface '" + surface_name +
                                 "'; a spline needs distinct consecutive points");

    const Eigen::MatrixXd pts = curve.control_points.transpose();  // 3 x K, Eigen's layout
    const Spline3 spline = Eigen::SplineFitting<Spline3>::Interpolate(pts, std::min<long>(3, k - 1));

    // Arc length as a function of the spline parameter, tabulated finely enough that the
    // chordal error is far below the sample spacing.
    const long fine = std::max<long>(2000, 50 * k);
    Eigen::VectorXd u(fine + 1), arc(fine + 1);
    Eigen::Vector3d prev = spline(0.0);
    arc(0) = 0.0;
    for (long i = 0; i <= fine; ++i) {
      u(i) = static_cast<double>(i) / static_cast<double>(fine);
      const Eigen::Vector3d p = spline(u(i));
      if (i > 0) arc(i) = arc(i - 1) + (p - prev).norm();
      prev = p;
    }
    curve.length = arc(fine);
    const long samples = std::max<long>(8, static_cast<long>(std::ceil(curve.length / sample_spacing)) + 1);
    curve.samples.resize(samples, 3);
    curve.tangents.resize(samples, 3);
    long i = 0;
    for (long j = 0; j < samples; ++j) {
      const double target = curve.length * static_cast<double>(j) / static_cast<double>(samples - 1);
      while (i + 1 < fine && arc(i + 1) < target) ++i;
      const double t = std::clamp((target - arc(i)) / std::max(arc(i + 1) - arc(i), 1e-300), 0.0, 1.0);
      const double uj = (1 - t) * u(i) + t * u(i + 1);
      const auto d = spline.derivatives(uj, 1);
      curve.samples.row(j) = d.col(0).matrix().transpose();
      curve.tangents.row(j) = d.col(1).matrix().normalized().transpose();
    }

    const double s_first = centerline.project(curve.samples.row(0).transpose()).s;
    const double s_last = centerline.project(curve.samples.row(samples - 1).transpose()).s;
    if (std::abs(s_last - s_first) < 1e-6 * planes.centerline.length)
      throw std::runtime_error(file.path + ": field '" + field +
                               ".control_points': the curve does not advance along the centerline "
                               "(its ends project to the same arc length)");
    if (s_last < s_first) {
      curve.samples = curve.samples.colwise().reverse().eval();
      curve.tangents = -curve.tangents.colwise().reverse().eval();
    }
    curves.push_back(std::move(curve));
  }
  return curves;
}

}  // namespace gisim::fiber
