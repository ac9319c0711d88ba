#include "libgeom/import/surface_repair.hpp"

#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <Eigen/Geometry>
#include <Eigen/SparseLU>

#include <algorithm>
#include <limits>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace gisim::geom {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Polygon = std::array<std::size_t, 3>;
using Loops = std::vector<std::vector<int>>;
// Hole fairing's linear solver, named because libgeom does not define CGAL_EIGEN3_ENABLED,
// which would make it CGAL's default.
using FairingSolver = CGAL::Eigen_solver_traits<
    Eigen::SparseLU<CGAL::Eigen_sparse_matrix<double>::EigenType, Eigen::COLAMDOrdering<int>>>;

// Vertices closer than this fraction of the bounding box diagonal are one vertex: far below
// any segmentation's voxel, far above the rounding of coordinates to float in STL files.
constexpr double kWeldFraction = 1e-9;
// Clipping moves vertices this close to the plane (as a fraction of the mean edge length) onto
// it, so that no cut point lands closer than that to an existing vertex, where it would leave a
// needle triangle. Cut edges that are short but longer than this are the remesher's to merge.
constexpr double kSnapFraction = 1e-3;
// A capped surface enclosing less than this fraction of its bounding box diagonal cubed has no
// inside to point out of.
constexpr double kMinVolumeFraction = 1e-9;

Eigen::Vector3d row(const Points3& v, long i) { return v.row(i).transpose(); }

std::string number(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

std::string location(const Eigen::Vector3d& p) {
  return "(" + number(p.x()) + ", " + number(p.y()) + ", " + number(p.z()) + ") m";
}

std::uint64_t edge_key(int a, int b) {
  return (std::uint64_t{static_cast<std::uint32_t>(a)} << 32) | static_cast<std::uint32_t>(b);
}

std::uint64_t undirected_key(int a, int b) { return edge_key(std::min(a, b), std::max(a, b)); }

double diagonal(const Points3& v) { return (v.colwise().maxCoeff() - v.colwise().minCoeff()).norm(); }

double face_area(const Points3& v, int a, int b, int c) {
  return 0.5 * (row(v, b) - row(v, a)).cross(row(v, c) - row(v, a)).norm();
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Boundary loops of an oriented surface, each along its border halfedges (every boundary face
// edge a->b contributes b->a), so that a fan (loop[i], loop[i+1], centroid) closing the loop
// has the orientation of the faces next to it. Returns false, with the vertex in `touching`,
// where a vertex starts two border halfedges: loops that touch are not one closed loop each.
bool boundary_loops(const Triangles& faces, long vertex_count, Loops& loops, int& touching) {
  std::unordered_set<std::uint64_t> directed;
  directed.reserve(static_cast<std::size_t>(faces.rows()) * 3);
  for (long f = 0; f < faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) directed.insert(edge_key(faces(f, c), faces(f, (c + 1) % 3)));
  std::vector<int> next(vertex_count, -1);
  for (long f = 0; f < faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = faces(f, c), b = faces(f, (c + 1) % 3);
      if (directed.count(edge_key(b, a))) continue;
      if (next[b] >= 0) {
        touching = b;
        return false;
      }
      next[b] = a;
    }
  loops.clear();
  std::vector<char> visited(vertex_count, 0);
  for (int start = 0; start < vertex_count; ++start) {
    if (next[start] < 0 || visited[start]) continue;
    std::vector<int> loop;
    for (int v = start; !visited[v]; v = next[v]) {
      visited[v] = 1;
      loop.push_back(v);
    }
    loops.push_back(std::move(loop));
  }
  return true;
}

Eigen::Vector3d loop_centroid(const Points3& v, const std::vector<int>& loop) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : loop) c += row(v, i);
  return c / static_cast<double>(loop.size());
}

// The signed volume enclosed by the surface with each loop closed by a fan about its centroid
// (the divergence theorem; about the bounding box centre, which keeps the products small).
double capped_volume(const TriSurface& s, const Loops& loops) {
  const Eigen::Vector3d o = 0.5 * (s.vertices.colwise().maxCoeff() + s.vertices.colwise().minCoeff()).transpose();
  auto p = [&](int i) { return Eigen::Vector3d(row(s.vertices, i) - o); };
  double six_v = 0.0;
  for (long f = 0; f < s.faces.rows(); ++f) six_v += p(s.faces(f, 0)).dot(p(s.faces(f, 1)).cross(p(s.faces(f, 2))));
  for (const auto& loop : loops) {
    const Eigen::Vector3d c = loop_centroid(s.vertices, loop) - o;
    for (std::size_t i = 0; i < loop.size(); ++i) six_v += p(loop[i]).dot(p(loop[(i + 1) % loop.size()]).cross(c));
  }
  return six_v / 6.0;
}

// For each vertex, an earlier vertex within `tolerance` of it that is its own representative,
// else itself; found through a grid of that cell size. Keeping the earliest vertex of each
// cluster keeps a clean surface's indices unchanged.
std::vector<int> weld(const Points3& v, double tolerance) {
  struct CellHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
      return std::hash<std::int64_t>()(c[0] * 73856093 ^ c[1] * 19349663 ^ c[2] * 83492791);
    }
  };
  const Eigen::RowVector3d low = v.colwise().minCoeff();
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, CellHash> grid;
  std::vector<int> representative(v.rows());
  for (int i = 0; i < v.rows(); ++i) {
    std::array<std::int64_t, 3> cell;
    for (int k = 0; k < 3; ++k) cell[k] = static_cast<std::int64_t>(std::floor((v(i, k) - low(k)) / tolerance));
    representative[i] = i;
    for (int dx = -1; dx <= 1 && representative[i] == i; ++dx)
      for (int dy = -1; dy <= 1 && representative[i] == i; ++dy)
        for (int dz = -1; dz <= 1 && representative[i] == i; ++dz) {
          const auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == grid.end()) continue;
          for (int j : it->second)
            if ((v.row(i) - v.row(j)).norm() <= tolerance) {
              representative[i] = j;
              break;
            }
        }
    if (representative[i] == i) grid[cell].push_back(i);
  }
  return representative;
}

