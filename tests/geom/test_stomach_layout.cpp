// Section planes and guide curves on constructed shapes with known answers.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "libgeom/stomach/geometry_params.hpp"
#include "libgeom/stomach/stomach_layout.hpp"

using namespace gisim::geom;

namespace {
constexpr double kPi = 3.14159265358979323846;

/// A stomach whose centerline is a circular arc of radius R turning by `angle`, with constant
/// circular sections of radius a: its guide curves are concentric arcs.
StomachParams torus_stomach(double R, double angle, double a) {
  StomachParams p;
  for (int i = 0; i <= 30; ++i) {
    const double t = angle * i / 30;
    // Start heading down (-z) and turn toward +x, so the lesser side (inside) is +x.
    p.centerline_xz.emplace_back(R - R * std::cos(t), -R * std::sin(t));
  }
  p.fundus_cap_depth = 0.02;
  for (int i = 0; i < 14; ++i) {
    SectionParams s;
    s.name = "plane_" + std::to_string(i + 1);
    s.position = i / 13.0;
    s.semi_major = s.semi_minor = a;
    s.cm_thickness = p.cm_thickness;
    s.lm_thickness = p.lm_thickness;
    p.sections.push_back(s);
  }
  return p;
}
}  // namespace

TEST(StomachLayout, PlaneFramesAreOrthonormalAndNormalFollowsCenterline) {
  const StomachLayout layout(torus_stomach(0.1, 1.2, 0.03), "test");
  for (const auto& p : layout.planes()) {
    EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR(p.major_axis.norm(), 1.0, 1e-12);
    EXPECT_NEAR(p.minor_axis.norm(), 1.0, 1e-12);
    EXPECT_NEAR(p.normal.dot(p.major_axis), 0.0, 1e-12);
    EXPECT_NEAR(p.normal.dot(p.minor_axis), 0.0, 1e-12);
    EXPECT_NEAR(p.major_axis.dot(p.minor_axis), 0.0, 1e-12);
    EXPECT_NEAR(p.normal.cross(p.major_axis).dot(p.minor_axis), 1.0, 1e-12);  // right-handed
    // The normal is the centerline's tangent: compare with a central difference of the centre.
    const double h = 1e-5, s = std::min(std::max(p.arc_length, layout.cap_depth() + h), layout.total_length() - h);
    const Eigen::Vector3d fd = (layout.center(s + h) - layout.center(s - h)) / (2 * h);
    EXPECT_NEAR(fd.normalized().dot(layout.tangent(s)), 1.0, 1e-8);
  }
  EXPECT_NEAR(layout.plane(1).arc_length, 0.02, 1e-12);
  EXPECT_NEAR(layout.planes().back().arc_length, 0.02 + 0.1 * 1.2, 1e-5);
}

TEST(StomachLayout, GuideCurvesOfATorusSectionAreConcentricArcs) {
  const double R = 0.1, angle = 1.2, a = 0.03;
  StomachParams params = torus_stomach(R, angle, a);
  params.pylorus_plane = 14;
  const StomachLayout layout(params, "test");
  const double junction = 0.0;  // cardia at plane 1's lesser point: the lesser curve has no dome part
  const Table1Figures t = design_table1(layout, params, junction);
  EXPECT_NEAR(t.lesser_curvature / ((R - a) * angle), 1.0, 1e-4);
  // Greater: the whole half-ellipse profile of the dome (semi-axes a and cap depth c) plus the outer arc.
  const double c = params.fundus_cap_depth;
  const double h = std::pow((a - c) / (a + c), 2);
  const double half_ellipse = kPi / 2 * (a + c) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));  // Ramanujan
  EXPECT_NEAR(t.greater_curvature / ((R + a) * angle + half_ellipse), 1.0, 1e-4);
  EXPECT_NEAR(t.centerline, c + R * angle, 1e-5);
  // Volume: a torus section plus the half-spheroid dome.
  EXPECT_NEAR(t.cavity_volume / (kPi * a * a * R * angle + 2.0 / 3.0 * kPi * a * a * c), 1.0, 1e-4);
  EXPECT_NEAR(t.widest_diameter, 2 * a, 1e-12);
}

TEST(StomachLayout, RejectsSectionsWiderThanTheBend) {
  // Radius of curvature 0.05 m; a 0.05 m semi-axis plus the wall folds the sections over.
  try {
    StomachLayout layout(torus_stomach(0.05, 1.0, 0.05), "params.json");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("params.json: stomach.sections["), std::string::npos) << m;
    EXPECT_NE(m.find("self-intersect"), std::string::npos) << m;
  }
}

TEST(StomachLayout, DefaultFundusRisesAboveTheEsophagealInlet) {
  const GeometryParams p = read_geometry_params(std::string(GISIM_DATA_DIR) + "/stomach.json");
  const StomachLayout layout(p.stomach, p.source);
  const Eigen::Vector3d cardia = layout.dome_point(p.esophagus.junction_angle);
  double top = -1e9;
  for (int i = 0; i <= 1000; ++i) top = std::max(top, layout.dome_point(kPi * i / 1000).z());
  EXPECT_GT(top - cardia.z(), 0.01);  // the fundus dome stands at least 1 cm above the cardia
  // The cardia lies on the lesser side of the dome, the highest point toward the greater side.
  EXPECT_LT(p.esophagus.junction_angle, kPi / 2);
}
