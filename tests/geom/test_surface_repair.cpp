#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "libgeom/checks/surface_checks.hpp"
#include "libgeom/import/surface_repair.hpp"
#include "test_shapes.hpp"

using gisim::geom::CavitySurface;
using gisim::geom::check_surface;
using gisim::geom::clip_cavity_end;
using gisim::geom::remesh_cavity_surface;
using gisim::geom::repair_cavity_surface;
using gisim::geom::SurfaceReport;
using gisim::geom::TriSurface;
using gisim::geom::testing::icosphere;

namespace {

const double kPi = 3.14159265358979323846;
const double kRadius = 0.02;
const double kLength = 0.15;
const int kAround = 48;
const int kRings = 58;  // 57 rows of 2.63 mm, about the 2.62 mm of a ring edge
const double kStraight = std::numeric_limits<double>::infinity();

// The tube's centreline: from the origin up +z, bent toward +x on a circle of `bend` radius.
Eigen::Vector3d centreline(double s, double bend) {
  if (std::isinf(bend)) return {0.0, 0.0, s};
  return {bend * (1.0 - std::cos(s / bend)), 0.0, bend * std::sin(s / bend)};
}

Eigen::Vector3d tangent(double s, double bend) {
  if (std::isinf(bend)) return Eigen::Vector3d::UnitZ();
  return {std::sin(s / bend), 0.0, std::cos(s / bend)};
}

// Open tube of `rings` rings of `around` vertices (ring k, vertex j is k * around + j), rings
// aligned so that every quad is planar on the straight tube, faces outward, both ends open.
TriSurface tube(double bend = kStraight, int around = kAround, int rings = kRings) {
  TriSurface s;
  s.vertices.resize(rings * around, 3);
  for (int k = 0; k < rings; ++k) {
    const double arc = kLength * k / (rings - 1);
    const Eigen::Vector3d t = tangent(arc, bend);
    const Eigen::Vector3d u = Eigen::Vector3d::UnitY().cross(t);
    for (int j = 0; j < around; ++j) {
      const double phi = 2.0 * kPi * j / around;
      s.vertices.row(k * around + j) =
          centreline(arc, bend) + kRadius * (std::cos(phi) * u + std::sin(phi) * Eigen::Vector3d::UnitY());
    }
  }
  s.faces.resize(2 * (rings - 1) * around, 3);
  for (int k = 0; k + 1 < rings; ++k)
    for (int j = 0; j < around; ++j) {
      const int a = k * around + j, b = k * around + (j + 1) % around;
      const int c = b + around, d = a + around;
      s.faces.row(2 * (k * around + j)) << a, b, c;
      s.faces.row(2 * (k * around + j) + 1) << a, c, d;
    }
  return s;
}

// Area and volume of the straight tube's 48-gon prism, which the faceted surface has exactly.
const double kChord = 2.0 * kRadius * std::sin(kPi / kAround);
const double kPolygonArea = 0.5 * kAround * kRadius * kRadius * std::sin(2.0 * kPi / kAround);

Eigen::Vector3d corner(const TriSurface& s, long f, int c) { return s.vertices.row(s.faces(f, c)).transpose(); }

Eigen::Vector3d face_normal(const TriSurface& s, long f) {
  return (corner(s, f, 1) - corner(s, f, 0)).cross(corner(s, f, 2) - corner(s, f, 0));
}

double area(const TriSurface& s) {
  double a = 0.0;
  for (long f = 0; f < s.faces.rows(); ++f) a += 0.5 * face_normal(s, f).norm();
  return a;
}

// Faces of the straight tube whose normal points away from the z axis.
long radially_outward_faces(const TriSurface& s) {
  long count = 0;
  for (long f = 0; f < s.faces.rows(); ++f) {
    Eigen::Vector3d radial = (corner(s, f, 0) + corner(s, f, 1) + corner(s, f, 2)) / 3.0;
    radial.z() = 0.0;
    count += face_normal(s, f).dot(radial) > 0.0;
  }
  return count;
}

// The surface with each end closed by a fan (loop[i], loop[i+1], centroid), the orientation the
// header promises; check_surface then tells whether the ends are the whole boundary, whether
// they run the right way, and the enclosed volume.
TriSurface capped(const CavitySurface& c) {
  TriSurface s = c.surface;
  long fans = 0;
  for (const auto& end : c.ends) fans += static_cast<long>(end.size());
  const long n = s.vertices.rows(), k = s.faces.rows();
  s.vertices.conservativeResize(n + static_cast<long>(c.ends.size()), 3);
  s.faces.conservativeResize(k + fans, 3);
  long row = k;
  for (std::size_t e = 0; e < c.ends.size(); ++e) {
    const auto& end = c.ends[e];
    const int centre = static_cast<int>(n + e);
    s.vertices.row(centre).setZero();
    for (int v : end) s.vertices.row(centre) += c.surface.vertices.row(v) / static_cast<double>(end.size());
    for (std::size_t i = 0; i < end.size(); ++i) s.faces.row(row++) << end[i], end[(i + 1) % end.size()], centre;
  }
  return s;
}

// A capped surface that is closed, consistently oriented, outward; returns its volume.
double closed_outward_volume(const CavitySurface& c) {
  const SurfaceReport r = check_surface(capped(c));
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.self_intersecting_pairs, 0);
  EXPECT_TRUE(r.outward);
  return r.enclosed_volume;
}

