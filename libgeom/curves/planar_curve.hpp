#pragma once
// A smooth curve in the model's symmetry plane (y = 0), parametrised by arc length.
// The stomach centerline is one: its control points are interpolated by a cubic spline
// (Eigen's unsupported Splines module; quadratic for 3 points) and every query is by arc length s [m].

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace gisim::geom {

class PlanarCurve {
 public:
  /// control_xz: n >= 3 points (x, z) [m], consecutive points distinct. Throws on bad input.
  explicit PlanarCurve(const std::vector<Eigen::Vector2d>& control_xz);
  ~PlanarCurve();
  PlanarCurve(PlanarCurve&&) noexcept;
  PlanarCurve& operator=(PlanarCurve&&) noexcept;

  double length() const;                    // total arc length [m]
  Eigen::Vector3d point(double s) const;    // position at arc length s, y = 0 [m]
  Eigen::Vector3d tangent(double s) const;  // unit tangent (direction of increasing s)
  /// Unit in-plane normal: the tangent turned +90 degrees in the (x, z) plane, N = (-t_z, 0, t_x).
  Eigen::Vector3d left_normal(double s) const;
  /// Signed curvature [1/m]: positive when the curve turns toward left_normal.
  double curvature(double s) const;
  /// Arc length of the point of the curve nearest to p (p projected onto y = 0) [m].
  double closest_arc_length(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Monotone piecewise-cubic (Fritsch-Carlson PCHIP) interpolation of y(x) through knots with
/// strictly increasing x; no overshoot between knots, so interpolated semi-axes stay positive.
/// `flat_start` makes the slope zero at the first knot (the stomach's sections leave the fundus
/// dome's rim parallel to its axis, so wall and dome meet without a crease).
class MonotoneProfile {
 public:
  MonotoneProfile(std::vector<double> x, std::vector<double> y, bool flat_start = false);
  double value(double x) const;       // clamped to the end values outside [x0, xn]
  double derivative(double x) const;  // zero outside the knots

 private:
  std::vector<double> x_, y_, slope_;
};

}  // namespace gisim::geom
