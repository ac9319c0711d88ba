#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "libgeom/checks/surface_checks.hpp"
#include "test_shapes.hpp"

using gisim::geom::boundary_surface;
using gisim::geom::check_surface;
using gisim::geom::Points3;
using gisim::geom::require_closed_outward;
using gisim::geom::SurfaceReport;
using gisim::geom::Tets;
using gisim::geom::Triangles;
using gisim::geom::TriSurface;
using gisim::geom::testing::icosphere;

namespace {

const double kPi = 3.14159265358979323846;

// Axis-aligned cube [origin, origin + side]^3 as 12 outward triangles on 8 vertices.
TriSurface cube(double side, const Eigen::Vector3d& origin) {
  TriSurface s;
  s.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) s.vertices.row(i) = origin + side * Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  s.faces.resize(12, 3);
  s.faces << 0, 2, 1, 1, 2, 3,  // z = 0
      4, 5, 6, 5, 7, 6,         // z = side
      0, 1, 4, 1, 5, 4,         // y = 0
      2, 6, 3, 3, 6, 7,         // y = side
      0, 4, 2, 2, 4, 6,         // x = 0
      1, 3, 5, 3, 7, 5;         // x = side
  return s;
}

TriSurface merged(const TriSurface& a, const TriSurface& b) {
  TriSurface s;
  s.vertices.resize(a.vertices.rows() + b.vertices.rows(), 3);
  s.vertices << a.vertices, b.vertices;
  s.faces.resize(a.faces.rows() + b.faces.rows(), 3);
  s.faces << a.faces, (b.faces.array() + static_cast<int>(a.vertices.rows())).matrix();
  return s;
}

TriSurface flipped(const TriSurface& s) {
  TriSurface out = s;
  out.faces.col(1).swap(out.faces.col(2));
  return out;
}

TriSurface without_faces(const TriSurface& s, const std::vector<int>& removed) {
  TriSurface out;
  out.vertices = s.vertices;
  out.faces.resize(s.faces.rows() - static_cast<long>(removed.size()), 3);
  long row = 0;
  for (long f = 0; f < s.faces.rows(); ++f)
    if (std::find(removed.begin(), removed.end(), f) == removed.end()) out.faces.row(row++) = s.faces.row(f);
  return out;
}