TriSurface without_faces(const TriSurface& s, const std::function<bool(long)>& removed) {
  TriSurface out;
  out.vertices = s.vertices;
  out.faces.resize(s.faces.rows(), 3);
  long row = 0;
  for (long f = 0; f < s.faces.rows(); ++f)
    if (!removed(f)) out.faces.row(row++) = s.faces.row(f);
  out.faces.conservativeResize(row, 3);
  return out;
}

// Face index of the quad at ring row k, around position j (its first triangle).
long quad(int k, int j) { return 2 * (k * kAround + j); }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

double distance_to_plane(const Eigen::Vector3d& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& normal) {
  return std::abs((p - origin).dot(normal.normalized()));
}

double max_end_distance(const CavitySurface& c, int end, const Eigen::Vector3d& origin, const Eigen::Vector3d& normal) {
  double worst = 0.0;
  for (int v : c.ends[end])
    worst = std::max(worst, distance_to_plane(c.surface.vertices.row(v).transpose(), origin, normal));
  return worst;
}

}  // namespace

TEST(SurfaceRepair, CleanOpenTubePassesUnchangedWithTwoOutwardEnds) {
  const TriSurface t = tube();
  const CavitySurface c = repair_cavity_surface(t, "tube.stl");
  EXPECT_EQ(c.log.input_vertices, kRings * kAround);
  EXPECT_EQ(c.log.input_faces, 2 * (kRings - 1) * kAround);
  EXPECT_EQ(c.log.merged_vertices, 0);
  EXPECT_EQ(c.log.removed_degenerate_faces, 0);
  EXPECT_EQ(c.log.removed_duplicate_faces, 0);
  EXPECT_EQ(c.log.removed_components, 0);
  EXPECT_EQ(c.log.flipped_faces, 0);
  EXPECT_EQ(c.log.filled_holes, 0);
  EXPECT_EQ(c.log.filled_hole_faces, 0);
  EXPECT_EQ(c.log.ends, 2);
  ASSERT_EQ(c.ends.size(), 2u);
  EXPECT_EQ(c.ends[0].size(), static_cast<std::size_t>(kAround));
  EXPECT_EQ(c.ends[1].size(), static_cast<std::size_t>(kAround));
  EXPECT_EQ(c.surface.vertices, t.vertices);
  EXPECT_EQ(c.surface.faces, t.faces);
  const double volume = closed_outward_volume(c);
  // The 48-gon prism exactly; pi r^2 L less the polygon's known 0.285 % deficit.
  EXPECT_NEAR(volume, kPolygonArea * kLength, 1e-12 * kPolygonArea * kLength);
  EXPECT_NEAR(volume / (kPi * kRadius * kRadius * kLength), std::sin(2.0 * kPi / kAround) / (2.0 * kPi / kAround),
              1e-12);
}

TEST(SurfaceRepair, ClosedIcospherePassesWithNoEnds) {
  const CavitySurface c = repair_cavity_surface(icosphere(3, 0.03), "sphere.ply");
  EXPECT_EQ(c.log.ends, 0);
  EXPECT_TRUE(c.ends.empty());
  EXPECT_EQ(c.log.flipped_faces, 0);
  EXPECT_GT(closed_outward_volume(c), 0.99 * 4.0 / 3.0 * kPi * 0.03 * 0.03 * 0.03);
}

