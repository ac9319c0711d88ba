#include "libfiber/geometry/surface_locator.hpp"

#include <Eigen/Geometry>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gisim::fiber {

namespace {
// Closest-point queries are well conditioned: plain doubles are exact enough and fastest.
using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
// Ray tests decide which side of an edge a ray passes: exact predicates.
using ExactKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using ExactTriangle = ExactKernel::Triangle_3;
using ExactPrimitive = CGAL::AABB_triangle_primitive<ExactKernel, std::vector<ExactTriangle>::const_iterator>;
using ExactTree = CGAL::AABB_tree<CGAL::AABB_traits<ExactKernel, ExactPrimitive>>;

Kernel::Point_3 to_cgal(const Eigen::Vector3d& p) { return {p(0), p(1), p(2)}; }
using Tris = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Splits the triangles into patches connected through manifold edges (edges of exactly two
// triangles) and flips triangles so that each patch is consistently oriented (neighbours run
// through their shared edge in opposite directions). Meshers do not promise a consistent
// orientation across the CAD faces of one named surface, and two named surfaces can meet along
// a non-manifold curve (the cavity and the CM/LM interface where the CM ends): vertex normals
// must neither mix orientations nor average across such a junction. Output: oriented triangles;
// `patch` (K) the patch of each triangle.
geom::Triangles orient_patches(const geom::Triangles& tris, std::vector<int>& patch) {
  const long k = tris.rows();
  // Each triangle edge as (low node, high node, corner = 3 * face + local edge), sorted so that
  // the corners of one mesh edge are adjacent; an edge with exactly two corners is manifold.
  struct Edge {
    int lo, hi, corner;
    bool operator<(const Edge& o) const { return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : corner < o.corner; }
  };
  std::vector<Edge> edges(static_cast<std::size_t>(3 * k));
  for (long f = 0; f < k; ++f)
    for (int e = 0; e < 3; ++e) {
      const int a = tris(f, e), b = tris(f, (e + 1) % 3);
      edges[static_cast<std::size_t>(3 * f + e)] = {std::min(a, b), std::max(a, b), static_cast<int>(3 * f + e)};
    }
  std::sort(edges.begin(), edges.end());
  // across[c]: the corner on the other side of corner c's edge, -1 on boundary/non-manifold edges.
  std::vector<int> across(static_cast<std::size_t>(3 * k), -1);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    if (j - i == 2) {
      across[static_cast<std::size_t>(edges[i].corner)] = edges[i + 1].corner;
      across[static_cast<std::size_t>(edges[i + 1].corner)] = edges[i].corner;
    }
    i = j;
  }
  // Two faces are consistent when they run through their shared edge in opposite directions.
  // In the input order, corner c runs from tris(f, e) to tris(f, e + 1); `flip` records which
  // faces to reverse, decided face by face from a seed of each patch.
  auto runs_low_to_high = [&](int c) { return tris(c / 3, c % 3) < tris(c / 3, (c % 3 + 1) % 3); };
  std::vector<char> flip(static_cast<std::size_t>(k), 0);
  patch.assign(static_cast<std::size_t>(k), -1);
  std::vector<int> stack;
  int patches = 0;
  for (long seed = 0; seed < k; ++seed) {
    if (patch[seed] >= 0) continue;
    patch[seed] = patches;
    stack.push_back(static_cast<int>(seed));
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int e = 0; e < 3; ++e) {
        const int c = 3 * f + e, d = across[static_cast<std::size_t>(c)];
        if (d < 0 || patch[d / 3] >= 0) continue;
        const int g = d / 3;
        // Same input direction through the edge means one of the two must be reversed.
        const bool same = runs_low_to_high(c) == runs_low_to_high(d);
        flip[g] = static_cast<char>(flip[f] ^ same);
        patch[g] = patches;
        stack.push_back(g);
      }
    }
    ++patches;
  }
  geom::Triangles out = tris;
  for (long f = 0; f < k; ++f)
    if (flip[f]) std::swap(out(f, 1), out(f, 2));
  return out;
}
}  // namespace

