// The wall grown from an imported cavity surface and tet-meshed through Gmsh's discrete
// entities, on an elliptic tube whose layers have closed-form volumes.

#include <gtest/gtest.h>

#include <cmath>

#include "libgeom/cad/discrete_wall.hpp"
#include "libgeom/cad/gmsh_session.hpp"
#include "libgeom/checks/surface_checks.hpp"
#include "libgeom/import/wall_shells.hpp"
#include "libgeom/stomach/measure_mesh.hpp"

namespace gisim::geom {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A straight tube of elliptic section (semi-axes a, b) along z in [0, length], open at both
/// ends, outward oriented; `segments` vertices per ring, rings about `edge` apart.
CavitySurface elliptic_tube(double a, double b, double length, int segments, double edge) {
  const int rings = static_cast<int>(std::lround(length / edge)) + 1;
  CavitySurface c;
  c.surface.vertices.resize(rings * segments, 3);
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < segments; ++k) {
      const double th = 2 * kPi * k / segments;
      c.surface.vertices.row(r * segments + k) << a * std::cos(th), b * std::sin(th), length * r / (rings - 1);
    }
  c.surface.faces.resize(2 * (rings - 1) * segments, 3);
  long f = 0;
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < segments; ++k) {
      const int p = r * segments + k, q = r * segments + (k + 1) % segments;
      c.surface.faces.row(f++) << p, q, q + segments;
      c.surface.faces.row(f++) << p, q + segments, p + segments;
    }
  for (int end : {0, rings - 1}) {
    std::vector<int> loop;
    for (int k = 0; k < segments; ++k) loop.push_back(end * segments + k);
    c.ends.push_back(loop);
  }
  return c;
}

/// Area of the ellipse with semi-axes a, b grown by a normal offset d: pi a b + P d + pi d^2.
double offset_ellipse_area(double a, double b, double d) {
  double perimeter = 0;
  const int n = 4096;
  for (int k = 0; k < n; ++k) {
    const double th = 2 * kPi * (k + 0.5) / n;
    perimeter += std::hypot(a * std::sin(th), b * std::cos(th)) * 2 * kPi / n;
  }
  return kPi * a * b + perimeter * d + kPi * d * d;
}

TEST(DiscreteWall, EllipticTubeLayersHaveClosedFormVolumesAndClosedBoundaries) {
  const double a = 0.03, b = 0.02, length = 0.1, t_cm = 0.00275, t_lm = 0.00275, edge = 0.004;
  const CavitySurface cavity = elliptic_tube(a, b, length, 40, edge);
  const WallShells shells = grow_wall_shells(cavity, t_cm, t_lm, "tube");
  ASSERT_EQ(shells.ends.size(), 2u);
  EXPECT_NEAR(shells.ends[0].outward_normal.z(), -1.0, 1e-12);
  EXPECT_NEAR(shells.ends[1].outward_normal.z(), 1.0, 1e-12);

  const GmshSession session(0, 1);
  const CadModel cad = build_discrete_wall(shells, {"fundus_end", "duodenal_end"}, edge);
  const TetMesh mesh = mesh_discrete_wall(cad);
  ASSERT_EQ(mesh.region_names.size(), 2u);

  // The polygon of 40 vertices inscribed in the ellipse holds 0.41% less area (1 - sin(2pi/40) /
  // (2pi/40)) than the ellipse; the offsets are of that polygon, so allow 0.6%.
  const double a0 = offset_ellipse_area(a, b, 0), a1 = offset_ellipse_area(a, b, t_cm),
               a2 = offset_ellipse_area(a, b, t_cm + t_lm);
  const int cm = mesh.region_index("CM"), lm = mesh.region_index("LM");
  EXPECT_NEAR(region_volume(mesh, cm) / ((a1 - a0) * length), 1.0, 6e-3);
  EXPECT_NEAR(region_volume(mesh, lm) / ((a2 - a1) * length), 1.0, 6e-3);
  EXPECT_NEAR(region_volume(mesh, cm) / cad.region_volumes[0], 1.0, 1e-9);
  EXPECT_NEAR(cad.cavity_volume / (a0 * length), 1.0, 6e-3);

  for (int r : {cm, lm}) EXPECT_NO_THROW(require_closed_outward(region_boundary(mesh, r), mesh.region_names[r]));
  const TriSurface fluid = fluid_boundary(
      mesh, {"cavity"}, {"cavity_end"},
      {{shells.ends[0].origin, shells.ends[0].outward_normal}, {shells.ends[1].origin, shells.ends[1].outward_normal}});
  const SurfaceReport fr = check_surface(fluid);
  EXPECT_TRUE(fr.outward && fr.bounds_volume);
  EXPECT_NEAR(fr.enclosed_volume / cad.cavity_volume, 1.0, 1e-9);
}

}  // namespace
}  // namespace gisim::geom