TEST(SurfaceRepair, SmallHoleIsFilledOnTheWallAndItsAreaRestored) {
  // A finer tube (1.3 mm edges), so that the fill needs new vertices, and fairing has to bend
  // them onto the wall: a flat fill of this hole would sag up to 0.5 mm below it.
  const TriSurface t = tube(kStraight, 96, 115);
  const Eigen::Vector3d centre(kRadius, 0.0, 0.5 * kLength);
  const TriSurface holed = without_faces(t, [&](long f) {
    for (int c = 0; c < 3; ++c)
      if ((corner(t, f, c) - centre).norm() < 0.0028) return true;
    return false;
  });
  const long removed = t.faces.rows() - holed.faces.rows();
  ASSERT_GT(removed, 30);
  const double hole_area = area(t) - area(holed);
  const CavitySurface c = repair_cavity_surface(holed, "holed.stl");
  // One filled hole and no third end: it was narrower than 1 cm.
  EXPECT_EQ(c.log.filled_holes, 1);
  EXPECT_EQ(c.log.ends, 2);
  EXPECT_EQ(c.ends.size(), 2u);
  closed_outward_volume(c);  // the ends are the whole boundary
  // Vertices inside the hole are the fill's; all lie on the wall within 0.05 mm.
  long inside = 0;
  double off_wall = 0.0;
  for (long i = 0; i < c.surface.vertices.rows(); ++i) {
    const Eigen::Vector3d p = c.surface.vertices.row(i).transpose();
    if ((p - centre).norm() >= 0.0028) continue;
    ++inside;
    off_wall = std::max(off_wall, std::abs(std::hypot(p.x(), p.y()) - kRadius));
  }
  EXPECT_GT(inside, 0);
  EXPECT_LE(off_wall, 5e-5);
  // The fill's area is the removed patch's within 2 % of the patch (0.002 % of the tube).
  EXPECT_NEAR(area(c.surface), area(t), 0.02 * hole_area);
}

TEST(SurfaceRepair, FlippedPatchIsReorientedToMatchItsNeighbours) {
  const TriSurface t = tube();
  // 48 faces at the bottom end, including face 0, where CGAL's orientation starts.
  TriSurface patched = t;
  long patch = 0;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 8; ++j)
      for (long f : {quad(k, j), quad(k, j) + 1}) {
        patched.faces.row(f) = t.faces.row(f).reverse();
        ++patch;
      }
  ASSERT_EQ(radially_outward_faces(patched), t.faces.rows() - patch);
  const CavitySurface c = repair_cavity_surface(patched, "patched.obj");
  EXPECT_EQ(c.log.flipped_faces, patch);
  EXPECT_EQ(radially_outward_faces(c.surface), t.faces.rows());
  EXPECT_NEAR(closed_outward_volume(c), kPolygonArea * kLength, 1e-12 * kPolygonArea * kLength);
}

TEST(SurfaceRepair, InvertedSurfaceIsFlippedOutward) {
  TriSurface inverted = tube();
  inverted.faces.col(1).swap(inverted.faces.col(2));
  ASSERT_EQ(radially_outward_faces(inverted), 0);
  const CavitySurface c = repair_cavity_surface(inverted, "inverted.stl");
  EXPECT_EQ(c.log.flipped_faces, inverted.faces.rows());
  EXPECT_EQ(radially_outward_faces(c.surface), inverted.faces.rows());
  EXPECT_NEAR(closed_outward_volume(c), kPolygonArea * kLength, 1e-12 * kPolygonArea * kLength);

  TriSurface sphere = icosphere(2, 0.03);
  sphere.faces.col(1).swap(sphere.faces.col(2));
  const CavitySurface s = repair_cavity_surface(sphere, "sphere.stl");
  EXPECT_EQ(s.log.flipped_faces, sphere.faces.rows());
  EXPECT_GT(closed_outward_volume(s), 0.0);
}

TEST(SurfaceRepair, StlLikeSoupIsWeldedIntoTheTube) {
  const TriSurface t = tube();
  // Each triangle with its own three corners, each moved by up to 1e-11 m (the weld tolerance
  // is 1e-9 of the 0.155 m diagonal, 1.6e-10 m).
  TriSurface soup;
  soup.vertices.resize(3 * t.faces.rows(), 3);
  soup.faces.resize(t.faces.rows(), 3);
  for (long f = 0; f < t.faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const double jitter = 1e-11 * std::sin(1.7 * static_cast<double>(3 * f + c));
      soup.vertices.row(3 * f + c) = t.vertices.row(t.faces(f, c)).array() + jitter;
      soup.faces(f, c) = static_cast<int>(3 * f + c);
    }
  const CavitySurface c = repair_cavity_surface(soup, "soup.stl");
  EXPECT_EQ(c.log.merged_vertices, 3 * t.faces.rows() - t.vertices.rows());
  EXPECT_EQ(c.surface.vertices.rows(), t.vertices.rows());
  EXPECT_EQ(c.surface.faces.rows(), t.faces.rows());
  EXPECT_EQ(c.log.flipped_faces, 0);
  EXPECT_EQ(c.log.ends, 2);
  EXPECT_NEAR(closed_outward_volume(c), kPolygonArea * kLength, 1e-8 * kPolygonArea * kLength);
}