struct SurfaceLocator::Impl {
  const geom::Points3& nodes;
  std::vector<int> patch;  // K, patch of each triangle (declared before tris, which fills it)
  geom::Triangles tris;
  std::vector<Triangle> triangles;
  geom::Points3 face_normals;
  Tris corner_slot;                             // K x 3, index into vertex_normals
  std::vector<Eigen::Vector3d> vertex_normals;  // one per (patch, vertex) pair
  Tree tree;

  Impl(const geom::Points3& n, const geom::Triangles& t) : nodes(n), tris(orient_patches(t, patch)) {
    const long k = tris.rows();
    face_normals.resize(k, 3);
    // One normal slot per (patch, vertex): a vertex on a junction of patches has one per patch.
    std::vector<std::pair<std::pair<int, int>, int>> corners(static_cast<std::size_t>(3 * k));
    for (long f = 0; f < k; ++f)
      for (int v = 0; v < 3; ++v)
        corners[static_cast<std::size_t>(3 * f + v)] = {{patch[f], tris(f, v)}, static_cast<int>(3 * f + v)};
    std::sort(corners.begin(), corners.end());
    corner_slot.resize(k, 3);
    int slots = 0;
    for (std::size_t i = 0; i < corners.size(); ++i) {
      if (i > 0 && corners[i].first != corners[i - 1].first) ++slots;
      corner_slot(corners[i].second / 3, corners[i].second % 3) = slots;
    }
    vertex_normals.assign(static_cast<std::size_t>(slots + 1), Eigen::Vector3d::Zero());
    triangles.reserve(static_cast<std::size_t>(k));
    for (long f = 0; f < k; ++f) {
      const Eigen::Vector3d a = nodes.row(tris(f, 0)), b = nodes.row(tris(f, 1)), c = nodes.row(tris(f, 2));
      face_normals.row(f) = (b - a).cross(c - a).normalized().transpose();
      // Angle weights (Thuermer and Wuethrich 1998): each face adds its unit normal times its
      // corner angle, which does not depend on how the neighbourhood is split into triangles.
      // (Max's 1/|e|^2 weights are exact on spheres but let one sliver triangle with a tiny
      // edge dictate the normal; area weights tilt it toward the larger triangles.)
      const Eigen::Vector3d unit = face_normals.row(f).transpose();
      const Eigen::Vector3d corner[3] = {a, b, c};
      for (int v = 0; v < 3; ++v) {
        const Eigen::Vector3d e1 = corner[(v + 1) % 3] - corner[v], e2 = corner[(v + 2) % 3] - corner[v];
        const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
        if (std::isfinite(angle)) vertex_normals[corner_slot(f, v)] += angle * unit;
      }
      triangles.emplace_back(to_cgal(a), to_cgal(b), to_cgal(c));
    }
    for (auto& v : vertex_normals)
      if (v.squaredNorm() > 0) v.normalize();
    tree.insert(triangles.begin(), triangles.end());
    tree.build();
    tree.accelerate_distance_queries();
  }