std::string failure_of_require(const TriSurface& s, const std::string& name) {
  try {
    require_closed_outward(s, name);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// Volume of a sphere (4/3 pi r^3) [m^3].
double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

}  // namespace

TEST(SurfaceChecks, IcosahedronMatchesAnalyticVolumeAndArea) {
  const double r = 0.05;
  const SurfaceReport rep = check_surface(icosphere(0, r));
  // Edge of the icosahedron inscribed in a sphere of radius r.
  const double a = 4.0 * r / std::sqrt(10.0 + 2.0 * std::sqrt(5.0));
  EXPECT_EQ(rep.vertices, 12);
  EXPECT_EQ(rep.faces, 20);
  EXPECT_EQ(rep.boundary_edges, 0);
  EXPECT_EQ(rep.self_intersecting_pairs, 0);
  EXPECT_TRUE(rep.closed);
  EXPECT_FALSE(rep.self_intersects);
  EXPECT_TRUE(rep.outward);
  EXPECT_TRUE(rep.bounds_volume);
  EXPECT_NEAR(rep.enclosed_volume, 5.0 * (3.0 + std::sqrt(5.0)) / 12.0 * a * a * a, 1e-12 * sphere_volume(r));
  EXPECT_NEAR(rep.area, 5.0 * std::sqrt(3.0) * a * a, 1e-12 * 4.0 * kPi * r * r);
  EXPECT_NO_THROW(require_closed_outward(icosphere(0, r), "icosahedron"));
}

TEST(SurfaceChecks, IcosphereVolumeErrorShrinksFourfoldPerLevel) {
  const double r = 0.05;
  double previous_error = 0.0;
  double previous_ratio = 0.0;
  for (int level = 1; level <= 4; ++level) {
    const SurfaceReport rep = check_surface(icosphere(level, r));
    EXPECT_EQ(rep.faces, 20L << (2 * level));
    EXPECT_EQ(rep.vertices, 10L * (1L << (2 * level)) + 2);
    const double error = sphere_volume(r) - rep.enclosed_volume;
    // Inscribed polyhedra lie inside the sphere, so the error is positive; halving the edge
    // length quarters it (second-order convergence), approached from below as the h^4 term fades.
    EXPECT_GT(error, 0.0);
    if (level > 1) {
      const double ratio = previous_error / error;
      EXPECT_GT(ratio, previous_ratio) << "level " << level;
      EXPECT_LT(ratio, 4.0) << "level " << level;
      previous_ratio = ratio;
    }
    previous_error = error;
  }
  EXPECT_NEAR(previous_ratio, 4.0, 0.02);
}

TEST(SurfaceChecks, CubeVolumeAndAreaAreExact) {
  const double side = 0.03;
  const SurfaceReport rep = check_surface(cube(side, {0.1, -0.2, 0.3}));
  EXPECT_TRUE(rep.closed);
  EXPECT_TRUE(rep.outward);
  EXPECT_TRUE(rep.bounds_volume);
  EXPECT_NEAR(rep.enclosed_volume, side * side * side, 1e-12 * side * side * side);
  EXPECT_NEAR(rep.area, 6.0 * side * side, 1e-14);
}

TEST(SurfaceChecks, FlippedSurfaceIsInwardWithNegativeVolume) {
  const TriSurface sphere = icosphere(2, 0.05);
  const double volume = check_surface(sphere).enclosed_volume;
  const SurfaceReport rep = check_surface(flipped(sphere));
  EXPECT_TRUE(rep.closed);
  EXPECT_FALSE(rep.outward);
  // CGAL counts a surface inverted as a whole as bounding a volume (the unbounded outside).
  EXPECT_TRUE(rep.bounds_volume);
  EXPECT_DOUBLE_EQ(rep.enclosed_volume, -volume);
  EXPECT_EQ(failure_of_require(flipped(sphere), "cavity"), "cavity: inward oriented");
}

TEST(SurfaceChecks, RemovedFacesLeaveExactBoundaryEdgeCount) {
  const TriSurface sphere = icosphere(2, 0.05);
  const SurfaceReport one = check_surface(without_faces(sphere, {17}));
  EXPECT_FALSE(one.closed);
  EXPECT_EQ(one.boundary_edges, 3);
  EXPECT_EQ(one.faces, sphere.faces.rows() - 1);
  EXPECT_FALSE(one.outward);
  EXPECT_TRUE(std::isnan(one.enclosed_volume));
  EXPECT_EQ(failure_of_require(without_faces(sphere, {17}), "outer surface"),
            "outer surface: not closed (3 boundary edges)");
  // Faces 4k..4k+3 are the four children of one coarser face, so 0 and 3 share an edge.
  EXPECT_EQ(check_surface(without_faces(sphere, {0, 3})).boundary_edges, 4);
  EXPECT_EQ(check_surface(without_faces(sphere, {0, 100})).boundary_edges, 6);
}

TEST(SurfaceChecks, OverlappingSpheresSelfIntersect) {
  const TriSurface a = icosphere(2, 0.05);
  const TriSurface b = icosphere(2, 0.05, {0.06, 0.01, 0.0});
  EXPECT_EQ(check_surface(b).self_intersecting_pairs, 0);
  const SurfaceReport rep = check_surface(merged(a, b));
  EXPECT_TRUE(rep.closed);
  EXPECT_TRUE(rep.self_intersects);
  EXPECT_GT(rep.self_intersecting_pairs, 0);
  EXPECT_FALSE(rep.bounds_volume);
  EXPECT_EQ(failure_of_require(merged(a, b), "lumen"),
            "lumen: self-intersects (" + std::to_string(rep.self_intersecting_pairs) + " face pairs)");
}

TEST(SurfaceChecks, DisjointSpheresBoundTheSumOfTheirVolumes) {
  const TriSurface a = icosphere(2, 0.05);
  const TriSurface b = icosphere(2, 0.02, {0.2, 0.0, 0.0});
  const SurfaceReport rep = check_surface(merged(a, b));
  EXPECT_FALSE(rep.self_intersects);
  EXPECT_TRUE(rep.bounds_volume);
  EXPECT_NEAR(rep.enclosed_volume, check_surface(a).enclosed_volume + check_surface(b).enclosed_volume, 1e-15);
}

TEST(SurfaceChecks, NestedShellBoundsVolumeOnlyWhenInnerSphereFacesInward) {
  const TriSurface outer = icosphere(2, 0.05);
  const TriSurface inner = icosphere(2, 0.03);
  const double shell = check_surface(outer).enclosed_volume - check_surface(inner).enclosed_volume;
  const SurfaceReport hollow = check_surface(merged(outer, flipped(inner)));
  EXPECT_TRUE(hollow.outward);
  EXPECT_TRUE(hollow.bounds_volume);
  EXPECT_NEAR(hollow.enclosed_volume, shell, 1e-15);
  EXPECT_NO_THROW(require_closed_outward(merged(outer, flipped(inner)), "wall"));

  const SurfaceReport both_outward = check_surface(merged(outer, inner));
  EXPECT_FALSE(both_outward.self_intersects);
  EXPECT_FALSE(both_outward.bounds_volume);
  EXPECT_EQ(failure_of_require(merged(outer, inner), "wall"), "wall: does not bound a volume");
}

TEST(SurfaceChecks, FinOnCubeEdgeIsNonManifoldWithoutCrashing) {
  TriSurface s = cube(0.01, Eigen::Vector3d::Zero());
  s.vertices.conservativeResize(9, 3);
  s.vertices.row(8) << 0.005, -0.01, -0.01;
  s.faces.conservativeResize(13, 3);
  s.faces.row(12) << 0, 1, 8;  // a third face on cube edge 0-1
  const SurfaceReport rep = check_surface(s);
  EXPECT_EQ(rep.non_manifold_edges, 1);
  EXPECT_EQ(rep.boundary_edges, 2);
  EXPECT_EQ(rep.self_intersecting_pairs, -1);
  EXPECT_FALSE(rep.closed);
  EXPECT_FALSE(rep.outward);
  EXPECT_NEAR(rep.area, 6e-4 + 0.5 * 0.01 * std::sqrt(2.0) * 0.01, 1e-15);
  EXPECT_EQ(failure_of_require(s, "fin"), "fin: non-manifold (1 edges shared by more than two faces)");
}

TEST(SurfaceChecks, CubesTouchingAtOneVertexAreNonManifold) {
  TriSurface s = merged(cube(0.01, Eigen::Vector3d::Zero()), cube(0.01, {0.01, 0.01, 0.01}));
  // Weld the touching corners (vertex 7 of the first cube, vertex 0 of the second) into one.
  for (long f = 0; f < s.faces.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (s.faces(f, c) == 8) s.faces(f, c) = 7;
  const SurfaceReport rep = check_surface(s);
  EXPECT_EQ(rep.non_manifold_vertices, 1);
  EXPECT_EQ(rep.non_manifold_edges, 0);
  EXPECT_EQ(rep.boundary_edges, 0);
  EXPECT_EQ(rep.inconsistent_edges, 0);
  EXPECT_FALSE(rep.closed);
  EXPECT_EQ(failure_of_require(s, "bowtie"), "bowtie: non-manifold (1 vertices where separate fans of faces meet)");
}

TEST(SurfaceChecks, OneFlippedFaceGivesThreeInconsistentEdges) {
  TriSurface s = icosphere(1, 0.05);
  std::swap(s.faces(7, 1), s.faces(7, 2));
  const SurfaceReport rep = check_surface(s);
  EXPECT_EQ(rep.inconsistent_edges, 3);
  EXPECT_EQ(rep.boundary_edges, 0);
  EXPECT_FALSE(rep.closed);
  EXPECT_EQ(failure_of_require(s, "cavity"),
            "cavity: inconsistently oriented (3 edges traversed in the same direction by both faces)");
}

TEST(SurfaceChecks, OutOfRangeIndexIsAnErrorNamingTheSurface) {
  TriSurface s = cube(0.01, Eigen::Vector3d::Zero());
  s.faces(5, 1) = 8;
  EXPECT_EQ(failure_of_require(s, "outer"), "outer: face 5 has vertex index 8, allowed 0..7");
}

namespace {

// n x n x n grid of hexes filling [0, side]^3, each split into 6 positive tets along its main
// diagonal (the Kuhn split, which conforms across neighbouring hexes). Hex (i, j, k) owns tets
// 6 * (i + n * (j + n * k)) .. + 5.
void tet_grid_cube(int n, double side, Points3& nodes, Tets& tets) {
  auto node = [n](int i, int j, int k) { return i + (n + 1) * (j + (n + 1) * k); };
  nodes.resize((n + 1) * (n + 1) * (n + 1), 3);
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) nodes.row(node(i, j, k)) << side * i / n, side * j / n, side * k / n;
  const std::array<std::array<int, 3>, 6> axis_orders = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  tets.resize(6 * n * n * n, 4);
  long e = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& order : axis_orders) {
          std::array<int, 3> corner = {i, j, k};
          tets(e, 0) = node(corner[0], corner[1], corner[2]);
          for (int step = 0; step < 3; ++step) {
            ++corner[order[step]];
            tets(e, step + 1) = node(corner[0], corner[1], corner[2]);
          }
          const double v = gisim::geom::tet_signed_volume(nodes.row(tets(e, 0)), nodes.row(tets(e, 1)),
                                                          nodes.row(tets(e, 2)), nodes.row(tets(e, 3)));
          if (v < 0) std::swap(tets(e, 2), tets(e, 3));
          ++e;
        }
}

}  // namespace