// The surface on the vertices that `faces` use, renumbered in their original order.
TriSurface compacted(const Points3& vertices, const std::vector<std::array<int, 3>>& faces) {
  std::vector<int> index(vertices.rows(), -1);
  for (const auto& f : faces)
    for (int v : f) index[v] = 0;
  int count = 0;
  for (int& i : index)
    if (i == 0) i = count++;
  TriSurface s;
  s.vertices.resize(count, 3);
  for (long i = 0; i < vertices.rows(); ++i)
    if (index[i] >= 0) s.vertices.row(index[i]) = vertices.row(i);
  s.faces.resize(static_cast<long>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    s.faces.row(static_cast<long>(f)) << index[faces[f][0]], index[faces[f][1]], index[faces[f][2]];
  return s;
}

std::vector<Point> cgal_points(const Points3& v) {
  std::vector<Point> points;
  points.reserve(v.rows());
  for (long i = 0; i < v.rows(); ++i) points.emplace_back(v(i, 0), v(i, 1), v(i, 2));
  return points;
}

std::vector<Polygon> cgal_polygons(const Triangles& faces) {
  std::vector<Polygon> polygons(faces.rows());
  for (long f = 0; f < faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) polygons[f][c] = static_cast<std::size_t>(faces(f, c));
  return polygons;
}

// The mesh's vertices and faces, renumbered densely (the remesher leaves removed elements).
TriSurface to_surface(const Mesh& mesh) {
  std::vector<int> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
  TriSurface s;
  s.vertices.resize(static_cast<long>(mesh.number_of_vertices()), 3);
  int count = 0;
  for (Mesh::Vertex_index v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    s.vertices.row(count) << p.x(), p.y(), p.z();
    index[v.idx()] = count++;
  }
  s.faces.resize(static_cast<long>(mesh.number_of_faces()), 3);
  long f = 0;
  for (Mesh::Face_index face : mesh.faces()) {
    int c = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(face), mesh)) s.faces(f, c++) = index[v.idx()];
    ++f;
  }
  return s;
}

