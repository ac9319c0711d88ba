// A stomach grown from an imported cavity surface, end to end through build_imported_model, on
// an ellipsoid bent along a circular arc whose centerline, sections, wall and volume have
// closed forms (tube_shapes.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "libgeom/cad/discrete_wall.hpp"
#include "libgeom/cad/gmsh_session.hpp"
#include "libgeom/core/progress.hpp"
#include "libgeom/import/tube_centerline.hpp"
#include "libgeom/import/wall_shells.hpp"
#include "libgeom/model/stomach_model.hpp"
#include "libgeom/stomach/geometry_params.hpp"
#include "tube_shapes.hpp"

namespace gisim::geom {
namespace {

using testing::BentEllipsoidTube;

/// Distance from p to the nearest triangle of s (brute force; tests only) [m].
double distance_to_surface(const TriSurface& s, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::max();
  for (long f = 0; f < s.faces.rows(); ++f) {
    const Eigen::Vector3d a = s.vertices.row(s.faces(f, 0)), b = s.vertices.row(s.faces(f, 1)),
                          c = s.vertices.row(s.faces(f, 2));
    // Sample the triangle finely enough for a 1e-5 m answer on these ~3 mm facets.
    for (int i = 0; i <= 12; ++i)
      for (int j = 0; i + j <= 12; ++j) best = std::min(best, (a + (b - a) * i / 12.0 + (c - a) * j / 12.0 - p).norm());
  }
  return best;
}

TEST(WallShells, OffsetKeepsTheNormalThicknessOnBothSidesOfTheBend) {
  BentEllipsoidTube t;
  t.rings = 60, t.segments = 48;
  CavitySurface cavity{testing::bent_ellipsoid_surface(t), testing::bent_ellipsoid_end_loops(t), {}};
  const double cm = 0.00275, lm = 0.00275;
  const WallShells shells = grow_wall_shells(cavity, cm, lm, "bent tube");
  // Inside (phi = pi) and outside (phi = 0) of the bend, mid-tube: the interface and outer
  // vertices lie cm and cm + lm from the cavity's triangles. The smoothed normals and the
  // 1/cos stretch keep this within 2% where the wall is 14x thinner than the section.
  for (int j : {0, t.segments / 4, t.segments / 2}) {
    const int v = testing::bent_ellipsoid_vertex(t, t.rings / 2, j);
    EXPECT_NEAR(distance_to_surface(shells.cavity, shells.interface.vertices.row(v).transpose()), cm, 0.02 * cm) << j;
    EXPECT_NEAR(distance_to_surface(shells.cavity, shells.outer.vertices.row(v).transpose()), cm + lm, 0.02 * (cm + lm))
        << j;
  }
  // The shells end in their ends' planes.
  for (const auto& end : shells.ends)
    for (int v : end.loop)
      for (const TriSurface* s : {&shells.interface, &shells.outer})
        EXPECT_NEAR((s->vertices.row(v).transpose() - end.origin).dot(end.outward_normal), 0.0, 1e-12);
}

TEST(WallShells, RefusesAnEndThatIsNotFlat) {
  BentEllipsoidTube t;
  t.rings = 30, t.segments = 24;
  CavitySurface cavity{testing::bent_ellipsoid_surface(t), testing::bent_ellipsoid_end_loops(t), {}};
  // One rim vertex 2 mm out of its end's plane, along the tube.
  cavity.surface.vertices.row(cavity.ends[0][3]) += 0.002 * t.tangent(0).transpose();
  try {
    grow_wall_shells(cavity, 0.00275, 0.00275, "bent tube");
    FAIL() << "a ragged end was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bent tube: an end of the cavity surface is not flat"), std::string::npos)
        << e.what();
  }
}

/// Volume of the bent ellipsoid between tube arc lengths s0 and s1: pi a b integrated [m^3].
double tube_volume(const BentEllipsoidTube& t, double s0, double s1) {
  const int n = 4000;
  double v = 0;
  for (int i = 0; i < n; ++i) {
    const double s = s0 + (s1 - s0) * (i + 0.5) / n;
    v += 3.14159265358979323846 * t.a(s) * t.b(s) * (s1 - s0) / n;
  }
  return v;
}

/// Length of the curve center(s) + side * a(s) outward(s), s in [s0, s1] [m].
double side_length(const BentEllipsoidTube& t, double s0, double s1, double side) {
  const int n = 4000;
  double length = 0;
  Eigen::Vector3d prev = t.center(s0) + side * t.a(s0) * t.outward(s0);
  for (int i = 1; i <= n; ++i) {
    const double s = s0 + (s1 - s0) * i / n;
    const Eigen::Vector3d p = t.center(s) + side * t.a(s) * t.outward(s);
    length += (p - prev).norm();
    prev = p;
  }
  return length;
}

class ImportedModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tube_.rings = 120, tube_.segments = 96;
    const auto dir = std::filesystem::temp_directory_path() / "gisim_test_imported_model";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "bent_tube.stl").string();
    write_surface(path, testing::bent_ellipsoid_surface(tube_), "stl");
    GeometryParams params = read_geometry_params(std::string(GISIM_DATA_DIR) + "/stomach.json", {"mesh.size=0.005"});
    ImportOptions import;
    import.cavity_surface = path;
    core::Progress progress("test", kModelPhases, true);
    const GmshSession session(0, 1);
    model_ = std::make_unique<StomachModel>(
        build_imported_model(session, params, import, {ModelKind::stomach, 1}, progress));
  }
  static void TearDownTestSuite() { model_.reset(); }
  static BentEllipsoidTube tube_;
  static std::unique_ptr<StomachModel> model_;
};
BentEllipsoidTube ImportedModel::tube_;
std::unique_ptr<StomachModel> ImportedModel::model_;

