// Cavity and lumen-section diagnostics on an open tube (the stomach's cavity in miniature): the
// inner wall, its two rims, the capped volume, the flux through the caps and the section area
// and axial velocity, each against the closed form for the tube's polygonal cross-section.
#include <gtest/gtest.h>

#include <cmath>

#include "../support.hpp"
#include "libsolver/monitor/cavity_monitor.hpp"
#include "libsolver/monitor/section_monitor.hpp"
#include "tube_mesh.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

// Area of the regular nt-gon inscribed in radius A: the tube mesh's inner cross-section.
double polygon_area(double A, int nt) { return 0.5 * nt * A * A * std::sin(2 * M_PI / nt); }

struct TubeInBox {
  test::Tube tube = test::make_tube(0.005, 0.007, 0.02, 1, 16, 8);  // A = 5 mm, L = 20 mm
  FlowParameters p = test::periodic_box(24, 24, 32, 1e-3);
  TubeInBox() { p.grid.lower = {-0.012, -0.012, -0.006}; }
};

}  // namespace

TEST(CavityMonitor, CappedTubeVolumeAndCapFluxMatchTheClosedForm) {
  TubeInBox s;
  CavityMonitor cavity(s.tube.s.mesh, {"CM"}, s.p.grid.h, "tube");
  // Both open ends of the lumen; the flat end annuli and the tube's outside are not cavity wall.
  ASSERT_EQ(cavity.rims().size(), 2u);
  EXPECT_EQ(cavity.wall().size(), std::size_t(2 * s.tube.nt * s.tube.nz));
  const double area = polygon_area(s.tube.A, s.tube.nt);
  EXPECT_NEAR(cavity.volume(s.tube.s.mesh.nodes), area * s.tube.L, 1e-12 * area * s.tube.L);

  // u_z = beta z (linear: IB_4 interpolates it exactly): the cap at z = L lets out beta L area,
  // the cap at z = 0 nothing; a wall at rest adds nothing.
  const double beta = 0.3;
  FaceField u;
  u.resize(s.p.grid);
  test::set_faces(s.p.grid, u, [&](int c, const std::array<double, 3>& x) { return c == 2 ? beta * x[2] : 0.0; });
  MacInteraction interaction(s.p.grid, DeltaKernel::IB_4);
  const geom::Points3 at_rest = geom::Points3::Zero(s.tube.s.mesh.nodes.rows(), 3);
  const double expected = beta * s.tube.L * area;
  EXPECT_NEAR(cavity.outflow_rate(s.tube.s.mesh.nodes, at_rest, u, interaction), expected, 1e-9 * expected);

  // Caps moving with the fluid (every node at u(x)): no flux relative to the caps.
  geom::Points3 moving = at_rest;
  moving.col(2) = beta * s.tube.s.mesh.nodes.col(2);
  EXPECT_NEAR(cavity.outflow_rate(s.tube.s.mesh.nodes, moving, u, interaction), 0.0, 1e-9 * expected);

  // A uniformly dilated tube (x, y scaled by 1.1) holds 1.21 times the volume.
  geom::Points3 wide = s.tube.s.mesh.nodes;
  wide.leftCols(2) *= 1.1;
  EXPECT_NEAR(cavity.volume(wide), 1.21 * area * s.tube.L, 1e-12 * area * s.tube.L);
  EXPECT_THROW(CavityMonitor(s.tube.s.mesh, {"LM"}, s.p.grid.h, "tube"), std::runtime_error);
}

TEST(SectionMonitor, LumenAreaAndAxialVelocityOfATube) {
  TubeInBox s;
  CavityMonitor cavity(s.tube.s.mesh, {"CM"}, s.p.grid.h, "tube");
  geom::SectionPlane plane;
  plane.index = 7;
  plane.origin = Eigen::Vector3d(0, 0, 0.0101);  // between two node rings, inside an element row
  plane.normal = Eigen::Vector3d::UnitZ();
  plane.major_axis = Eigen::Vector3d::UnitX();
  plane.minor_axis = Eigen::Vector3d::UnitY();
  plane.semi_major = plane.semi_minor = s.tube.A;
  SectionMonitor sections({plane}, cavity.wall(), s.tube.s.mesh.nodes, s.p.grid.h);
  // Poiseuille-like axial velocity u_z = U (1 - (x^2 + y^2)/A^2) on the faces.
  const double U = 0.02, A = s.tube.A;
  FaceField u;
  u.resize(s.p.grid);
  test::set_faces(s.p.grid, u, [&](int c, const std::array<double, 3>& x) {
    return c == 2 ? U * (1 - (x[0] * x[0] + x[1] * x[1]) / (A * A)) : 0.0;
  });
  MacInteraction interaction(s.p.grid, DeltaKernel::IB_4);
  std::vector<SectionMeasure> m;
  sections.measure(s.tube.s.mesh.nodes, u, interaction, m);
  ASSERT_EQ(m.size(), 1u);
  const double area = polygon_area(A, s.tube.nt);
  RecordProperty("section_area_relative_error", test::sci(m[0].area / area - 1));
  RecordProperty("axial_mean_over_U", test::sci(m[0].axial_mean / U));
  EXPECT_NEAR(m[0].area, area, 1e-9 * area);  // the cut of a straight tube is its polygon exactly
  // Mean of the paraboloid over the disc is U/2; the h/2 lattice and the kernel's smoothing of
  // the curvature (IB_4 adds U h^2/A^2-order terms) keep it within 10%.
  EXPECT_NEAR(m[0].axial_mean, 0.5 * U, 0.1 * 0.5 * U);
  EXPECT_GT(m[0].axial_max, 0.9 * U);
  EXPECT_LT(m[0].axial_min, 0.3 * U);

  // A plane beyond the tube's open end cuts no wall: it is left out.
  geom::SectionPlane beyond = plane;
  beyond.origin.z() = s.tube.L + 1e-6;
  SectionMonitor outside({beyond, plane}, cavity.wall(), s.tube.s.mesh.nodes, s.p.grid.h);
  ASSERT_EQ(outside.planes().size(), 1u);
  EXPECT_EQ(outside.planes()[0].index, 7);
}

