#include "libgeom/checks/surface_checks.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace gisim::geom {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

struct EdgeUse {
  int faces = 0;
  int low_to_high = 0;  // faces that traverse the edge from its lower to its higher vertex index
};

struct EdgeCounts {
  long boundary = 0, non_manifold = 0, inconsistent = 0;
};

EdgeCounts count_edges(const Triangles& faces) {
  std::unordered_map<std::uint64_t, EdgeUse> uses;
  uses.reserve(static_cast<std::size_t>(faces.rows()) * 2);
  for (long f = 0; f < faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const auto a = static_cast<std::uint32_t>(faces(f, c));
      const auto b = static_cast<std::uint32_t>(faces(f, (c + 1) % 3));
      EdgeUse& use = uses[(std::uint64_t{std::min(a, b)} << 32) | std::max(a, b)];
      ++use.faces;
      use.low_to_high += a < b;
    }
  EdgeCounts counts;
  for (const auto& [key, use] : uses) {
    counts.boundary += use.faces == 1;
    counts.non_manifold += use.faces > 2;
    counts.inconsistent += use.faces == 2 && use.low_to_high != 1;
  }
  return counts;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// A vertex is manifold when the faces around it form one fan: its link (the edges opposite it
// in its faces) is connected. CGAL cannot build a Surface_mesh through a vertex that is not.
long count_non_manifold_vertices(long vertex_count, const Triangles& faces) {
  std::vector<long> first(vertex_count + 1, 0);
  for (long f = 0; f < faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) ++first[faces(f, c) + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  std::vector<long> incident(first.back());
  std::vector<long> fill(first.begin(), first.end() - 1);
  for (long f = 0; f < faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) incident[fill[faces(f, c)]++] = f * 3 + c;

  long non_manifold = 0;
  std::vector<int> link, parent;
  for (long v = 0; v < vertex_count; ++v) {
    link.clear();
    for (long i = first[v]; i < first[v + 1]; ++i) {
      const long f = incident[i] / 3;
      const int c = static_cast<int>(incident[i] % 3);
      link.push_back(faces(f, (c + 1) % 3));
      link.push_back(faces(f, (c + 2) % 3));
    }
    std::sort(link.begin(), link.end());
    link.erase(std::unique(link.begin(), link.end()), link.end());
    parent.resize(link.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto local = [&](int u) { return static_cast<int>(std::lower_bound(link.begin(), link.end(), u) - link.begin()); };
    long components = static_cast<long>(link.size());
    for (long i = first[v]; i < first[v + 1]; ++i) {
      const long f = incident[i] / 3;
      const int c = static_cast<int>(incident[i] % 3);
      const int ra = find_root(parent, local(faces(f, (c + 1) % 3)));
      const int rb = find_root(parent, local(faces(f, (c + 2) % 3)));
      if (ra != rb) {
        parent[ra] = rb;
        --components;
      }
    }
    non_manifold += components > 1;
  }
  return non_manifold;
}

double soup_area(const TriSurface& s) {
  double area = 0.0;
  for (long f = 0; f < s.faces.rows(); ++f) {
    const Eigen::Vector3d a = s.vertices.row(s.faces(f, 0));
    const Eigen::Vector3d b = s.vertices.row(s.faces(f, 1));
    const Eigen::Vector3d c = s.vertices.row(s.faces(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

struct FaceKey {
  std::array<int, 3> sorted;
  bool operator==(const FaceKey& o) const { return sorted == o.sorted; }
};

struct FaceKeyHash {
  std::size_t operator()(const FaceKey& k) const {
    std::size_t seed = 0;
    for (int v : k.sorted) seed ^= std::hash<int>()(v) + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
    return seed;
  }
};

}  // namespace

SurfaceReport check_surface(const TriSurface& surface) {
  validate_surface(surface, "check_surface");
  SurfaceReport r;
  r.vertices = surface.vertices.rows();
  r.faces = surface.faces.rows();
  const EdgeCounts edges = count_edges(surface.faces);
  r.boundary_edges = edges.boundary;
  r.non_manifold_edges = edges.non_manifold;
  r.inconsistent_edges = edges.inconsistent;
  r.non_manifold_vertices = count_non_manifold_vertices(r.vertices, surface.faces);

  std::vector<Kernel::Point_3> points;
  points.reserve(r.vertices);
  for (long i = 0; i < r.vertices; ++i)
    points.emplace_back(surface.vertices(i, 0), surface.vertices(i, 1), surface.vertices(i, 2));
  std::vector<std::array<std::size_t, 3>> polygons(r.faces);
  for (long f = 0; f < r.faces; ++f)
    for (int c = 0; c < 3; ++c) polygons[f][c] = static_cast<std::size_t>(surface.faces(f, c));

  // Every PMP function below needs a Surface_mesh, which only an oriented manifold soup makes.
  const bool oriented_manifold = r.non_manifold_edges == 0 && r.inconsistent_edges == 0 &&
                                 r.non_manifold_vertices == 0 && PMP::is_polygon_soup_a_polygon_mesh(polygons);
  if (!oriented_manifold) {
    r.self_intersecting_pairs = -1;
    r.enclosed_volume = std::numeric_limits<double>::quiet_NaN();
    r.area = soup_area(surface);
    return r;
  }
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  r.area = PMP::area(mesh);
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(faces(mesh), mesh, std::back_inserter(pairs));
  r.self_intersecting_pairs = static_cast<long>(pairs.size());
  r.self_intersects = !pairs.empty();
  r.closed = CGAL::is_closed(mesh);
  if (!r.closed) {
    r.enclosed_volume = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  r.enclosed_volume = PMP::volume(mesh);
  r.outward = PMP::is_outward_oriented(mesh);
  // does_bound_a_volume is undefined on self-intersecting meshes.
  r.bounds_volume = !r.self_intersects && PMP::does_bound_a_volume(mesh);
  return r;
}

void require_closed_outward(const TriSurface& surface, const std::string& name) {
  validate_surface(surface, name);
  const SurfaceReport r = check_surface(surface);
  auto fail = [&](const std::string& what) { throw std::runtime_error(name + ": " + what); };
  if (r.non_manifold_edges > 0)
    fail("non-manifold (" + std::to_string(r.non_manifold_edges) + " edges shared by more than two faces)");
  if (r.non_manifold_vertices > 0)
    fail("non-manifold (" + std::to_string(r.non_manifold_vertices) + " vertices where separate fans of faces meet)");
  if (r.inconsistent_edges > 0)
    fail("inconsistently oriented (" + std::to_string(r.inconsistent_edges) +
         " edges traversed in the same direction by both faces)");
  if (r.boundary_edges > 0) fail("not closed (" + std::to_string(r.boundary_edges) + " boundary edges)");
  if (r.self_intersects) fail("self-intersects (" + std::to_string(r.self_intersecting_pairs) + " face pairs)");
  if (!r.outward) fail("inward oriented");
  if (!r.bounds_volume) fail("does not bound a volume");
}

TriSurface boundary_surface(const Points3& nodes, const Tets& tets, const std::vector<int>& tet_ids) {
  // Faces of a positively oriented tet (0,1,2,3) whose normals point away from the opposite node.
  static constexpr int kOutwardFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  const long n = nodes.rows();
  const long m = tets.rows();
  std::vector<char> seen(m, 0);
  std::vector<std::array<int, 3>> faces;
  std::vector<int> uses;
  std::unordered_map<FaceKey, int, FaceKeyHash> face_index;
  face_index.reserve(tet_ids.size() * 4);
  for (int e : tet_ids) {
    if (e < 0 || e >= m)
      throw std::runtime_error("boundary_surface: tet id " + std::to_string(e) + " out of range 0.." +
                               std::to_string(m - 1));
    if (seen[e]) throw std::runtime_error("boundary_surface: tet id " + std::to_string(e) + " repeated");
    seen[e] = 1;
    for (int k = 0; k < 4; ++k)
      if (tets(e, k) < 0 || tets(e, k) >= n)
        throw std::runtime_error("boundary_surface: tet " + std::to_string(e) + " has node index " +
                                 std::to_string(tets(e, k)) + ", allowed 0.." + std::to_string(n - 1));
    for (const auto& local : kOutwardFaces) {
      const std::array<int, 3> face{tets(e, local[0]), tets(e, local[1]), tets(e, local[2])};
      FaceKey key{face};
      std::sort(key.sorted.begin(), key.sorted.end());
      const auto [it, inserted] = face_index.emplace(key, static_cast<int>(faces.size()));
      if (inserted) {
        faces.push_back(face);
        uses.push_back(0);
      }
      ++uses[it->second];
    }
  }

  std::vector<int> new_index(n, -1);
  std::vector<int> used_nodes;
  long boundary_faces = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (uses[f] != 1) continue;
    ++boundary_faces;
    for (int v : faces[f])
      if (new_index[v] < 0) {
        new_index[v] = static_cast<int>(used_nodes.size());
        used_nodes.push_back(v);
      }
  }
  TriSurface surface;
  surface.vertices.resize(static_cast<long>(used_nodes.size()), 3);
  for (std::size_t i = 0; i < used_nodes.size(); ++i) surface.vertices.row(i) = nodes.row(used_nodes[i]);
  surface.faces.resize(boundary_faces, 3);
  long row = 0;
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (uses[f] == 1) {
      for (int c = 0; c < 3; ++c) surface.faces(row, c) = new_index[faces[f][c]];
      ++row;
    }
  return surface;
}

}  // namespace gisim::geom
