// The cavity volume beyond a section plane, on an open tube capped at both rims: against the
// prism volume of its polygonal cross-section, under motion of the wall against the fixed plane,
// and with a second, distant tube that also crosses the (infinite) plane and must not count.
#include <gtest/gtest.h>

#include <cmath>

#include "libsolver/monitor/cavity_monitor.hpp"
#include "libsolver/monitor/distal_volume.hpp"
#include "tube_mesh.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

// Area of the regular nt-gon inscribed in radius A: the tube mesh's inner cross-section.
double polygon_area(double A, int nt) { return 0.5 * nt * A * A * std::sin(2 * M_PI / nt); }

geom::SectionPlane plane_at(double z, double A, double normal_sign = 1) {
  geom::SectionPlane p;
  p.index = 3;
  p.origin = Eigen::Vector3d(0, 0, z);
  p.normal = normal_sign * Eigen::Vector3d::UnitZ();
  p.major_axis = Eigen::Vector3d::UnitX();
  p.minor_axis = Eigen::Vector3d::UnitY();
  p.semi_major = p.semi_minor = A;
  return p;
}

struct OpenTube {
  test::Tube tube = test::make_tube(0.005, 0.007, 0.02, 1, 16, 8);  // A = 5 mm, L = 20 mm, rows 2.5 mm
  CavityMonitor cavity{tube.s.mesh, {"CM"}, 1e-3, "tube"};
  double area = polygon_area(tube.A, tube.nt);
};

}  // namespace

TEST(DistalVolume, VolumeBeyondAPlaneIsThePrismBeyondIt) {
  OpenTube s;
  const double z0 = 0.0071;  // inside an element row
  DistalVolumeMonitor distal({plane_at(z0, s.tube.A), plane_at(z0, s.tube.A, -1)}, s.cavity.wall(), s.cavity.rims(),
                             s.tube.s.mesh.nodes);
  std::vector<double> v;
  distal.measure(s.tube.s.mesh.nodes, v);
  ASSERT_EQ(v.size(), 2u);
  const double total = s.area * s.tube.L;
  // Straight walls and flat caps: the clipped sums are the prisms' volumes to round-off.
  EXPECT_NEAR(v[0], s.area * (s.tube.L - z0), 1e-12 * total);
  EXPECT_NEAR(v[1], s.area * z0, 1e-12 * total);
  EXPECT_NEAR(v[0] + v[1], s.cavity.volume(s.tube.s.mesh.nodes), 1e-12 * total);
}

TEST(DistalVolume, FollowsTheWallMovingAgainstTheFixedPlane) {
  OpenTube s;
  const double z0 = 0.0071;
  DistalVolumeMonitor distal({plane_at(z0, s.tube.A)}, s.cavity.wall(), s.cavity.rims(), s.tube.s.mesh.nodes);
  std::vector<double> v;
  // Translated along the axis by up to 1.5 element rows either way: the region (seeded at the
  // reference cut, widened by two rings) still holds the whole cut.
  for (double dz : {-0.0035, -0.001, 0.0004, 0.002, 0.0037}) {
    geom::Points3 x = s.tube.s.mesh.nodes;
    x.col(2).array() += dz;
    distal.measure(x, v);
    EXPECT_NEAR(v[0], s.area * (s.tube.L + dz - z0), 1e-12 * s.area * s.tube.L) << "dz " << dz;
  }
  // A ring contraction (cross-section scaled by 0.8 beyond z0, i.e. by 0.64 in area) is seen.
  geom::Points3 x = s.tube.s.mesh.nodes;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    if (x(i, 2) > z0) x.row(i).head<2>() *= 0.8;
  distal.measure(x, v);
  // Beyond the first node ring past z0 the prism is 0.64 A; between z0 and that ring the wall
  // is a frustum-like transition, bounded by the two prisms.
  const double ring = 0.0075;
  const double lo = 0.64 * s.area * (s.tube.L - z0), hi = 0.64 * s.area * (s.tube.L - ring) + s.area * (ring - z0);
  EXPECT_GT(v[0], lo);
  EXPECT_LT(v[0], hi);
}

TEST(DistalVolume, ADistantTubeAcrossTheSamePlaneDoesNotCount) {
  OpenTube s;
  // Two tubes side by side, 50 mm apart in x: one wall, four rims.
  test::Tube two = s.tube;
  geom::TetMesh& m = two.s.mesh;
  const Eigen::Index n = m.nodes.rows();
  geom::Points3 nodes(2 * n, 3);
  nodes.topRows(n) = s.tube.s.mesh.nodes;
  nodes.bottomRows(n) = s.tube.s.mesh.nodes;
  nodes.bottomRows(n).col(0).array() += 0.05;
  m.nodes = nodes;
  const Eigen::Index e = m.tets.rows();
  geom::Tets tets(2 * e, 4);
  tets.topRows(e) = s.tube.s.mesh.tets;
  tets.bottomRows(e) = s.tube.s.mesh.tets.array() + int(n);
  m.tets = tets;
  m.tet_region.conservativeResize(2 * e);
  m.tet_region.tail(e) = s.tube.s.mesh.tet_region;
  CavityMonitor cavity(m, {"CM"}, 1e-3, "two tubes");
  ASSERT_EQ(cavity.rims().size(), 4u);
  const double z0 = 0.0071;
  DistalVolumeMonitor distal({plane_at(z0, s.tube.A)}, cavity.wall(), cavity.rims(), m.nodes);
  std::vector<double> v;
  distal.measure(m.nodes, v);
  EXPECT_NEAR(v[0], s.area * (s.tube.L - z0), 1e-12 * s.area * s.tube.L);
}
