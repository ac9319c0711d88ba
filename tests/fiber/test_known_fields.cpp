// Fiber fields with analytic answers: a thick straight tube (circumferential CM, axial LM, arc
// length = z, bands |z - z_k| <= w) and a quarter torus (CM fibers in the section planes).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "analytic_meshes.hpp"
#include "libfiber/assign/fiber_assign.hpp"
#include "libfiber/geometry/centerline_projector.hpp"
#include "libfiber/geometry/surface_locator.hpp"
#include "libfiber/longitudinal/guide_curves.hpp"
#include "libgeom/mesh/msh_io.hpp"

namespace gisim::fiber::test {
namespace {

double degrees(double radians) { return radians * 180.0 / M_PI; }
// Angle between two fiber directions, f ~ -f [deg].
double fiber_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return degrees(std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))));
}

struct FiberRun {
  geom::TetMesh mesh;
  geom::PlanesFile planes;
  FiberParams params;
  GuideCurvesFile curves;
  FiberField field;
};

FiberRun run_library(const MeshFiles& files) {
  FiberRun r;
  r.mesh = geom::read_msh(files.mesh);
  r.planes = geom::read_planes_file(files.planes);
  r.params = read_fiber_params(default_params());
  r.curves = read_guide_curves_file(files.guide_curves);
  FiberInputs in{&r.mesh, &r.planes, &r.params, &r.curves, files.mesh, files.planes, default_params()};
  r.field = assign_fibers(in, [](const std::string&) {});
  return r;
}

const FiberRun& tube_run() {
  static const FiberRun run = run_library(tube_files(work_dir(), TubeShape{}));
  return run;
}

const FiberRun& torus_run() {
  static const FiberRun run = run_library(torus_files(work_dir(), TorusShape{}));
  return run;
}

// Largest angle [deg] between the fiber and `expected(centroid)` over the elements of a layer.
template <class Expected>
double max_angle_in_layer(const FiberRun& r, const std::string& layer, Expected expected, long* count = nullptr) {
  const int region = r.mesh.region_index(layer);
  double worst = 0.0;
  long n = 0;
  for (long e = 0; e < r.mesh.tets.rows(); ++e) {
    if (r.mesh.tet_region(e) != region) continue;
    ++n;
    const Eigen::Vector3d c = r.field.centroids.row(e).transpose();
    worst = std::max(worst, fiber_angle(r.field.fiber.row(e).transpose(), expected(c)));
  }
  if (count) *count = n;
  return worst;
}

TEST(Tube, CircularFibersAreCircumferentialWithinOneDegree) {
  long n = 0;
  const double worst = max_angle_in_layer(
      tube_run(), "CM", [](const Eigen::Vector3d& c) { return Eigen::Vector3d(-c.y(), c.x(), 0.0); }, &n);
  EXPECT_GT(n, 1000);
  RecordProperty("worst_deg", std::to_string(worst));
  EXPECT_LT(worst, 1.0) << "largest CM angle to the circumferential direction [deg]";
}

TEST(Tube, LongitudinalFibersAreAxialWithinOneDegree) {
  long n = 0;
  const double worst = max_angle_in_layer(
      tube_run(), "LM", [](const Eigen::Vector3d&) { return Eigen::Vector3d(0, 0, 1); }, &n);
  EXPECT_GT(n, 1000);
  RecordProperty("worst_deg", std::to_string(worst));
  EXPECT_LT(worst, 1.0) << "largest LM angle to the axis [deg]";
}

TEST(Tube, LongitudinalFibersPointFromFundusToPylorus) {
  const FiberRun& r = tube_run();
  const int lm = r.mesh.region_index("LM");
  for (long e = 0; e < r.mesh.tets.rows(); ++e) {
    if (r.mesh.tet_region(e) != lm) continue;
    ASSERT_GT(r.field.fiber(e, 2), 0.99) << "element " << e;
  }
}

TEST(Tube, EveryMuscleElementHasAUnitFiberAndTheQualityReportSaysSo) {
  const FiberRun& r = tube_run();
  for (long e = 0; e < r.mesh.tets.rows(); ++e) ASSERT_NEAR(r.field.fiber.row(e).norm(), 1.0, 1e-12) << "element " << e;
  for (const LayerQuality& q : r.field.quality) {
    EXPECT_EQ(q.with_fiber, q.elements) << q.name;
    EXPECT_LT(q.unit_error_max, 1e-12) << q.name;
    EXPECT_LT(q.axis_deviation.max, 1.0) << q.name << ": the report's largest axis deviation [deg]";
    EXPECT_EQ(q.fallbacks, 0) << q.name;
  }
}