// Ends are indices that the CGAL mesh built from the surface would take on trust.
void validate_ends(const CavitySurface& cavity, const std::string& name) {
  for (std::size_t e = 0; e < cavity.ends.size(); ++e) {
    if (cavity.ends[e].size() < 3)
      throw std::runtime_error(name + ": end " + std::to_string(e) + " has " + std::to_string(cavity.ends[e].size()) +
                               " vertices (allowed: a loop of 3 or more)");
    for (int v : cavity.ends[e])
      if (v < 0 || v >= cavity.surface.vertices.rows())
        throw std::runtime_error(name + ": end " + std::to_string(e) + " has vertex index " + std::to_string(v) +
                                 ", allowed 0.." + std::to_string(cavity.surface.vertices.rows() - 1));
  }
}

// Counts what orient_polygon_soup meets. The orienter copies its visitor, so the counts live
// outside it.
struct OrientationFindings {
  std::set<std::pair<std::size_t, std::size_t>> non_manifold_edges;
  std::vector<std::size_t> split_vertices;
  std::vector<char> reversed;
};

struct OrientationVisitor : PMP::Default_orientation_visitor {
  OrientationFindings* found;
  void non_manifold_edge(std::size_t a, std::size_t b, std::size_t) {
    found->non_manifold_edges.insert(std::minmax(a, b));
  }
  void non_manifold_vertex(std::size_t v, std::size_t) { found->split_vertices.push_back(v); }
  void polygon_orientation_reversed(std::size_t p) { found->reversed[p] ^= 1; }
};

}  // namespace

