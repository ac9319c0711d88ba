#include "libgeom/curves/planar_curve.hpp"

#include <unsupported/Eigen/Splines>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gisim::geom {

namespace {
constexpr int kArcTableIntervals = 8192;
}

struct PlanarCurve::Impl {
  Eigen::Spline<double, 2> spline;
  std::vector<double> u_table, s_table;  // arc length at uniformly spaced spline parameters

  Eigen::Matrix<double, 2, 3> derivatives(double u) const { return spline.derivatives(std::clamp(u, 0.0, 1.0), 2); }
  double speed(double u) const { return derivatives(u).col(1).norm(); }

  double parameter_at(double s) const {
    s = std::clamp(s, 0.0, s_table.back());
    const auto it = std::upper_bound(s_table.begin(), s_table.end(), s);
    const std::size_t i = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - s_table.begin(), 1), s_table.size() - 1);
    const double w = (s - s_table[i - 1]) / (s_table[i] - s_table[i - 1]);
    double u = u_table[i - 1] + w * (u_table[i] - u_table[i - 1]);
    // One Newton step on s(u) - s = 0 using the local table value as the base.
    const double s_here = s_table[i - 1] + w * (s_table[i] - s_table[i - 1]);
    u += (s - s_here) / speed(u);
    return std::clamp(u, 0.0, 1.0);
  }
};

PlanarCurve::PlanarCurve(const std::vector<Eigen::Vector2d>& control_xz) : impl_(std::make_unique<Impl>()) {
  if (control_xz.size() < 3) throw std::invalid_argument("a curve needs at least 3 control points");
  Eigen::Matrix2Xd pts(2, static_cast<long>(control_xz.size()));
  for (std::size_t i = 0; i < control_xz.size(); ++i) {
    if (!control_xz[i].allFinite())
      throw std::invalid_argument("control point " + std::to_string(i) + " is not finite");
    if (i > 0 && (control_xz[i] - control_xz[i - 1]).norm() <= 1e-9)
      throw std::invalid_argument("control points " + std::to_string(i - 1) + " and " + std::to_string(i) +
                                  " coincide");
    pts.col(static_cast<long>(i)) = control_xz[i];
  }
  Eigen::RowVectorXd knots;
  Eigen::ChordLengths(pts, knots);
  // Cubic where there are enough points; Eigen needs n > degree to interpolate.
  const int degree = std::min<int>(3, static_cast<int>(control_xz.size()) - 1);
  impl_->spline = Eigen::SplineFitting<Eigen::Spline<double, 2>>::Interpolate(pts, degree, knots);

  // Arc-length table by Simpson's rule on each of many small parameter intervals.
  impl_->u_table.resize(kArcTableIntervals + 1);
  impl_->s_table.resize(kArcTableIntervals + 1);
  impl_->u_table[0] = 0.0;
  impl_->s_table[0] = 0.0;
  for (int i = 1; i <= kArcTableIntervals; ++i) {
    const double u0 = double(i - 1) / kArcTableIntervals, u1 = double(i) / kArcTableIntervals;
    const double ds = (u1 - u0) / 6.0 * (impl_->speed(u0) + 4.0 * impl_->speed(0.5 * (u0 + u1)) + impl_->speed(u1));
    impl_->u_table[i] = u1;
    impl_->s_table[i] = impl_->s_table[i - 1] + ds;
  }
}

PlanarCurve::~PlanarCurve() = default;
PlanarCurve::PlanarCurve(PlanarCurve&&) noexcept = default;
PlanarCurve& PlanarCurve::operator=(PlanarCurve&&) noexcept = default;

double PlanarCurve::length() const { return impl_->s_table.back(); }

Eigen::Vector3d PlanarCurve::point(double s) const {
  const Eigen::Vector2d p = impl_->derivatives(impl_->parameter_at(s)).col(0);
  return {p.x(), 0.0, p.y()};
}

Eigen::Vector3d PlanarCurve::tangent(double s) const {
  const Eigen::Vector2d d = impl_->derivatives(impl_->parameter_at(s)).col(1).normalized();
  return {d.x(), 0.0, d.y()};
}

Eigen::Vector3d PlanarCurve::left_normal(double s) const {
  const Eigen::Vector3d t = tangent(s);
  return {-t.z(), 0.0, t.x()};
}

double PlanarCurve::curvature(double s) const {
  const auto d = impl_->derivatives(impl_->parameter_at(s));
  const Eigen::Vector2d d1 = d.col(1), d2 = d.col(2);
  return (d1.x() * d2.y() - d1.y() * d2.x()) / std::pow(d1.norm(), 3);
}

double PlanarCurve::closest_arc_length(const Eigen::Vector3d& p) const {
  // Coarse scan over the arc-length table, then golden-section refinement in the bracket.
  const Eigen::Vector2d q(p.x(), p.z());
  auto dist2 = [&](double s) {
    const Eigen::Vector3d c = point(s);
    return (Eigen::Vector2d(c.x(), c.z()) - q).squaredNorm();
  };
  const int n = 256;
  const double L = length();
  int best = 0;
  double best_d = dist2(0.0);
  for (int i = 1; i <= n; ++i) {
    const double d = dist2(L * i / n);
    if (d < best_d) best_d = d, best = i;
  }
  double lo = L * std::max(best - 1, 0) / n, hi = L * std::min(best + 1, n) / n;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (dist2(a) < dist2(b))
      hi = b;
    else
      lo = a;
  }
  return 0.5 * (lo + hi);
}

MonotoneProfile::MonotoneProfile(std::vector<double> x, std::vector<double> y, bool flat_start)
    : x_(std::move(x)), y_(std::move(y)) {
  const std::size_t n = x_.size();
  if (n < 2 || y_.size() != n) throw std::invalid_argument("a profile needs at least 2 knots and one value per knot");
  for (std::size_t i = 1; i < n; ++i)
    if (!(x_[i] > x_[i - 1])) throw std::invalid_argument("profile knots must be strictly increasing");
  std::vector<double> delta(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) delta[i] = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
  slope_.assign(n, 0.0);
  slope_[0] = flat_start ? 0.0 : delta[0];
  slope_[n - 1] = delta[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (delta[i - 1] * delta[i] <= 0.0) continue;  // local extremum: flat, so no overshoot
    const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
    const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
    slope_[i] = (w0 + w1) / (w0 / delta[i - 1] + w1 / delta[i]);
  }
}

double MonotoneProfile::value(double x) const {
  if (x <= x_.front()) return y_.front();
  if (x >= x_.back()) return y_.back();
  const std::size_t i = std::upper_bound(x_.begin(), x_.end(), x) - x_.begin() - 1;
  const double h = x_[i + 1] - x_[i], t = (x - x_[i]) / h;
  const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
  const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
  return h00 * y_[i] + h10 * h * slope_[i] + h01 * y_[i + 1] + h11 * h * slope_[i + 1];
}

double MonotoneProfile::derivative(double x) const {
  if (x <= x_.front() || x >= x_.back()) return 0.0;
  const std::size_t i = std::upper_bound(x_.begin(), x_.end(), x) - x_.begin() - 1;
  const double h = x_[i + 1] - x_[i], t = (x - x_[i]) / h;
  const double d00 = 6 * t * t - 6 * t, d10 = 3 * t * t - 4 * t + 1;
  const double d01 = -6 * t * t + 6 * t, d11 = 3 * t * t - 2 * t;
  return (d00 * y_[i] + d01 * y_[i + 1]) / h + d10 * slope_[i] + d11 * slope_[i + 1];
}

}  // namespace gisim::geom
