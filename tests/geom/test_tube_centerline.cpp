// The centerline and section planes of an imported tube-like cavity (libgeom/import), checked
// against an ellipsoid bent along a circular arc (tube_shapes.hpp), whose centerline and
// sections are known in closed form.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "libgeom/import/tube_centerline.hpp"
#include "libgeom/stomach/geometry_params.hpp"
#include "tube_shapes.hpp"

using namespace gisim::geom;
using gisim::geom::testing::BentEllipsoidTube;

namespace {

const std::string kDefaults = std::string(GISIM_DATA_DIR) + "/stomach.json";
const double kPi = 3.14159265358979323846;

// R = 0.12 m, Theta = 1.5 rad, A = 0.04 m, B = 0.03 m, xi0 = 0.9 (the defaults), 120 rings of 96
// vertices: edges 0.6-3.4 mm around and 0.65-2.6 mm along. The mesh is deliberately uneven
// (vertices 1.9 times denser on the inside of the bend than outside, and rings skewed along
// the tube by up to 10% of its length), so the fits must not depend on how the surface is
// meshed, as a segmentation's mesh would not be even either.
BentEllipsoidTube graded_tube() {
  BentEllipsoidTube t;
  t.angular_grading = 0.3;
  t.axial_skew = 0.3;
  return t;
}

TubeEnds ends_of(const BentEllipsoidTube& t) { return {gisim::geom::testing::bent_ellipsoid_end_loops(t)}; }

Eigen::Vector3d point(const Centerline& c, Eigen::Index i) { return c.points.row(i).transpose(); }

// The largest distance of the centerline's samples from the tube's arc, from arc length `from` on.
double max_distance_to_arc(const BentEllipsoidTube& t, const Centerline& c, double from = 0) {
  double worst = 0;
  for (Eigen::Index i = 0; i < c.points.rows(); ++i)
    if (c.s(i) >= from) worst = std::max(worst, t.distance_to_arc(point(c, i)));
  return worst;
}

// The surface without the faces `drop` selects, its unused vertices removed; `index` maps old
// vertex indices to new ones (-1: removed).
TriSurface without_faces(const TriSurface& s, const std::function<bool(int)>& drop, std::vector<int>& index) {
  std::vector<int> kept;
  for (int f = 0; f < s.faces.rows(); ++f)
    if (!drop(f)) kept.push_back(f);
  index.assign(static_cast<std::size_t>(s.vertices.rows()), -1);
  TriSurface out;
  out.faces.resize(static_cast<long>(kept.size()), 3);
  int n = 0;
  for (std::size_t k = 0; k < kept.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      int& v = index[s.faces(kept[k], c)];
      if (v < 0) v = n++;
      out.faces(static_cast<long>(k), c) = v;
    }
  out.vertices.resize(n, 3);
  for (std::size_t v = 0; v < index.size(); ++v)
    if (index[v] >= 0) out.vertices.row(index[v]) = s.vertices.row(static_cast<long>(v));
  return out;
}

std::string refusal(const TriSurface& s, const TubeEnds& ends, const std::string& source) {
  try {
    tube_centerline(s, ends, source);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(BentEllipsoidTube, MeshIsOutwardAndEnclosesTheClosedFormVolume) {
  for (const bool closed : {false, true}) {
    BentEllipsoidTube t = graded_tube();
    t.closed_fundus = closed;
    const TriSurface s = bent_ellipsoid_surface(t);
    // Signed volume of the faces, each open end closed by a fan about its centroid, turned
    // against the boundary's direction.
    const auto corner = [&](int v) { return Eigen::Vector3d(s.vertices.row(v).transpose()); };
    double volume = 0;
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f)
      volume += corner(s.faces(f, 0)).dot(corner(s.faces(f, 1)).cross(corner(s.faces(f, 2)))) / 6;
    const auto loops = gisim::geom::testing::boundary_loops(s);
    ASSERT_EQ(loops.size(), closed ? 1u : 2u);
    for (const auto& loop : loops) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (int v : loop) centre += corner(v) / double(loop.size());
      for (std::size_t i = 0; i < loop.size(); ++i)
        volume += centre.dot(corner(loop[(i + 1) % loop.size()]).cross(corner(loop[i]))) / 6;
    }
    // Inscribed polygons of 96 sides and chords of the rings' spacing lose about 0.1%.
    EXPECT_NEAR(volume / t.volume(), 1.0, 0.005) << (closed ? "closed fundus" : "open");
  }
}

TEST(TubeCenterline, FollowsTheBentEllipsoidsArc) {
  const BentEllipsoidTube t = graded_tube();
  const Centerline c = tube_centerline(bent_ellipsoid_surface(t), ends_of(t), "tube");
  const double worst = max_distance_to_arc(t, c);
  // Where the tube narrows as it bends, the harmonic field's level curves are not quite its
  // normal sections: their centroids lie up to 0.62 mm (1.55% of A) outside the arc on any mesh
  // (0.615, 0.619, 0.620 mm with 60, 120, 240 rings), which also lengthens the centerline by
  // 0.29%. The vertex mean of the level curves instead of their area centroid is 6.5 mm off here,
  // uniform (graph Laplacian) weights instead of cotangent ones 3.3 mm.
  EXPECT_LT(worst, 0.02 * t.semi_a);
  EXPECT_NEAR(c.length, t.length(), 0.005 * t.length());
  // The planes file's sampling: from the fundus end, >= 200 intervals about 1 mm apart, unit
  // tangents along the arc's within 6 degrees: the centroids' drift off the arc near the ends
  // turns the curve by up to 5 degrees where it must leave the end loops along their normals.
  ASSERT_GE(c.s.size(), 201);
  EXPECT_EQ(c.s(0), 0.0);
  EXPECT_NEAR(c.s(c.s.size() - 1), c.length, 1e-12);
  double worst_angle = 0;
  for (Eigen::Index i = 0; i < c.s.size(); ++i) {
    if (i > 0) {
      EXPECT_LE(c.s(i) - c.s(i - 1), 0.001 + 1e-12);
    }
    const Eigen::Vector3d tangent = c.tangents.row(i).transpose();
    EXPECT_NEAR(tangent.norm(), 1.0, 1e-12);
    worst_angle = std::max(worst_angle, std::acos(std::min(1.0, tangent.dot(t.tangent(t.arc_length_at(point(c, i)))))));
  }
  EXPECT_LT(worst_angle, 6 * kPi / 180);
}

TEST(TubeCenterline, SectionsAtThePlaneFractionsAreTheTubesEllipses) {
  const BentEllipsoidTube t = graded_tube();
  const GeometryParams params = read_geometry_params(kDefaults);
  const std::vector<double> fractions = plane_fractions(StomachLayout(params.stomach, params.source));
  ASSERT_EQ(fractions.size(), 14u);
  // As built and upside down (a half turn about x), which flips the raw eigenvectors' sign
  // here: the major axis' sign must come from the rule, not from the frame it is computed in.
  for (const Eigen::Matrix3d& turn : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()),
                                      Eigen::Matrix3d(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))}) {
    TriSurface surface = bent_ellipsoid_surface(t);
    surface.vertices = (surface.vertices * turn.transpose()).eval();
    TubeEnds ends = ends_of(t);
    ends.fundus_hint = turn * t.center(0);
    const Centerline c = tube_centerline(surface, ends, "tube");
    Eigen::Vector3d previous;
    for (std::size_t k = 0; k < fractions.size(); ++k) {
      const double s = fractions[k] * c.length;
      const FittedSection f = fit_section(surface, c, s, "tube", k > 0 ? &previous : nullptr);
      previous = f.plane.major_axis;
      SectionPlane p = f.plane;  // back in the tube's own frame
      for (Eigen::Vector3d* v : {&p.origin, &p.normal, &p.major_axis, &p.minor_axis}) *v = turn.transpose() * *v;
      const double sa = t.arc_length_at(p.origin);
      SCOPED_TRACE("plane " + std::to_string(k + 1) + " at s = " + std::to_string(s));
      // The inscribed polygons and the plane's tilt (<= 5 degrees, as the tangents) change the fit
      // by under 0.7%; 2% leaves room for the origin's error along the tube where it narrows
      // fastest (da/ds = 0.9).
      EXPECT_NEAR(p.semi_major / t.a(sa), 1.0, 0.02);
      EXPECT_NEAR(p.semi_minor / t.b(sa), 1.0, 0.02);
      EXPECT_NEAR(f.area / (kPi * t.a(sa) * t.b(sa)), 1.0, 0.03);
      // The tube is symmetric about the bend plane, so the major axis lies in it (to 1e-4: the
      // faces' diagonals all lean one way), pointing away from the bend's centre: tilted from the
      // analytic outward direction by the plane's tilt.
      EXPECT_LT(std::abs(p.major_axis.y()), 1e-3);
      EXPECT_GT(p.major_axis.dot(t.outward(sa)), std::cos(6 * kPi / 180));
      EXPECT_NEAR(p.minor_axis.dot(p.normal.cross(p.major_axis)), 1.0, 1e-12);
      EXPECT_NEAR(p.arc_length, s, 1e-12);
      // On the centerline, hence within its 2% of A of the arc; the section's own centroid moves
      // by about a (da/ds) tilt more (1.1 mm at plane 13, where a tilted plane cuts a cone).
      EXPECT_LT(t.distance_to_arc(p.origin), 0.02 * t.semi_a);
      EXPECT_LT(f.centroid_offset, 0.04 * t.semi_a);
    }
  }
}