namespace {

geom::SectionPlane plane_across(double z, double semi) {
  geom::SectionPlane p;
  p.index = 3;
  p.origin = Eigen::Vector3d(0, 0, z);
  p.normal = Eigen::Vector3d::UnitZ();
  p.major_axis = Eigen::Vector3d::UnitX();
  p.minor_axis = Eigen::Vector3d::UnitY();
  p.semi_major = p.semi_minor = semi;
  return p;
}

}  // namespace

// The straight tube's wall is a prism over its nt-gon, so any plane that meets only its side
// faces cuts that polygon exactly (pi A^2 less the chords' 2.5% at nt = 16): the lumen area is
// the closed form to round-off, whatever else the reach radius 1.3 A = 6.5 mm takes in.
TEST(SectionMonitor, LumenAreaIgnoresADistantPieceOfWallWithinReach) {
  TubeInBox s;
  CavityMonitor cavity(s.tube.s.mesh, {"CM"}, s.p.grid.h, "tube");
  const geom::SectionPlane plane = plane_across(0.0101, s.tube.A);
  // A second tube beside the first, axis at x = 11 mm: its lumen wall passes 6 mm from the
  // plane origin, inside the reach radius, as a fold of the J-shaped stomach would.
  const Eigen::Index n = s.tube.s.mesh.nodes.rows();
  geom::Points3 both(2 * n, 3);
  both.topRows(n) = s.tube.s.mesh.nodes;
  both.bottomRows(n) = s.tube.s.mesh.nodes;
  both.bottomRows(n).col(0).array() += 0.011;
  std::vector<std::array<int, 3>> wall = cavity.wall();
  for (const auto& t : cavity.wall()) wall.push_back({t[0] + int(n), t[1] + int(n), t[2] + int(n)});

  FaceField u;
  u.resize(s.p.grid);
  const double U = 0.02;
  test::set_faces(s.p.grid, u, [&](int c, const std::array<double, 3>&) { return c == 2 ? U : 0.0; });
  MacInteraction interaction(s.p.grid, DeltaKernel::IB_4);
  std::vector<SectionMeasure> alone, beside;
  SectionMonitor one({plane}, cavity.wall(), s.tube.s.mesh.nodes, s.p.grid.h);
  one.measure(s.tube.s.mesh.nodes, u, interaction, alone);
  SectionMonitor two({plane}, wall, both, s.p.grid.h);
  two.measure(both, u, interaction, beside);
  ASSERT_EQ(alone.size(), 1u);
  ASSERT_EQ(beside.size(), 1u);
  const double area = polygon_area(s.tube.A, s.tube.nt);
  RecordProperty("area_with_second_tube_relative_error", test::sci(beside[0].area / area - 1));
  EXPECT_NEAR(alone[0].area, area, 1e-9 * area);
  EXPECT_NEAR(beside[0].area, area, 1e-9 * area);
  EXPECT_DOUBLE_EQ(beside[0].area, alone[0].area);
  // Samples only inside the lumen loop: a uniform axial flow (interpolated exactly) reads U.
  EXPECT_NEAR(beside[0].axial_mean, U, 1e-12 * U);
  EXPECT_NEAR(beside[0].axial_min, U, 1e-12 * U);
  EXPECT_NEAR(beside[0].axial_max, U, 1e-12 * U);
}