TEST(SurfaceRepair, DuplicateFaceAndDebrisComponentAreRemoved) {
  const TriSurface t = tube();
  const TriSurface debris = icosphere(1, 0.003, {0.1, 0.0, 0.05});
  TriSurface s;
  s.vertices.resize(t.vertices.rows() + debris.vertices.rows(), 3);
  s.vertices << t.vertices, debris.vertices;
  s.faces.resize(t.faces.rows() + 1 + debris.faces.rows(), 3);
  s.faces << t.faces, t.faces.row(quad(20, 5)).reverse(),
      (debris.faces.array() + static_cast<int>(t.vertices.rows())).matrix();
  const CavitySurface c = repair_cavity_surface(s, "debris.stl");
  EXPECT_EQ(c.log.removed_duplicate_faces, 1);
  EXPECT_EQ(c.log.removed_components, 1);
  EXPECT_EQ(c.surface.faces, t.faces);
  EXPECT_EQ(c.surface.vertices, t.vertices);
}

TEST(SurfaceRepair, ZeroAreaFaceIsRemoved) {
  const TriSurface t = tube();
  // A face on a ring edge and that edge's midpoint: zero area, and a third face on the edge.
  const int a = t.faces(quad(10, 3), 0), b = t.faces(quad(10, 3), 1);
  TriSurface s = t;
  s.vertices.conservativeResize(t.vertices.rows() + 1, 3);
  s.vertices.row(t.vertices.rows()) = 0.5 * (t.vertices.row(a) + t.vertices.row(b));
  s.faces.conservativeResize(t.faces.rows() + 1, 3);
  s.faces.row(t.faces.rows()) << a, static_cast<int>(t.vertices.rows()), b;
  const CavitySurface c = repair_cavity_surface(s, "sliver.stl");
  EXPECT_EQ(c.log.removed_degenerate_faces, 1);
  EXPECT_EQ(c.surface.faces, t.faces);
  EXPECT_EQ(c.surface.vertices, t.vertices);
}

TEST(SurfaceRepair, RingPushedThroughTheOppositeWallIsRefused) {
  TriSurface t = tube();
  // The half of ring 29 on the +x side moved 2.5 r toward -x, past the wall at x = -r.
  for (int j = 0; j < kAround; ++j)
    if (t.vertices(29 * kAround + j, 0) > 0.0) t.vertices(29 * kAround + j, 0) -= 2.5 * kRadius;
  ASSERT_GT(check_surface(t).self_intersecting_pairs, 0);
  const std::string error = error_of([&] { repair_cavity_surface(t, "patient7.stl"); });
  EXPECT_EQ(error.rfind("patient7.stl: ", 0), 0u) << error;
  EXPECT_NE(error.find("self-intersect"), std::string::npos) << error;
  EXPECT_NE(error.find("intersecting face pairs"), std::string::npos) << error;
  EXPECT_NE(error.find(" m "), std::string::npos) << error;
}

TEST(SurfaceRepair, ThreeWideOpeningsAreRefused) {
  const TriSurface t = tube();
  // A window of 10 x 8 quads (26 mm x 21 mm) in the side: a third opening wider than 1 cm.
  const TriSurface windowed = without_faces(t, [](long f) {
    const long k = f / (2 * kAround), j = (f / 2) % kAround;
    return k >= 20 && k < 30 && j < 8;
  });
  const std::string error = error_of([&] { repair_cavity_surface(windowed, "window.stl"); });
  EXPECT_EQ(error.rfind("window.stl: 3 openings wider than", 0), 0u) << error;
  EXPECT_NE(error.find("at most 2"), std::string::npos) << error;
}