TEST(TubeCenterline, MajorAxisFollowsThePreviousOneWhereTheTubeIsStraight) {
  // The arc of 50 m radius bends a section's sides by a kappa = 8e-4, under the 1% that counts
  // as a bend: the sign comes from previous_major.
  BentEllipsoidTube t;
  t.radius = 50;
  t.angle = 0.18 / t.radius;
  t.rings = 60;
  t.segments = 48;
  const TriSurface surface = bent_ellipsoid_surface(t);
  const Centerline c = tube_centerline(surface, ends_of(t), "straight tube");
  for (const double sign : {1.0, -1.0}) {
    const Eigen::Vector3d previous = sign * t.outward(0.5 * t.length());
    const FittedSection f = fit_section(surface, c, 0.5 * c.length, "straight tube", &previous);
    EXPECT_GT(f.plane.major_axis.dot(previous), std::cos(2 * kPi / 180));
  }
}

TEST(TubeCenterline, FundusIsTheEndNearestTheHintElseTheHigherOne) {
  BentEllipsoidTube t;
  t.rings = 60;
  t.segments = 48;
  const TriSurface surface = bent_ellipsoid_surface(t);
  const Eigen::Vector3d top = t.center(0), bottom = t.center(t.length());
  // Loop centroids of a 48-gon inscribed in the end ellipses: well within 0.1 mm of the centres.
  const double tol = 1e-4;

  TubeEnds ends = ends_of(t);
  Centerline c = tube_centerline(surface, ends, "tube");
  EXPECT_LT((point(c, 0) - top).norm(), tol) << "no hint: the higher end is the fundus";

  std::swap(ends.loops[0], ends.loops[1]);
  c = tube_centerline(surface, ends, "tube");
  EXPECT_LT((point(c, 0) - top).norm(), tol) << "no hint: the loops' order does not matter";

  ends.fundus_hint = bottom + Eigen::Vector3d(0.01, 0.02, -0.03);
  c = tube_centerline(surface, ends, "tube");
  EXPECT_LT((point(c, 0) - bottom).norm(), tol) << "the hint picks the lower end";
  EXPECT_LT((point(c, c.points.rows() - 1) - top).norm(), tol);

  // Turned upside down (a half turn about y), the other end is the higher one.
  TriSurface turned = surface;
  const Eigen::Matrix3d half_turn = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY()).toRotationMatrix();
  turned.vertices = (turned.vertices * half_turn.transpose()).eval();
  c = tube_centerline(turned, ends_of(t), "tube");
  EXPECT_LT((point(c, 0) - half_turn * bottom).norm(), tol);
}