TEST_F(ImportedModel, CenterlineAndPlanesFollowTheArc) {
  const PlanesFile& p = model_->planes;
  const Centerline& c = p.centerline;
  // The ends were cut inside the open rims; the centerline runs between the cuts, on the arc.
  const double s0 = tube_.arc_length_at(c.points.row(0).transpose());
  const double s1 = tube_.arc_length_at(c.points.row(c.points.rows() - 1).transpose());
  EXPECT_GT(s0, 0.0);
  EXPECT_LT(s1, tube_.length());
  EXPECT_NEAR(c.length / (s1 - s0), 1.0, 5e-3);
  for (long i = 0; i < c.points.rows(); i += 10) EXPECT_LT(tube_.distance_to_arc(c.points.row(i).transpose()), 1e-3);
  // The 14 planes at the parametric model's fractions of the centerline, fitted with the
  // sections' ellipses: semi-axes within 2% (0.5% measured), normals along the arc's tangent
  // within 3 degrees (0.1-1.4 degrees mid-tube; 2.2 and 2.8 at planes 1-2 near the cut fundus
  // end, which the centerline leaves along the cut's normal, itself from the first fit).
  const std::vector<double> fractions = plane_fractions(model_->layout);
  ASSERT_EQ(p.planes.size(), fractions.size());
  for (std::size_t k = 0; k + 1 < p.planes.size(); ++k) {
    const SectionPlane& pl = p.planes[k];
    EXPECT_NEAR(pl.arc_length, fractions[k] * c.length, 1e-9) << k;
    const double s = tube_.arc_length_at(pl.origin);
    EXPECT_NEAR(pl.semi_major / tube_.a(s), 1.0, 0.02) << k;
    EXPECT_NEAR(pl.semi_minor / tube_.b(s), 1.0, 0.02) << k;
    EXPECT_GT(pl.normal.dot(tube_.tangent(s)), std::cos(3.0 * 3.14159265358979323846 / 180)) << k;
    EXPECT_GT(pl.major_axis.dot(tube_.outward(s)), 0.99) << k;
  }
}

TEST_F(ImportedModel, MeshedWallAndCavityMatchTheClosedForms) {
  const StomachModel& m = *model_;
  const Centerline& c = m.planes.centerline;
  const double s0 = tube_.arc_length_at(c.points.row(0).transpose());
  const double s1 = tube_.arc_length_at(c.points.row(c.points.rows() - 1).transpose());
  const Table1Figures& t = m.measurements.table1;
  // Cavity between the two cuts: the remeshed polygonal sections hold ~0.5% less (5 mm chords
  // on a ~3 cm radius: 1 - sin(x)/x with x = h / r).
  EXPECT_NEAR(t.cavity_volume / tube_volume(tube_, s0, s1), 1.0, 0.01);
  // The design figures are the surface's as given (cut, not yet remeshed): its 96-gon sections
  // hold 0.07% less than the ellipses.
  EXPECT_NEAR(m.design.cavity_volume / tube_volume(tube_, s0, s1), 1.0, 2e-3);
  // Wall: the offsets' normal thickness, measured on planes 3-10 of the mesh.
  EXPECT_NEAR(t.cm_thickness / 0.00275, 1.0, 0.03);
  EXPECT_NEAR(t.lm_thickness / 0.00275, 1.0, 0.03);
  // Curvatures from plane 1 to the pylorus plane: the inside (lesser) and outside (greater) of
  // the bend in its plane y = 0.
  const double sp1 = tube_.arc_length_at(m.planes.planes.front().origin);
  const double spy = tube_.arc_length_at(m.planes.planes.at(m.params.stomach.pylorus_plane - 1).origin);
  EXPECT_NEAR(t.lesser_curvature / side_length(tube_, sp1, spy, -1.0), 1.0, 0.02);
  EXPECT_NEAR(t.greater_curvature / side_length(tube_, sp1, spy, 1.0), 1.0, 0.02);
  // Both layers and the fluid space closed and outward; every tet of positive volume.
  ASSERT_EQ(m.checks.size(), 3u);
  for (const auto& check : m.checks) EXPECT_TRUE(check.report.outward && check.report.bounds_volume) << check.surface;
  // The prisms between the shells, split in three, are as good as the parametric model's 6 mm
  // mesh (gamma min 0.15-0.36, mean 0.76): 0.13-0.15 and 0.66-0.67 here.
  for (const auto& q : m.quality) {
    EXPECT_GT(q.gamma_min, 0.1) << q.region;
    EXPECT_GT(q.gamma_mean, 0.6) << q.region;
    EXPECT_EQ(q.gamma_below_0_1, 0) << q.region;
  }
  ASSERT_TRUE(m.imported.has_value());
  EXPECT_EQ(m.imported->clipped_ends.size(), 2u);
  EXPECT_LT(m.imported->bend_plane_offset, 1e-3);
}

}  // namespace
}  // namespace gisim::geom