TEST(SurfaceRepair, NonFiniteCoordinateIsRefused) {
  TriSurface t = tube();
  t.vertices(100, 2) = std::numeric_limits<double>::quiet_NaN();
  const std::string error = error_of([&] { repair_cavity_surface(t, "nan.stl"); });
  EXPECT_EQ(error.rfind("nan.stl: ", 0), 0u) << error;
  EXPECT_NE(error.find("non-finite"), std::string::npos) << error;
}

TEST(SurfaceRepair, NonManifoldEdgeIsRefused) {
  const TriSurface t = tube();
  // A fin: a third face on a ring edge, reaching out of the tube.
  const int a = t.faces(quad(10, 3), 0), b = t.faces(quad(10, 3), 1);
  TriSurface s = t;
  s.vertices.conservativeResize(t.vertices.rows() + 1, 3);
  s.vertices.row(t.vertices.rows()) = 1.5 * t.vertices.row(a);
  s.faces.conservativeResize(t.faces.rows() + 1, 3);
  s.faces.row(t.faces.rows()) << a, b, static_cast<int>(t.vertices.rows());
  const std::string error = error_of([&] { repair_cavity_surface(s, "fin.stl"); });
  EXPECT_EQ(error.rfind("fin.stl: non-manifold: 1 edges", 0), 0u) << error;
}

TEST(SurfaceRepair, MoebiusBandIsRefused) {
  const int n = 60;
  const double big = 0.05, half_width = 0.01;
  TriSurface band;
  band.vertices.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * i / n;
    for (int side = 0; side < 2; ++side) {
      const double v = side ? half_width : -half_width;
      band.vertices.row(2 * i + side) << (big + v * std::cos(t / 2)) * std::cos(t),
          (big + v * std::cos(t / 2)) * std::sin(t), v * std::sin(t / 2);
    }
  }
  band.faces.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    // After a full turn the half twist has swapped the two sides.
    const int a = 2 * i, b = 2 * i + 1;
    const int c = i + 1 < n ? 2 * i + 3 : 0, d = i + 1 < n ? 2 * i + 2 : 1;
    band.faces.row(2 * i) << a, b, c;
    band.faces.row(2 * i + 1) << a, c, d;
  }
  const std::string error = error_of([&] { repair_cavity_surface(band, "moebius.obj"); });
  EXPECT_EQ(error.rfind("moebius.obj: cannot be oriented", 0), 0u) << error;
}

TEST(SurfaceRepair, ObliqueClipLeavesAFlatEndAndTheAnalyticArea) {
  const CavitySurface c = repair_cavity_surface(tube(), "tube.stl");
  // Through the axis at z = 7.5 cm, tilted 30 degrees: the kept wall reaches z = c -+ r tan 30.
  const double height = 0.075, tilt = 30.0 * kPi / 180.0;
  const Eigen::Vector3d origin(0.0, 0.0, height), normal(std::sin(tilt), 0.0, std::cos(tilt));
  const CavitySurface clipped = clip_cavity_end(c, origin, normal, "tube.stl");
  ASSERT_EQ(clipped.ends.size(), 2u);
  EXPECT_EQ(clipped.log.ends, 2);
  // End 0 is the bottom end as it was; end 1 the cut, which replaced the removed top end.
  for (int v : clipped.ends[0]) EXPECT_EQ(clipped.surface.vertices(v, 2), 0.0);
  EXPECT_LE(max_end_distance(clipped, 1, origin, normal), 1e-12);
  for (long i = 0; i < clipped.surface.vertices.rows(); ++i)
    EXPECT_LE((clipped.surface.vertices.row(i).transpose() - origin).dot(normal), 1e-12);
  // The wall below a plane through the axis has the area of the wall below its height on the
  // axis: 2 pi r c for the cylinder, 48 chords times c for the 48-gon prism.
  EXPECT_NEAR(area(clipped.surface), 2.0 * kPi * kRadius * height, 0.01 * 2.0 * kPi * kRadius * height);
  EXPECT_NEAR(area(clipped.surface), kAround * kChord * height, 1e-9 * kAround * kChord * height);
  EXPECT_NEAR(closed_outward_volume(clipped), kPolygonArea * height, 1e-9 * kPolygonArea * height);
}