CavitySurface repair_cavity_surface(const TriSurface& raw, const std::string& source,
                                    const SurfaceRepairOptions& options) {
  validate_surface(raw, source);
  auto fail = [&](const std::string& problem, const std::string& allowed) {
    throw std::runtime_error(source + ": " + problem + " (allowed: " + allowed + ")");
  };
  if (!(options.max_hole_diameter >= 0.0) || !std::isfinite(options.max_hole_diameter))
    fail("max_hole_diameter " + number(options.max_hole_diameter) + " m", "a finite length >= 0");
  if (!(options.degenerate_area_fraction >= 0.0) || !std::isfinite(options.degenerate_area_fraction))
    fail("degenerate_area_fraction " + number(options.degenerate_area_fraction), "a finite fraction >= 0");

  CavitySurface out;
  SurfaceRepairLog& log = out.log;
  log.input_vertices = raw.vertices.rows();
  log.input_faces = raw.faces.rows();
  const double diag = diagonal(raw.vertices);
  if (!(diag > 0.0)) fail("all vertices coincide", "a surface with extent");

  const std::vector<int> representative = weld(raw.vertices, kWeldFraction * diag);
  for (int i = 0; i < static_cast<int>(representative.size()); ++i) log.merged_vertices += representative[i] != i;

  std::vector<double> area(raw.faces.rows());
  for (long f = 0; f < raw.faces.rows(); ++f)
    area[f] = face_area(raw.vertices, representative[raw.faces(f, 0)], representative[raw.faces(f, 1)],
                        representative[raw.faces(f, 2)]);
  const double min_area = options.degenerate_area_fraction * std::accumulate(area.begin(), area.end(), 0.0) /
                          static_cast<double>(area.size());
  std::vector<std::array<int, 3>> faces;
  std::vector<double> kept_area;
  std::set<std::array<int, 3>> seen;
  for (long f = 0; f < raw.faces.rows(); ++f) {
    std::array<int, 3> face{representative[raw.faces(f, 0)], representative[raw.faces(f, 1)],
                            representative[raw.faces(f, 2)]};
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2] || area[f] <= min_area) {
      ++log.removed_degenerate_faces;
      continue;
    }
    std::array<int, 3> sorted = face;
    std::sort(sorted.begin(), sorted.end());
    if (!seen.insert(sorted).second) {
      ++log.removed_duplicate_faces;
      continue;
    }
    faces.push_back(face);
    kept_area.push_back(area[f]);
  }
  if (faces.empty())
    fail("no faces left after removing " + std::to_string(log.removed_degenerate_faces) + " degenerate faces",
         "a surface with faces of positive area");

  // Components through shared edges; the cavity is the largest by area, the rest are
  // segmentation debris.
  std::vector<int> parent(faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::unordered_map<std::uint64_t, int> edge_face;
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int c = 0; c < 3; ++c) {
      const auto [it, inserted] = edge_face.emplace(undirected_key(faces[f][c], faces[f][(c + 1) % 3]), f);
      if (!inserted) parent[find_root(parent, f)] = find_root(parent, it->second);
    }
  std::unordered_map<int, double> component_area;
  for (int f = 0; f < static_cast<int>(faces.size()); ++f) component_area[find_root(parent, f)] += kept_area[f];
  const int largest = std::max_element(component_area.begin(), component_area.end(), [](const auto& a, const auto& b) {
                        return a.second < b.second;
                      })->first;
  log.removed_components = static_cast<long>(component_area.size()) - 1;
  std::vector<std::array<int, 3>> cavity_faces;
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    if (find_root(parent, f) == largest) cavity_faces.push_back(faces[f]);
  const TriSurface soup = compacted(raw.vertices, cavity_faces);

  std::vector<Point> points = cgal_points(soup.vertices);
  std::vector<Polygon> polygons = cgal_polygons(soup.faces);
  OrientationFindings found;
  found.reversed.assign(polygons.size(), 0);
  OrientationVisitor visitor;
  visitor.found = &found;
  const bool oriented = PMP::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(visitor));
  if (!found.non_manifold_edges.empty()) {
    const auto [a, b] = *found.non_manifold_edges.begin();
    fail("non-manifold: " + std::to_string(found.non_manifold_edges.size()) +
             " edges shared by more than two faces, the first at " +
             location(0.5 * (row(soup.vertices, a) + row(soup.vertices, b))),
         "every edge shared by at most two faces");
  }
  if (!oriented || !PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    std::string problem =
        "cannot be oriented as one 2-manifold (faces that meet only at a vertex, or a Moebius-like band)";
    if (!found.split_vertices.empty())
      problem += ": " + std::to_string(found.split_vertices.size()) +
                 " vertices where the faces around do not form one consistently oriented fan, the first at " +
                 location(row(soup.vertices, found.split_vertices[0]));
    fail(problem, "an orientable 2-manifold");
  }
  const long reversed = std::count(found.reversed.begin(), found.reversed.end(), 1);

  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);

  // Every opening of the mesh, as one border halfedge, with its diameter.
  std::vector<std::pair<Mesh::Halfedge_index, double>> openings;
  {
    std::unordered_set<Mesh::Halfedge_index> visited;
    for (Mesh::Halfedge_index h : mesh.halfedges()) {
      if (!mesh.is_border(h) || visited.count(h)) continue;
      std::vector<Point> loop;
      for (Mesh::Halfedge_index b : CGAL::halfedges_around_face(h, mesh)) {
        visited.insert(b);
        loop.push_back(mesh.point(mesh.target(b)));
      }
      double d2 = 0.0;
      for (std::size_t i = 0; i < loop.size(); ++i)
        for (std::size_t j = i + 1; j < loop.size(); ++j) d2 = std::max(d2, CGAL::squared_distance(loop[i], loop[j]));
      openings.emplace_back(h, std::sqrt(d2));
    }
  }
  std::vector<double> wide;
  for (const auto& [h, diameter] : openings)
    if (diameter >= options.max_hole_diameter) wide.push_back(diameter);
  if (wide.size() > 2) {
    std::string diameters;
    for (double d : wide) diameters += (diameters.empty() ? "" : ", ") + number(d);
    fail(std::to_string(wide.size()) + " openings wider than max_hole_diameter " + number(options.max_hole_diameter) +
             " m (diameters " + diameters + " m)",
         "at most 2, the tube's ends; narrower holes are filled");
  }
  for (const auto& [h, diameter] : openings) {
    if (diameter >= options.max_hole_diameter) continue;
    std::vector<Mesh::Face_index> patch;
    std::vector<Mesh::Vertex_index> added;
    // Where fairing fails the hole stays filled by the refined (unfaired) triangulation.
    PMP::triangulate_refine_and_fair_hole(mesh, h, std::back_inserter(patch), std::back_inserter(added),
                                          CGAL::parameters::sparse_linear_solver(FairingSolver()));
    if (patch.empty()) {
      const Point& p = mesh.point(mesh.target(h));
      fail("a hole of diameter " + number(diameter) + " m near " + location({p.x(), p.y(), p.z()}) +
               " could not be triangulated",
           "holes that CGAL's hole filling can close");
    }
    ++log.filled_holes;
    log.filled_hole_faces += static_cast<long>(patch.size());
  }

  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(mesh.faces(), mesh, std::back_inserter(pairs));
  if (!pairs.empty()) {
    auto centroid = [&](Mesh::Face_index f) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
        c += Eigen::Vector3d(mesh.point(v).x(), mesh.point(v).y(), mesh.point(v).z()) / 3.0;
      return c;
    };
    fail("self-intersects: " + std::to_string(pairs.size()) + " intersecting face pairs, the first near " +
             location(0.5 * (centroid(pairs[0].first) + centroid(pairs[0].second))),
         "a surface that does not intersect itself");
  }

  out.surface = to_surface(mesh);
  int touching = -1;
  boundary_loops(out.surface.faces, out.surface.vertices.rows(), out.ends, touching);
  const double volume = capped_volume(out.surface, out.ends);
  if (std::abs(volume) < kMinVolumeFraction * diag * diag * diag)
    fail("encloses no volume with its ends closed (" + number(volume) + " m^3)", "a tube or closed surface");
  log.flipped_faces = reversed;
  if (volume < 0.0) {
    out.surface.faces.col(1).swap(out.surface.faces.col(2));
    boundary_loops(out.surface.faces, out.surface.vertices.rows(), out.ends, touching);
    log.flipped_faces = static_cast<long>(polygons.size()) - reversed;
  }
  log.ends = static_cast<long>(out.ends.size());
  return out;
}