// The pylorus of the stomach run drifts sideways off its plane's origin: the area must follow
// the lumen's closed loop, with no steps as parts of the wall pass the reach radius.
TEST(SectionMonitor, LumenAreaIsSteadyUnderRigidMotionsOfTheTube) {
  TubeInBox s;
  CavityMonitor cavity(s.tube.s.mesh, {"CM"}, s.p.grid.h, "tube");
  const double z = 0.0101;
  SectionMonitor sections({plane_across(z, s.tube.A)}, cavity.wall(), s.tube.s.mesh.nodes, s.p.grid.h);
  FaceField u;
  u.resize(s.p.grid);
  const double U = 0.02;
  test::set_faces(s.p.grid, u, [&](int c, const std::array<double, 3>&) { return c == 2 ? U : 0.0; });
  MacInteraction interaction(s.p.grid, DeltaKernel::IB_4);
  const double area = polygon_area(s.tube.A, s.tube.nt);
  std::vector<SectionMeasure> m;

  // Sideways by up to 6 mm: from 1.5 mm on part of the wall lies beyond 6.5 mm of the origin,
  // from 5 mm the origin is outside the lumen (the loop centred within reach is taken then).
  double worst = 0;
  for (const Eigen::Vector2d& shift :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.5e-3, 0), Eigen::Vector2d(1e-3, 0.5e-3), Eigen::Vector2d(2e-3, -1e-3),
        Eigen::Vector2d(-3e-3, 0), Eigen::Vector2d(0, 4e-3), Eigen::Vector2d(5.5e-3, 0),
        Eigen::Vector2d(4e-3, -4e-3)}) {
    geom::Points3 x = s.tube.s.mesh.nodes;
    x.col(0).array() += shift.x();
    x.col(1).array() += shift.y();
    sections.measure(x, u, interaction, m);
    ASSERT_EQ(m.size(), 1u);
    worst = std::max(worst, std::abs(m[0].area / area - 1));
    EXPECT_NEAR(m[0].area, area, 1e-9 * area) << "shift " << shift.transpose();
    EXPECT_NEAR(m[0].axial_mean, U, 1e-12 * U) << "shift " << shift.transpose();
  }
  RecordProperty("translated_area_worst_relative_error", test::sci(worst));

  // Tilted by theta about the x axis through the origin: the plane cuts the prism in its
  // polygon stretched by 1/cos(theta).
  for (const double theta : {0.02, 0.05, -0.1}) {
    geom::Points3 x = s.tube.s.mesh.nodes;
    const double c = std::cos(theta), sn = std::sin(theta);
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const double y = s.tube.s.mesh.nodes(i, 1), dz = s.tube.s.mesh.nodes(i, 2) - z;
      x(i, 1) = c * y - sn * dz;
      x(i, 2) = z + sn * y + c * dz;
    }
    sections.measure(x, u, interaction, m);
    EXPECT_NEAR(m[0].area, area / c, 1e-9 * area) << "theta " << theta;
  }

  // Moved 8 mm away the lumen's centre is beyond reach: no lumen, area 0.
  geom::Points3 far = s.tube.s.mesh.nodes;
  far.col(0).array() += 0.008;
  sections.measure(far, u, interaction, m);
  EXPECT_EQ(m[0].area, 0.0);
  EXPECT_EQ(m[0].axial_mean, 0.0);
}

// Where the plane runs out through the tube's open end its cut is an open chain, which
// encloses nothing: such a plane has no lumen.
TEST(SectionMonitor, APlaneThroughTheOpenEndHasNoLumen) {
  TubeInBox s;
  CavityMonitor cavity(s.tube.s.mesh, {"CM"}, s.p.grid.h, "tube");
  geom::SectionPlane slanted = plane_across(s.tube.L - 0.001, s.tube.A);
  slanted.normal = Eigen::Vector3d(1, 0, 1).normalized();  // leaves the tube through z = L
  slanted.major_axis = Eigen::Vector3d(1, 0, -1).normalized();
  SectionMonitor sections({slanted, plane_across(0.0101, s.tube.A)}, cavity.wall(), s.tube.s.mesh.nodes, s.p.grid.h);
  ASSERT_EQ(sections.planes().size(), 1u);
  EXPECT_EQ(sections.planes()[0].origin.z(), 0.0101);
}

// A plane through a ring of nodes cuts the wall only at those nodes: zero-length segments whose
// direction the geometry cannot give, which the winding of the triangles still orders round.
TEST(SectionMonitor, APlaneThroughANodeRingCutsThePolygon) {
  TubeInBox s;
  CavityMonitor cavity(s.tube.s.mesh, {"CM"}, s.p.grid.h, "tube");
  const double ring = s.tube.L * 4 / s.tube.nz;  // node ring iz = 4
  ASSERT_EQ(s.tube.s.mesh.nodes(s.tube.node(0, 0, 4), 2), ring);
  SectionMonitor sections({plane_across(ring, s.tube.A)}, cavity.wall(), s.tube.s.mesh.nodes, s.p.grid.h);
  FaceField u;
  u.resize(s.p.grid);
  MacInteraction interaction(s.p.grid, DeltaKernel::IB_4);
  std::vector<SectionMeasure> m;
  sections.measure(s.tube.s.mesh.nodes, u, interaction, m);
  ASSERT_EQ(m.size(), 1u);
  const double area = polygon_area(s.tube.A, s.tube.nt);
  EXPECT_NEAR(m[0].area, area, 1e-9 * area);
}