TEST(TubeCenterline, ClosedFundusStartsAtTheApex) {
  BentEllipsoidTube t = graded_tube();
  t.closed_fundus = true;
  const TriSurface surface = bent_ellipsoid_surface(t);
  const TubeEnds ends = ends_of(t);
  ASSERT_EQ(ends.loops.size(), 1u);
  const Centerline c = tube_centerline(surface, ends, "closed tube");
  const double worst = max_distance_to_arc(t, c);
  // The apex found lies 3.5 mm (3.2 to 4.7 mm on meshes of 60 to 240 rings) to the outside of
  // the bent dome's pole, where the dome is nearly normal to the arc, so the length hardly
  // changes (+0.46%, mostly the narrowing open end's and the dome's level curves' drift). The
  // torsion field's peak alone is 17 mm off the pole, the farthest vertex by edge paths 40 mm.
  EXPECT_LT((point(c, 0) - t.center(0)).norm(), 0.15 * t.semi_a);
  EXPECT_LT(worst, 0.15 * t.semi_a);
  EXPECT_LT(max_distance_to_arc(t, c, t.length() / 3), 0.02 * t.semi_a) << "the apex' pull fades along the tube";
  EXPECT_LT((point(c, c.points.rows() - 1) - t.center(t.length())).norm(), 1e-4);
  EXPECT_NEAR(c.length, t.length(), 0.01 * t.length());
}