TEST(SurfaceChecks, BoundaryOfTetGridCubeIsClosedOutwardCube) {
  const int n = 3;
  const double side = 0.03;
  Points3 nodes;
  Tets tets;
  tet_grid_cube(n, side, nodes, tets);
  std::vector<int> all(tets.rows());
  for (int e = 0; e < tets.rows(); ++e) all[e] = e;
  const TriSurface s = boundary_surface(nodes, tets, all);
  EXPECT_EQ(s.faces.rows(), 2 * 6 * n * n);
  // Interior nodes are dropped: (n+1)^3 - (n-1)^3.
  EXPECT_EQ(s.vertices.rows(), (n + 1) * (n + 1) * (n + 1) - (n - 1) * (n - 1) * (n - 1));
  const SurfaceReport rep = check_surface(s);
  EXPECT_TRUE(rep.closed);
  EXPECT_TRUE(rep.outward);
  EXPECT_TRUE(rep.bounds_volume);
  EXPECT_NEAR(rep.enclosed_volume, side * side * side, 1e-12 * side * side * side);
  EXPECT_NEAR(rep.area, 6.0 * side * side, 1e-14);
}

TEST(SurfaceChecks, BoundaryOfBottomLayerOfTetsIsASlab) {
  const int n = 3;
  const double side = 0.03;
  Points3 nodes;
  Tets tets;
  tet_grid_cube(n, side, nodes, tets);
  std::vector<int> bottom(6 * n * n);
  for (int e = 0; e < 6 * n * n; ++e) bottom[e] = e;
  const TriSurface s = boundary_surface(nodes, tets, bottom);
  // Two n x n faces and four n x 1 sides, two triangles per square.
  EXPECT_EQ(s.faces.rows(), 2 * (2 * n * n + 4 * n));
  EXPECT_EQ(s.vertices.rows(), 2 * (n + 1) * (n + 1));
  const SurfaceReport rep = check_surface(s);
  EXPECT_TRUE(rep.outward);
  EXPECT_NEAR(rep.enclosed_volume, side * side * side / n, 1e-12 * side * side * side);
}

TEST(SurfaceChecks, BoundarySurfaceRejectsBadTetIds) {
  Points3 nodes;
  Tets tets;
  tet_grid_cube(1, 0.01, nodes, tets);
  EXPECT_THROW(boundary_surface(nodes, tets, {0, 6}), std::runtime_error);
  EXPECT_THROW(boundary_surface(nodes, tets, {2, 2}), std::runtime_error);
}