TEST(SurfaceRepair, ClipOfClosedSurfaceMakesOneEnd) {
  const double radius = 0.03, height = 0.01;
  const CavitySurface c = repair_cavity_surface(icosphere(4, radius), "sphere.ply");
  const CavitySurface clipped = clip_cavity_end(c, {0.0, 0.0, height}, {0.0, 0.0, 1.0}, "sphere.ply");
  ASSERT_EQ(clipped.ends.size(), 1u);
  EXPECT_LE(max_end_distance(clipped, 0, {0.0, 0.0, height}, {0.0, 0.0, 1.0}), 1e-12);
  // The ball below z = h, a cap of height R + h: pi (R + h)^2 (2R - h) / 3; the inscribed
  // icosphere of level 4 encloses 0.2 % less.
  const double cap = kPi * (radius + height) * (radius + height) * (2.0 * radius - height) / 3.0;
  EXPECT_NEAR(closed_outward_volume(clipped), cap, 0.005 * cap);
}

TEST(SurfaceRepair, ClipThatMissesOrRemovesEverythingIsRefused) {
  const CavitySurface c = repair_cavity_surface(tube(), "tube.stl");
  const std::string misses = error_of([&] { clip_cavity_end(c, {0.0, 0.0, 0.2}, {0.0, 0.0, 1.0}, "tube.stl"); });
  EXPECT_EQ(misses.rfind("tube.stl: ", 0), 0u) << misses;
  EXPECT_NE(misses.find("does not cut"), std::string::npos) << misses;
  const std::string all = error_of([&] { clip_cavity_end(c, {0.0, 0.0, -0.01}, {0.0, 0.0, 1.0}, "tube.stl"); });
  EXPECT_NE(all.find("removes the whole surface"), std::string::npos) << all;
  // Along the axis: the cut is two lines from end to end, which cross both ends.
  const std::string along = error_of([&] { clip_cavity_end(c, {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, "tube.stl"); });
  EXPECT_NE(along.find("crosses end"), std::string::npos) << along;
}

TEST(SurfaceRepair, RemeshKeepsFlatEndsVolumeAndOrientation) {
  const double bend = 0.25, target = 0.004;
  const CavitySurface c = repair_cavity_surface(tube(bend), "bent.stl");
  // Both ends cut 15 degrees off square to the centreline, 2 cm in from them.
  auto tilted = [&](double s, double sign) {
    const Eigen::Vector3d t = tangent(s, bend);
    return Eigen::Vector3d(sign * (std::cos(0.26) * t + std::sin(0.26) * Eigen::Vector3d::UnitY().cross(t)));
  };
  const Eigen::Vector3d top_origin = centreline(kLength - 0.02, bend), top_normal = tilted(kLength - 0.02, 1.0);
  const Eigen::Vector3d bottom_origin = centreline(0.02, bend), bottom_normal = tilted(0.02, -1.0);
  const CavitySurface clipped =
      clip_cavity_end(clip_cavity_end(c, top_origin, top_normal, "bent.stl"), bottom_origin, bottom_normal, "bent.stl");
  ASSERT_EQ(clipped.ends.size(), 2u);
  const double before = closed_outward_volume(clipped);

  const CavitySurface remeshed = remesh_cavity_surface(clipped, target);
  ASSERT_EQ(remeshed.ends.size(), 2u);
  // The ends kept their order: the bottom (end 0) and the top cut (end 1).
  EXPECT_LE(max_end_distance(remeshed, 0, bottom_origin, bottom_normal), 1e-9);
  EXPECT_LE(max_end_distance(remeshed, 1, top_origin, top_normal), 1e-9);
  EXPECT_NEAR(closed_outward_volume(remeshed), before, 0.01 * before);

  std::set<std::pair<int, int>> edges;
  for (long f = 0; f < remeshed.surface.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      edges.insert(std::minmax(remeshed.surface.faces(f, k), remeshed.surface.faces(f, (k + 1) % 3)));
  long within = 0;
  for (const auto& [a, b] : edges) {
    const double length = (remeshed.surface.vertices.row(a) - remeshed.surface.vertices.row(b)).norm();
    within += length >= 0.6 * target && length <= 1.5 * target;
  }
  const double fraction = static_cast<double>(within) / static_cast<double>(edges.size());
  // The ends were remeshed too: the clips left loop edges as short as 0.04 mm.
  for (const auto& end : remeshed.ends)
    for (std::size_t i = 0; i < end.size(); ++i) {
      const double length =
          (remeshed.surface.vertices.row(end[i]) - remeshed.surface.vertices.row(end[(i + 1) % end.size()])).norm();
      EXPECT_GE(length, 0.5 * target);
      EXPECT_LE(length, 1.5 * target);
    }
  RecordProperty("edge_fraction_within_0.6_1.5", std::to_string(fraction));
  EXPECT_GE(fraction, 0.97);  // 0.991 measured; 0.958 when the ends are protected
}