TEST(TubeCenterline, ClosedAtBothEndsRunsApexToApex) {
  BentEllipsoidTube t;
  t.rings = 80;
  t.segments = 48;
  t.closed_fundus = t.closed_far_end = true;
  const Centerline c = tube_centerline(bent_ellipsoid_surface(t), {}, "capsule");
  // As a closed fundus (ClosedFundusStartsAtTheApex), at both ends: apexes 3.1 mm off the
  // poles, length +0.64%.
  EXPECT_LT((point(c, 0) - t.center(0)).norm(), 0.15 * t.semi_a);
  EXPECT_LT((point(c, c.points.rows() - 1) - t.center(t.length())).norm(), 0.15 * t.semi_a);
  EXPECT_NEAR(c.length, t.length(), 0.01 * t.length());
}

TEST(TubeCenterline, RefusesATubeWithASideBranchOpening) {
  // A branch cut off at the tube's side: an opening mid-tube on the outside of the bend, which
  // the level curves run into.
  BentEllipsoidTube t;
  t.rings = 60;
  t.segments = 48;
  const TriSurface tube = bent_ellipsoid_surface(t);
  std::vector<int> index;
  const TriSurface branched = without_faces(
      tube,
      [&](int f) {
        const int ring = f / (2 * t.segments), j = (f / 2) % t.segments;
        return ring >= 25 && ring < 33 && (j < 5 || j >= t.segments - 5);
      },
      index);
  TubeEnds ends = ends_of(t);
  for (auto& loop : ends.loops)
    for (int& v : loop) v = index[v];
  ASSERT_EQ(gisim::geom::testing::boundary_loops(branched).size(), 3u);
  const std::string m = refusal(branched, ends, "branched.stl");
  EXPECT_EQ(m.rfind("branched.stl: not a tube", 0), 0u) << m;
}

TEST(TubeCenterline, RefusesTwoTubesJoinedInARing) {
  // A torus (tube radius 0.03 m about a 0.1 m circle) opened at two opposite points: between
  // them the surface is two tubes side by side, so level curves there are two loops.
  const int nu = 80, nv = 32;
  TriSurface torus;
  torus.vertices.resize(nu * nv, 3);
  torus.faces.resize(2 * nu * nv, 3);
  const auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * kPi * i / nu, v = 2 * kPi * j / nv;
      torus.vertices.row(id(i, j)) << (0.1 + 0.03 * std::cos(v)) * std::cos(u),
          (0.1 + 0.03 * std::cos(v)) * std::sin(u), 0.03 * std::sin(v);
      torus.faces.row(2 * id(i, j)) << id(i, j), id(i + 1, j), id(i + 1, j + 1);
      torus.faces.row(2 * id(i, j) + 1) << id(i, j), id(i + 1, j + 1), id(i, j + 1);
    }
  std::vector<int> index;
  const TriSurface ring = without_faces(
      torus,
      [&](int f) {
        const int i = (f / 2) / nv, j = (f / 2) % nv;
        return (i % (nu / 2)) < 4 && (j < 3 || j >= nv - 3);
      },
      index);
  const auto holes = gisim::geom::testing::boundary_loops(ring);
  ASSERT_EQ(holes.size(), 2u);
  const std::string m = refusal(ring, {holes}, "ring.obj");
  EXPECT_EQ(m.rfind("ring.obj: not a tube", 0), 0u) << m;
  EXPECT_NE(m.find("2 closed loop(s)"), std::string::npos) << m;
}

TEST(TubeCenterline, PlaneFractionsOfTheDefaultLayoutRiseFromTheCapToOne) {
  const GeometryParams params = read_geometry_params(kDefaults);
  const StomachLayout layout(params.stomach, params.source);
  const std::vector<double> f = plane_fractions(layout);
  ASSERT_EQ(f.size(), layout.planes().size());
  EXPECT_NEAR(f.front(), layout.cap_depth() / layout.total_length(), 1e-12);
  EXPECT_GT(f.front(), 0.0);
  for (std::size_t k = 1; k < f.size(); ++k) EXPECT_GT(f[k], f[k - 1]);
  EXPECT_DOUBLE_EQ(f.back(), 1.0);
}