TEST(Tube, ArcLengthIsTheAxialCoordinate) {
  const FiberRun& r = tube_run();
  for (long e = 0; e < r.mesh.tets.rows(); ++e)
    ASSERT_NEAR(r.field.arc_length(e), r.field.centroids(e, 2), 1e-12) << "element " << e;
}

TEST(Tube, ActivationBandsHoldExactlyTheElementsWithinTheHalfWidthOfAPlane) {
  const FiberRun& r = tube_run();
  const TubeShape shape;
  const double w = r.params.activation.band_half_width;
  std::vector<long> counts(14, 0);
  for (long e = 0; e < r.mesh.tets.rows(); ++e) {
    const double z = r.field.centroids(e, 2);
    int expected = 0;
    for (int k = 1; k <= 14; ++k)
      if (std::abs(z - tube_plane_z(shape, k)) <= w) expected = k;
    ASSERT_EQ(r.field.activation.plane(e), expected) << "element " << e << " at z = " << z;
    if (expected > 0) {
      ASSERT_NEAR(r.field.activation.distance(e), z - tube_plane_z(shape, expected), 1e-12);
      ++counts[static_cast<std::size_t>(expected - 1)];
    } else {
      ASSERT_EQ(r.field.activation.distance(e), 0.0);
    }
  }
  for (int k = 0; k < 14; ++k) {
    EXPECT_EQ(r.field.activation.plane_elements[static_cast<std::size_t>(k)], counts[static_cast<std::size_t>(k)]);
    EXPECT_GT(counts[static_cast<std::size_t>(k)], 100) << "plane " << k + 1;
  }
  EXPECT_EQ(r.field.activation.elements_in_two_bands, 0);
}

TEST(Torus, CircularFibersLieInTheSectionPlanesWithinTwoDegrees) {
  const FiberRun& r = torus_run();
  const int cm = r.mesh.region_index("CM");
  double worst_out_of_plane = 0.0;
  for (long e = 0; e < r.mesh.tets.rows(); ++e) {
    if (r.mesh.tet_region(e) != cm) continue;
    const Eigen::Vector3d c = r.field.centroids.row(e).transpose();
    const Eigen::Vector3d section_normal = Eigen::Vector3d(-c.y(), c.x(), 0).normalized();
    const double out_of_plane = degrees(std::asin(std::min(1.0, std::abs(r.field.fiber.row(e).dot(section_normal)))));
    worst_out_of_plane = std::max(worst_out_of_plane, out_of_plane);
  }
  RecordProperty("worst_deg", std::to_string(worst_out_of_plane));
  EXPECT_LT(worst_out_of_plane, 2.0) << "largest CM angle out of the section plane [deg]";
}

TEST(Torus, CircularFibersAreTangentToTheSectionCirclesWithinTwoDegrees) {
  const TorusShape shape;
  const double worst = max_angle_in_layer(torus_run(), "CM", [&](const Eigen::Vector3d& c) {
    const Eigen::Vector3d phi_hat = Eigen::Vector3d(-c.y(), c.x(), 0).normalized();
    const Eigen::Vector3d centre = shape.major_radius * Eigen::Vector3d(c.x(), c.y(), 0).normalized();
    return Eigen::Vector3d(phi_hat.cross(c - centre));
  });
  RecordProperty("worst_deg", std::to_string(worst));
  EXPECT_LT(worst, 2.0) << "largest CM angle to the circle about the centerline [deg]";
}

TEST(Torus, LongitudinalFibersFollowTheCenterlineWithinTwoDegrees) {
  const double worst =
      max_angle_in_layer(torus_run(), "LM", [](const Eigen::Vector3d& c) { return Eigen::Vector3d(-c.y(), c.x(), 0); });
  RecordProperty("worst_deg", std::to_string(worst));
  EXPECT_LT(worst, 2.0) << "largest LM angle to the centerline direction [deg]";
}

