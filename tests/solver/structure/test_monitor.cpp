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