CavitySurface clip_cavity_end(const CavitySurface& cavity, const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
                              const std::string& source) {
  const TriSurface& in = cavity.surface;
  validate_surface(in, source);
  validate_ends(cavity, source);
  auto fail = [&](const std::string& problem) {
    throw std::runtime_error(source + ": clipping plane through " + location(origin) + ": " + problem +
                             " (allowed: a plane that cuts the surface in one closed loop)");
  };
  if (!origin.allFinite() || !normal.allFinite() || !(normal.norm() > 0.0)) fail("origin or normal not finite or zero");
  const Eigen::Vector3d n = normal.normalized();

  double edge_sum = 0.0;
  for (long f = 0; f < in.faces.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      edge_sum += (row(in.vertices, in.faces(f, c)) - row(in.vertices, in.faces(f, (c + 1) % 3))).norm();
  const double snap = kSnapFraction * edge_sum / (3.0 * static_cast<double>(in.faces.rows()));

  // Signed distances, with every vertex within `snap` moved onto the plane (distance exactly 0).
  Points3 vertices = in.vertices;
  std::vector<double> d(vertices.rows());
  for (long i = 0; i < vertices.rows(); ++i) {
    d[i] = (row(vertices, i) - origin).dot(n);
    if (std::abs(d[i]) <= snap) {
      vertices.row(i) -= d[i] * n.transpose();
      d[i] = 0.0;
    }
  }
  // A plane normal to a bent tube near one end may cross the tube again far from it (a J-shaped
  // stomach's body): only the crossing nearest `origin` is cut, and only what lies beyond it,
  // reached from it without crossing the plane, is removed.
  const long face_count = in.faces.rows();
  std::vector<char> has_negative(face_count, 0), has_positive(face_count, 0);
  for (long f = 0; f < face_count; ++f)
    for (int c = 0; c < 3; ++c) {
      has_negative[f] |= d[in.faces(f, c)] < 0.0;
      has_positive[f] |= d[in.faces(f, c)] > 0.0;
    }
  std::unordered_map<std::uint64_t, std::vector<long>> edge_faces;
  for (long f = 0; f < face_count; ++f)
    for (int c = 0; c < 3; ++c) edge_faces[undirected_key(in.faces(f, c), in.faces(f, (c + 1) % 3))].push_back(f);
  auto neighbours = [&](long f, auto&& visit) {
    for (int c = 0; c < 3; ++c)
      for (long g : edge_faces[undirected_key(in.faces(f, c), in.faces(f, (c + 1) % 3))])
        if (g != f) visit(g);
  };
  // The parts beyond the plane: faces with a vertex above it, joined across shared edges; one
  // per crossing of the tube, since below-plane faces separate them. The part whose rim (its
  // vertices on the plane and its crossed edges' cut points) centres nearest the origin is the
  // one cut off.
  std::vector<int> part(face_count, -1);
  int parts = 0, nearest_part = -1;
  double nearest = std::numeric_limits<double>::max();
  for (long f0 = 0; f0 < face_count; ++f0) {
    if (!has_positive[f0] || part[f0] >= 0) continue;
    Eigen::Vector3d rim = Eigen::Vector3d::Zero();
    long rim_points = 0;
    std::vector<long> stack{f0};
    part[f0] = parts;
    while (!stack.empty()) {
      const long f = stack.back();
      stack.pop_back();
      for (int c = 0; c < 3; ++c) {
        const int a = in.faces(f, c), b = in.faces(f, (c + 1) % 3);
        if (d[a] == 0.0) rim += row(vertices, a), ++rim_points;
        if (d[a] * d[b] < 0.0)
          rim += row(vertices, a) + d[a] / (d[a] - d[b]) * (row(vertices, b) - row(vertices, a)), ++rim_points;
      }
      neighbours(f, [&](long g) {
        if (has_positive[g] && part[g] < 0) part[g] = parts, stack.push_back(g);
      });
    }
    const double distance = rim_points > 0 ? (rim / static_cast<double>(rim_points) - origin).norm()
                                           : std::numeric_limits<double>::max() / 2;
    if (distance < nearest) nearest = distance, nearest_part = parts;
    ++parts;
  }
  std::vector<char> removed(face_count, 0);
  auto cut_here = [&](long f) { return nearest_part >= 0 && part[f] == nearest_part && has_negative[f]; };
  for (long f = 0; f < face_count; ++f) removed[f] = nearest_part >= 0 && part[f] == nearest_part && !has_negative[f];

  // An end the cut crosses would merge with it into one loop that is not flat; an end beyond the
  // cut goes with the removed part, one that lies in the plane (a second clip by the same plane)
  // is the cut, and any other is kept.
  std::vector<char> end_kept(cavity.ends.size());
  {
    std::vector<char> touches_cut(vertices.rows(), 0), touches_kept(vertices.rows(), 0);
    for (long f = 0; f < face_count; ++f)
      for (int c = 0; c < 3; ++c) {
        if (removed[f] || cut_here(f)) touches_cut[in.faces(f, c)] = 1;
        if (!removed[f]) touches_kept[in.faces(f, c)] = 1;
      }
    for (std::size_t e = 0; e < cavity.ends.size(); ++e) {
      const auto& end = cavity.ends[e];
      const bool in_plane = std::all_of(end.begin(), end.end(), [&](int v) { return d[v] == 0.0; });
      const bool beyond = std::all_of(end.begin(), end.end(), [&](int v) { return !touches_kept[v]; });
      end_kept[e] = std::none_of(end.begin(), end.end(), [&](int v) { return touches_cut[v]; });
      if (!end_kept[e] && !beyond && !in_plane) fail("it crosses end " + std::to_string(e) + " of the surface");
    }
  }
  const long input_count = vertices.rows();
  std::vector<Eigen::Vector3d> cut_points;
  std::unordered_map<std::uint64_t, int> cut_index;
  auto cut = [&](int a, int b) {
    const auto [it, inserted] =
        cut_index.emplace(undirected_key(a, b), static_cast<int>(input_count + cut_points.size()));
    if (inserted) {
      // Interpolated from the lower index so both faces of the edge get the same point.
      const int lo = std::min(a, b), hi = std::max(a, b);
      Eigen::Vector3d p = row(vertices, lo) + d[lo] / (d[lo] - d[hi]) * (row(vertices, hi) - row(vertices, lo));
      cut_points.push_back(p - (p - origin).dot(n) * n);
    }
    return it->second;
  };

  // Each face clipped to the kept half-space (a triangle or a quadrilateral), triangulated.
  std::vector<std::array<int, 3>> faces;
  auto position = [&](int i) {
    return i < input_count ? row(vertices, i) : cut_points[static_cast<std::size_t>(i - input_count)];
  };
  for (long f = 0; f < in.faces.rows(); ++f) {
    if (removed[f]) continue;
    if (!cut_here(f)) {
      if (has_negative[f] || has_positive[f]) faces.push_back({in.faces(f, 0), in.faces(f, 1), in.faces(f, 2)});
      continue;
    }
    std::vector<int> kept;
    bool below = false;
    for (int c = 0; c < 3; ++c) {
      const int a = in.faces(f, c), b = in.faces(f, (c + 1) % 3);
      if (d[a] <= 0.0) kept.push_back(a);
      below = below || d[a] < 0.0;
      if ((d[a] < 0.0 && d[b] > 0.0) || (d[a] > 0.0 && d[b] < 0.0)) kept.push_back(cut(a, b));
    }
    if (!below || kept.size() < 3) continue;  // removed, or only touching the plane
    if (kept.size() == 3) {
      faces.push_back({kept[0], kept[1], kept[2]});
    } else if ((position(kept[0]) - position(kept[2])).norm() <= (position(kept[1]) - position(kept[3])).norm()) {
      faces.push_back({kept[0], kept[1], kept[2]});
      faces.push_back({kept[0], kept[2], kept[3]});
    } else {
      faces.push_back({kept[0], kept[1], kept[3]});
      faces.push_back({kept[1], kept[2], kept[3]});
    }
  }
  if (faces.empty()) fail("it removes the whole surface (every vertex is on the side the normal points to)");

  Points3 all(input_count + static_cast<long>(cut_points.size()), 3);
  all.topRows(input_count) = vertices;
  for (std::size_t i = 0; i < cut_points.size(); ++i)
    all.row(input_count + static_cast<long>(i)) = cut_points[i].transpose();
  // The cut's own vertices: its new points and the snapped vertices of the faces it crosses.
  std::vector<char> on_plane(all.rows(), 1);
  for (long i = 0; i < input_count; ++i) on_plane[i] = 0;
  for (long f = 0; f < face_count; ++f)
    if (cut_here(f) || removed[f])
      for (int c = 0; c < 3; ++c) on_plane[in.faces(f, c)] |= d[in.faces(f, c)] == 0.0;

  // The old index of each kept vertex, to carry the surviving ends over.
  std::vector<int> new_index(all.rows(), -1);
  for (const auto& face : faces)
    for (int v : face) new_index[v] = 0;
  std::vector<char> kept_on_plane;
  int count = 0;
  for (long i = 0; i < all.rows(); ++i)
    if (new_index[i] == 0) {
      new_index[i] = count++;
      kept_on_plane.push_back(on_plane[i]);
    }
  CavitySurface out;
  out.log = cavity.log;
  out.surface = compacted(all, faces);

  Loops loops;
  int touching = -1;
  if (!boundary_loops(out.surface.faces, out.surface.vertices.rows(), loops, touching))
    fail("the cut touches itself or an end at " + location(row(out.surface.vertices, touching)));
  std::vector<int> cut_loops;
  for (int l = 0; l < static_cast<int>(loops.size()); ++l)
    if (std::all_of(loops[l].begin(), loops[l].end(), [&](int v) { return kept_on_plane[v]; })) cut_loops.push_back(l);
  if (cut_loops.empty()) fail("it does not cut the surface");
  if (cut_loops.size() > 1) fail("it cuts the surface in " + std::to_string(cut_loops.size()) + " loops");

  // Ends below the plane are kept as they were; ends above it go with the removed part; the
  // cut takes the place of the first end that did not survive.
  Loops ends;
  bool cut_placed = false;
  for (std::size_t e = 0; e < cavity.ends.size(); ++e) {
    if (end_kept[e]) {
      ends.emplace_back();
      for (int v : cavity.ends[e]) ends.back().push_back(new_index[v]);
    } else if (!cut_placed) {
      ends.push_back(loops[cut_loops[0]]);
      cut_placed = true;
    }
  }
  if (!cut_placed) ends.push_back(loops[cut_loops[0]]);
  if (ends.size() > 2)
    fail("it leaves " + std::to_string(ends.size()) + " openings, a hole in the side instead of a new end");
  if (loops.size() != ends.size())
    fail("the clipped surface has " + std::to_string(loops.size()) + " boundary loops, not the " +
         std::to_string(ends.size()) + " ends");
  out.ends = std::move(ends);
  out.log.ends = static_cast<long>(out.ends.size());
  return out;
}

CavitySurface remesh_cavity_surface(const CavitySurface& cavity, double edge_length, int iterations) {
  const std::string name = "remesh_cavity_surface";
  validate_surface(cavity.surface, name);
  validate_ends(cavity, name);
  if (!(edge_length > 0.0) || !std::isfinite(edge_length))
    throw std::runtime_error(name + ": edge length " + number(edge_length) + " m (allowed: a finite length > 0)");
  if (iterations < 1)
    throw std::runtime_error(name + ": " + std::to_string(iterations) + " iterations (allowed: 1 or more)");
  const std::vector<Point> points = cgal_points(cavity.surface.vertices);
  const std::vector<Polygon> polygons = cgal_polygons(cavity.surface.faces);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw std::runtime_error(name + ": the surface is not an oriented 2-manifold (repair_cavity_surface makes one)");
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);

  std::size_t end_edges = 0;
  for (const auto& end : cavity.ends)
    for (std::size_t i = 0; i < end.size(); ++i, ++end_edges) {
      const auto [h, found] =
          CGAL::halfedge(Mesh::Vertex_index(end[i]), Mesh::Vertex_index(end[(i + 1) % end.size()]), mesh);
      if (!found || !CGAL::is_border_edge(h, mesh))
        throw std::runtime_error(name + ": end loop edges are not boundary edges of the surface");
    }
  const auto halfedges = mesh.halfedges();
  if (static_cast<std::size_t>(std::count_if(halfedges.begin(), halfedges.end(),
                                             [&](Mesh::Halfedge_index h) { return mesh.is_border(h); })) != end_edges)
    throw std::runtime_error(name + ": the surface has boundary edges that are not on its ends");

  // The remesher treats boundary edges, here the ends, as constraints: it splits them at their
  // midpoints and collapses them onto an endpoint but never flips them, and relaxation slides
  // their vertices along the loop only, so every end vertex stays on the end's polyline and
  // plane. Protecting them instead (protect_constraints) would keep the ends at their input
  // spacing, including the very short edges a clip leaves where the plane passes near a vertex.
  PMP::isotropic_remeshing(
      mesh.faces(), edge_length, mesh,
      CGAL::parameters::number_of_iterations(static_cast<unsigned>(iterations)).relax_constraints(true));
  mesh.collect_garbage();

  CavitySurface out;
  out.log = cavity.log;
  out.surface = to_surface(mesh);
  Loops loops;
  int touching = -1;
  if (!boundary_loops(out.surface.faces, out.surface.vertices.rows(), loops, touching) ||
      loops.size() != cavity.ends.size())
    throw std::runtime_error(name + ": remeshing changed the surface's boundary");
  // Each end is the new loop whose centroid is nearest its old one.
  for (const auto& end : cavity.ends) {
    const Eigen::Vector3d c = loop_centroid(cavity.surface.vertices, end);
    auto nearest = std::min_element(loops.begin(), loops.end(), [&](const auto& a, const auto& b) {
      return (loop_centroid(out.surface.vertices, a) - c).norm() < (loop_centroid(out.surface.vertices, b) - c).norm();
    });
    out.ends.push_back(*nearest);
  }
  if (out.ends.size() == 2 && out.ends[0] == out.ends[1])
    throw std::runtime_error(name + ": remeshing changed the surface's boundary");
  return out;
}

}  // namespace gisim::geom
