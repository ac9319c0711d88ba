// Curve and section maths against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "libgeom/curves/planar_curve.hpp"

using namespace gisim::geom;

namespace {
std::vector<Eigen::Vector2d> arc_points(double radius, double angle, int n) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i <= n; ++i) {
    const double t = angle * i / n;
    p.emplace_back(radius * std::sin(t), radius * (1 - std::cos(t)));
  }
  return p;
}
}  // namespace

TEST(PlanarCurve, StraightLineLengthIsExact) {
  PlanarCurve line({{0, 0}, {0.03, 0.04}, {0.06, 0.08}, {0.09, 0.12}});
  EXPECT_NEAR(line.length(), 0.15, 1e-12);
  const Eigen::Vector3d p = line.point(0.05);
  EXPECT_NEAR(p.x(), 0.03, 1e-9);
  EXPECT_NEAR(p.z(), 0.04, 1e-9);
  EXPECT_NEAR(p.y(), 0.0, 0.0);
  EXPECT_NEAR(line.curvature(0.07), 0.0, 1e-9);
}

TEST(PlanarCurve, CircularArcLengthAndCurvatureMatchClosedForm) {
  const double R = 0.05, angle = 2.0;  // rad
  PlanarCurve arc(arc_points(R, angle, 24));
  EXPECT_NEAR(arc.length() / (R * angle), 1.0, 2e-5);
  for (double f : {0.2, 0.5, 0.8}) EXPECT_NEAR(arc.curvature(f * arc.length()) * R, 1.0, 2e-3);
  // Tangent at arc length s turns by s / R.
  const double s = 0.6 * arc.length();
  const Eigen::Vector3d t = arc.tangent(s);
  EXPECT_NEAR(std::atan2(t.z(), t.x()), s / R, 1e-4);
  EXPECT_NEAR(t.norm(), 1.0, 1e-12);
}

TEST(PlanarCurve, ArcLengthParametrisationIsUniform) {
  PlanarCurve arc(arc_points(0.05, 2.5, 10));
  const double L = arc.length();
  for (int i = 0; i < 10; ++i) {
    const double s0 = L * i / 10, s1 = L * (i + 1) / 10;
    double chord_sum = 0;
    for (int k = 0; k < 100; ++k)
      chord_sum += (arc.point(s0 + (s1 - s0) * (k + 1) / 100) - arc.point(s0 + (s1 - s0) * k / 100)).norm();
    EXPECT_NEAR(chord_sum, s1 - s0, 1e-6 * L);
  }
}

TEST(PlanarCurve, ClosestArcLengthInvertsPoint) {
  PlanarCurve arc(arc_points(0.08, 1.5, 12));
  for (double f : {0.0, 0.13, 0.5, 0.91, 1.0}) {
    const double s = f * arc.length();
    const Eigen::Vector3d off = arc.point(s) + 0.01 * arc.left_normal(s) + Eigen::Vector3d(0, 0.02, 0);
    EXPECT_NEAR(arc.closest_arc_length(off), s, 1e-6);
  }
}

TEST(PlanarCurve, RejectsCoincidentControlPoints) {
  EXPECT_THROW(PlanarCurve({{0, 0}, {0, 0}, {1, 1}}), std::invalid_argument);
  EXPECT_THROW(PlanarCurve({{0, 0}, {1, 1}}), std::invalid_argument);
}

TEST(MonotoneProfile, ReproducesLinesAndDoesNotOvershoot) {
  MonotoneProfile line({0, 1, 3, 4}, {1, 3, 7, 9});
  for (double x : {0.3, 1.7, 3.9}) {
    EXPECT_NEAR(line.value(x), 1 + 2 * x, 1e-12);
    EXPECT_NEAR(line.derivative(x), 2.0, 1e-12);
  }
  // A step: values stay within the neighbouring knot values everywhere.
  MonotoneProfile step({0, 1, 2, 3, 4}, {1, 1, 5, 5, 5});
  for (int i = 0; i <= 400; ++i) {
    const double v = step.value(4.0 * i / 400);
    EXPECT_GE(v, 1.0 - 1e-12);
    EXPECT_LE(v, 5.0 + 1e-12);
  }
  EXPECT_DOUBLE_EQ(step.value(-1), 1.0);
  EXPECT_DOUBLE_EQ(step.value(9), 5.0);
}

TEST(MonotoneProfile, FlatStartHasZeroSlopeAndStaysMonotone) {
  MonotoneProfile p({0, 1, 2, 3}, {1, 2, 4, 5}, true);
  EXPECT_NEAR((p.value(1e-6) - p.value(0)) / 1e-6, 0.0, 1e-5);
  double previous = p.value(0);
  for (int i = 1; i <= 300; ++i) {
    const double v = p.value(3.0 * i / 300);
    EXPECT_GE(v, previous - 1e-12);
    previous = v;
  }
  EXPECT_NEAR(p.value(2), 4.0, 1e-12);
}