// A guide curve through explicit points of a helix on the tube's outer wall (a quarter turn over
// 8 cm), unevenly spaced (z grows with the square of the index, so the spline parameter is far
// from arc length): the samples must be equally spaced in arc length, stay on the wall, and have
// the helix's tangent, oriented toward +z although the points are listed from the top down.
TEST(GuideCurve, SplineThroughHelixPointsHasEqualSpacingAndTheHelixTangent) {
  const TubeShape shape;
  const MeshFiles files = tube_files(work_dir(), shape);
  const geom::TetMesh mesh = geom::read_msh(files.mesh);
  const geom::PlanesFile planes = geom::read_planes_file(files.planes);
  const geom::Triangles outer = surface_triangles(mesh, {"outer"}, files.mesh, "test");
  const SurfaceLocator surface(mesh.nodes, outer);
  const SurfaceRayCaster rays(mesh.nodes, outer);
  const CenterlineProjector centerline(planes.centerline);
  const double r = shape.outer_radius, z0 = 0.01, z1 = 0.09, turn = M_PI / 2;
  GuideCurvesFile file;
  file.path = "helix";
  for (int c = 0; c < 2; ++c) {
    GuideCurveSpec spec;
    spec.name = "helix_" + std::to_string(c);
    for (int k = 8; k >= 0; --k) {
      const double f = (k / 8.0) * (k / 8.0);
      const double z = z0 + (z1 - z0) * f, phi = c * M_PI + turn * f;
      ControlPointSpec cp;
      cp.kind = ControlPointSpec::Kind::point;
      cp.point = {r * std::cos(phi), r * std::sin(phi), z};
      spec.control_points.push_back(cp);
    }
    file.curves.push_back(spec);
  }
  const double spacing = 0.001;
  const std::vector<GuideCurve> curves =
      build_guide_curves(file, planes, files.planes, centerline, surface, rays, "outer", spacing, 0.001);
  ASSERT_EQ(curves.size(), 2u);
  const GuideCurve& g = curves[0];
  const double dphi_dz = turn / (z1 - z0);
  const double helix_length = (z1 - z0) * std::sqrt(1 + r * r * dphi_dz * dphi_dz);
  EXPECT_NEAR(g.length, helix_length, 1e-3 * helix_length);
  double worst_spacing = 0.0, worst_radius = 0.0, worst_tangent = 0.0;
  const long p = g.samples.rows();
  for (long i = 0; i < p; ++i) {
    const Eigen::Vector3d x = g.samples.row(i).transpose();
    worst_radius = std::max(worst_radius, std::abs(std::hypot(x.x(), x.y()) - r));
    if (i > 0)
      worst_spacing = std::max(
          worst_spacing,
          std::abs((x - g.samples.row(i - 1).transpose()).norm() / (g.length / static_cast<double>(p - 1)) - 1.0));
    const double phi = std::atan2(x.y(), x.x());
    const Eigen::Vector3d helix(-r * std::sin(phi) * dphi_dz, r * std::cos(phi) * dphi_dz, 1.0);
    ASSERT_GT(g.tangents(i, 2), 0.0) << "sample " << i << " runs against the centerline";
    if (i > p / 10 && i < p - p / 10)
      worst_tangent = std::max(worst_tangent, fiber_angle(g.tangents.row(i).transpose(), helix));
  }
  RecordProperty("worst_tangent_deg", std::to_string(worst_tangent));
  RecordProperty("worst_spacing", std::to_string(worst_spacing));
  // Eigen's chord-length knots already make the parameter close to arc length: sampling equally
  // in the parameter gives 8e-4 here, the arc-length inversion 4e-6.
  EXPECT_LT(worst_spacing, 1e-4) << "relative deviation of the sample spacing";
  EXPECT_LT(worst_radius, 1e-4) << "samples off the wall [m]";
  EXPECT_LT(worst_tangent, 1.0) << "interior tangent angle to the helix [deg]";
}

// The tube's widest section (all are alike: plane 1) reaches the outer surface at its outer radius, to the
// facets' sagitta (2.5 mm facets on a 27 mm circle: under 0.03 mm).
TEST(GuideCurveLimits, AreTheFactorsTimesTheWidestSectionsOuterHalfWidth) {
  const MeshFiles files = tube_files(work_dir(), TubeShape{});
  const geom::TetMesh mesh = geom::read_msh(files.mesh);
  const geom::PlanesFile planes = geom::read_planes_file(files.planes);
  const SurfaceRayCaster rays(mesh.nodes, surface_triangles(mesh, {"outer"}, files.mesh, "test"));
  GuideCurveParams params;
  params.max_control_point_offset_factor = 0.2;
  params.max_element_distance_factor = 0.8;
  const GuideCurveLimits limits = guide_curve_limits(params, planes, files.planes, rays, "outer");
  const double outer_radius = TubeShape{}.outer_radius;
  EXPECT_EQ(limits.widest_plane, 1);
  EXPECT_NEAR(limits.model_length, outer_radius, 3e-5);
  EXPECT_DOUBLE_EQ(limits.max_control_point_offset, 0.2 * limits.model_length);
  EXPECT_DOUBLE_EQ(limits.max_element_distance, 0.8 * limits.model_length);
}

}  // namespace
}  // namespace gisim::fiber::test