  SurfaceHit hit_of(const Eigen::Vector3d& p, const Tree::Point_and_primitive_id& found) const {
    SurfaceHit hit;
    hit.face = static_cast<int>(found.second - triangles.cbegin());
    hit.point = {found.first.x(), found.first.y(), found.first.z()};
    hit.distance = (p - hit.point).norm();
    hit.face_normal = face_normals.row(hit.face).transpose();
    // Barycentric coordinates of the closest point (it lies in the triangle).
    const Eigen::Vector3d a = nodes.row(tris(hit.face, 0));
    const Eigen::Vector3d b = nodes.row(tris(hit.face, 1));
    const Eigen::Vector3d c = nodes.row(tris(hit.face, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double inv = 1.0 / n.squaredNorm();
    const double wa = (c - b).cross(hit.point - b).dot(n) * inv;
    const double wb = (a - c).cross(hit.point - c).dot(n) * inv;
    const double wc = 1.0 - wa - wb;
    const Eigen::Vector3d smooth = wa * vertex_normals[corner_slot(hit.face, 0)] +
                                   wb * vertex_normals[corner_slot(hit.face, 1)] +
                                   wc * vertex_normals[corner_slot(hit.face, 2)];
    // Within a consistently oriented patch the interpolated normal vanishes only on a fold;
    // the face normal is the honest answer there.
    hit.smooth_normal = smooth.squaredNorm() > 1e-12 ? smooth.normalized() : hit.face_normal;
    return hit;
  }
};

SurfaceLocator::SurfaceLocator(const geom::Points3& nodes, const geom::Triangles& triangles) {
  if (triangles.rows() == 0) throw std::runtime_error("SurfaceLocator: no triangles");
  impl_ = std::make_unique<Impl>(nodes, triangles);
}
SurfaceLocator::~SurfaceLocator() = default;

SurfaceHit SurfaceLocator::closest(const Eigen::Vector3d& p) const {
  return impl_->hit_of(p, impl_->tree.closest_point_and_primitive(to_cgal(p)));
}

SurfaceHit SurfaceLocator::closest(const Eigen::Vector3d& p, const SurfaceHit& hint) const {
  const Tree::Point_and_primitive_id start(to_cgal(hint.point), impl_->triangles.cbegin() + hint.face);
  return impl_->hit_of(p, impl_->tree.closest_point_and_primitive(to_cgal(p), start));
}

struct SurfaceRayCaster::Impl {
  std::vector<ExactTriangle> triangles;
  ExactTree tree;
};

SurfaceRayCaster::SurfaceRayCaster(const geom::Points3& nodes, const geom::Triangles& triangles)
    : impl_(std::make_unique<Impl>()) {
  auto point = [&](int v) { return ExactKernel::Point_3(nodes(v, 0), nodes(v, 1), nodes(v, 2)); };
  for (long f = 0; f < triangles.rows(); ++f)
    impl_->triangles.emplace_back(point(triangles(f, 0)), point(triangles(f, 1)), point(triangles(f, 2)));
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
}
SurfaceRayCaster::~SurfaceRayCaster() = default;

bool SurfaceRayCaster::first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                 Eigen::Vector3d& hit) const {
  const ExactKernel::Ray_3 ray(ExactKernel::Point_3(origin(0), origin(1), origin(2)),
                               ExactKernel::Vector_3(direction(0), direction(1), direction(2)));
  const auto result = impl_->tree.first_intersection(ray);
  if (!result) return false;
  if (const ExactKernel::Point_3* p = boost::get<ExactKernel::Point_3>(&result->first)) {
    hit = {p->x(), p->y(), p->z()};
    return true;
  }
  if (const ExactKernel::Segment_3* s = boost::get<ExactKernel::Segment_3>(&result->first)) {
    hit = {s->source().x(), s->source().y(), s->source().z()};
    return true;
  }
  return false;
}

geom::Triangles surface_triangles(const geom::TetMesh& mesh, const std::vector<std::string>& names,
                                  const std::string& mesh_path, const std::string& needed_by) {
  std::vector<int> ids;
  for (const auto& name : names) {
    const int id = mesh.surface_index(name);
    if (id < 0) {
      std::string have;
      for (const auto& s : mesh.surface_names) have += (have.empty() ? "" : ", ") + s;
      throw std::runtime_error(mesh_path + ": surface '" + name + "' (needed by " + needed_by +
                               ") is not in the mesh; its surfaces are: " + (have.empty() ? "(none)" : have));
    }
    ids.push_back(id);
  }
  long count = 0;
  for (long t = 0; t < mesh.tris.rows(); ++t)
    if (std::find(ids.begin(), ids.end(), mesh.tri_surface(t)) != ids.end()) ++count;
  geom::Triangles out(count, 3);
  long row = 0;
  for (long t = 0; t < mesh.tris.rows(); ++t)
    if (std::find(ids.begin(), ids.end(), mesh.tri_surface(t)) != ids.end()) out.row(row++) = mesh.tris.row(t);
  if (count == 0) throw std::runtime_error(mesh_path + ": surfaces needed by " + needed_by + " have no triangles");
  return out;
}

}  // namespace gisim::fiber
