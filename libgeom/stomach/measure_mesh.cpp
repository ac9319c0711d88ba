#include "libgeom/stomach/measure_mesh.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "libgeom/checks/surface_checks.hpp"

namespace gisim::geom {

namespace {

constexpr double kPi = 3.14159265358979323846;

using Face = std::array<int, 3>;
Face sorted(Face f) {
  std::sort(f.begin(), f.end());
  return f;
}
struct FaceHash {
  std::size_t operator()(const Face& f) const {
    return (static_cast<std::size_t>(f[0]) * 73856093u) ^ (static_cast<std::size_t>(f[1]) * 19349663u) ^
           (static_cast<std::size_t>(f[2]) * 83492791u);
  }
};

std::vector<int> surface_ids(const TetMesh& mesh, const std::vector<std::string>& names) {
  std::vector<int> ids;
  for (const auto& n : names) {
    const int id = mesh.surface_index(n);
    if (id < 0) throw std::runtime_error("mesh has no surface named '" + n + "'");
    ids.push_back(id);
  }
  return ids;
}

/// Triangles (node index triples) of the given surfaces.
std::vector<Face> triangles_of(const TetMesh& mesh, const std::vector<std::string>& names) {
  const auto ids = surface_ids(mesh, names);
  std::vector<Face> out;
  for (long t = 0; t < mesh.tris.rows(); ++t)
    if (std::find(ids.begin(), ids.end(), mesh.tri_surface(t)) != ids.end())
      out.push_back({mesh.tris(t, 0), mesh.tris(t, 1), mesh.tris(t, 2)});
  return out;
}

TriSurface compact(const TetMesh& mesh, const std::vector<Face>& faces) {
  std::unordered_map<int, int> index;
  TriSurface s;
  s.faces.resize(static_cast<long>(faces.size()), 3);
  std::vector<int> used;
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      auto [it, inserted] = index.emplace(faces[f][k], static_cast<int>(used.size()));
      if (inserted) used.push_back(faces[f][k]);
      s.faces(static_cast<long>(f), k) = it->second;
    }
  s.vertices.resize(static_cast<long>(used.size()), 3);
  for (std::size_t i = 0; i < used.size(); ++i) s.vertices.row(static_cast<long>(i)) = mesh.nodes.row(used[i]);
  return s;
}

Eigen::Vector3d node(const TetMesh& mesh, int i) { return mesh.nodes.row(i).transpose(); }

/// Segments where a plane cuts the triangles.
std::vector<std::array<Eigen::Vector3d, 2>> cut(const TetMesh& mesh, const std::vector<Face>& faces,
                                                const Eigen::Vector3d& origin, const Eigen::Vector3d& normal) {
  std::vector<std::array<Eigen::Vector3d, 2>> segments;
  std::array<Eigen::Vector3d, 2> segment;
  for (const auto& f : faces)
    if (triangle_plane_cut(node(mesh, f[0]), node(mesh, f[1]), node(mesh, f[2]), origin, normal, segment))
      segments.push_back(segment);
  return segments;
}

/// Closest distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

double distance_to(const TetMesh& mesh, const std::vector<Face>& faces, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::max();
  for (const auto& f : faces)
    best = std::min(best, point_triangle_distance(p, node(mesh, f[0]), node(mesh, f[1]), node(mesh, f[2])));
  return best;
}

std::vector<Face> near_plane(const TetMesh& mesh, const std::vector<Face>& faces, const SectionPlane& plane,
                             double band, double radius) {
  std::vector<Face> out;
  for (const auto& f : faces) {
    const Eigen::Vector3d c = (node(mesh, f[0]) + node(mesh, f[1]) + node(mesh, f[2])) / 3.0;
    if (std::abs((c - plane.origin).dot(plane.normal)) < band && (c - plane.origin).norm() < radius) out.push_back(f);
  }
  return out;
}

}  // namespace

TriSurface fluid_boundary(const TetMesh& mesh, const std::vector<std::string>& wall_surfaces,
                          const std::vector<std::string>& cap_surfaces, const std::vector<CapPlane>& cap_planes) {
  // Each wall triangle is a face of exactly one wall tet; orient it toward that tet's fourth node.
  std::unordered_map<Face, int, FaceHash> opposite;
  for (long e = 0; e < mesh.tets.rows(); ++e)
    for (int k = 0; k < 4; ++k) {
      Face f{};
      int j = 0;
      for (int i = 0; i < 4; ++i)
        if (i != k) f[j++] = mesh.tets(e, i);
      opposite[sorted(f)] = mesh.tets(e, k);
    }
  std::vector<Face> faces;
  for (auto f : triangles_of(mesh, wall_surfaces)) {
    const auto it = opposite.find(sorted(f));
    if (it == opposite.end()) throw std::runtime_error("wall surface triangle is not a face of any tet");
    const Eigen::Vector3d n = (node(mesh, f[1]) - node(mesh, f[0])).cross(node(mesh, f[2]) - node(mesh, f[0]));
    if (n.dot(node(mesh, it->second) - node(mesh, f[0])) < 0) std::swap(f[1], f[2]);
    faces.push_back(f);
  }
  for (std::size_t c = 0; c < cap_surfaces.size(); ++c)
    for (auto f : triangles_of(mesh, {cap_surfaces[c]})) {
      const Eigen::Vector3d n = (node(mesh, f[1]) - node(mesh, f[0])).cross(node(mesh, f[2]) - node(mesh, f[0]));
      const Eigen::Vector3d centroid = (node(mesh, f[0]) + node(mesh, f[1]) + node(mesh, f[2])) / 3.0;
      const CapPlane* nearest = &cap_planes.front();
      for (const auto& cp : cap_planes)
        if (std::abs((centroid - cp.origin).dot(cp.outward_normal)) <
            std::abs((centroid - nearest->origin).dot(nearest->outward_normal)))
          nearest = &cp;
      const Eigen::Vector3d best = nearest->outward_normal;
      if (n.dot(best) < 0) std::swap(f[1], f[2]);
      faces.push_back(f);
    }
  return compact(mesh, faces);
}

std::vector<std::array<Eigen::Vector3d, 2>> cut_surface(const TetMesh& mesh, const std::string& surface,
                                                        const Eigen::Vector3d& origin, const Eigen::Vector3d& normal) {
  return cut(mesh, triangles_of(mesh, {surface}), origin, normal);
}

TriSurface region_boundary(const TetMesh& mesh, int region) {
  std::vector<int> ids;
  for (long e = 0; e < mesh.tets.rows(); ++e)
    if (mesh.tet_region(e) == region) ids.push_back(static_cast<int>(e));
  return boundary_surface(mesh.nodes, mesh.tets, ids);
}

MeshMeasurements measure_sections(const TetMesh& mesh, const std::vector<SectionPlane>& planes, int pylorus_plane,
                                  const std::vector<CapPlane>& cap_planes, int first_thickness_plane,
                                  int last_thickness_plane) {
  MeshMeasurements out;
  Table1Figures& t = out.table1;
  const auto cavity = triangles_of(mesh, {"cavity"});
  const auto interface = triangles_of(mesh, {"CM_LM_interface"});
  const auto outer = triangles_of(mesh, {"outer"});
  const TriSurface fluid = fluid_boundary(mesh, {"cavity"}, {"cavity_end"}, cap_planes);
  t.cavity_volume = check_surface(fluid).enclosed_volume;

  double thickness_cm = 0, thickness_lm = 0;
  long thickness_samples = 0;
  for (const auto& plane : planes) {
    PlaneMeasure pm;
    pm.index = plane.index;
    const double radius = 1.6 * plane.semi_major + 0.02;
    double lo_major = 0, hi_major = 0, lo_minor = 0, hi_minor = 0;
    std::vector<Eigen::Vector3d> points;
    for (const auto& seg : cut(mesh, cavity, plane.origin, plane.normal))
      for (const auto& p : seg) {
        if ((p - plane.origin).norm() > radius) continue;
        const double u = (p - plane.origin).dot(plane.major_axis), v = (p - plane.origin).dot(plane.minor_axis);
        lo_major = std::min(lo_major, u), hi_major = std::max(hi_major, u);
        lo_minor = std::min(lo_minor, v), hi_minor = std::max(hi_minor, v);
        points.push_back(p);
      }
    pm.major_diameter = hi_major - lo_major;
    pm.minor_diameter = hi_minor - lo_minor;
    if (plane.index >= first_thickness_plane && plane.index <= last_thickness_plane && !points.empty()) {
      const double band = 4 * (plane.cm_thickness + plane.lm_thickness) + 0.01;
      const auto local_interface = near_plane(mesh, interface, plane, band, radius + band);
      const auto local_outer = near_plane(mesh, outer, plane, band, radius + band);
      std::vector<Eigen::Vector3d> interface_points;
      for (const auto& seg : cut(mesh, local_interface, plane.origin, plane.normal)) interface_points.push_back(seg[0]);
      pm.cm_min = pm.lm_min = std::numeric_limits<double>::max();
      // Points are shared by neighbouring segments; every second one is enough.
      for (std::size_t i = 0; i < points.size(); i += 2) {
        const double d = distance_to(mesh, local_interface, points[i]);
        pm.cm_mean += d, pm.cm_min = std::min(pm.cm_min, d), pm.cm_max = std::max(pm.cm_max, d);
        ++pm.samples;
      }
      pm.cm_mean /= std::max<long>(pm.samples, 1);
      long lm_samples = 0;
      for (const auto& p : interface_points) {
        const double d = distance_to(mesh, local_outer, p);
        pm.lm_mean += d, pm.lm_min = std::min(pm.lm_min, d), pm.lm_max = std::max(pm.lm_max, d);
        ++lm_samples;
      }
      pm.lm_mean /= std::max<long>(lm_samples, 1);
      thickness_cm += pm.cm_mean;
      thickness_lm += pm.lm_mean;
      ++thickness_samples;
    }
    if (plane.index <= pylorus_plane) t.widest_diameter = std::max(t.widest_diameter, pm.major_diameter);
    if (plane.index == pylorus_plane) t.pyloric_diameter = 0.5 * (pm.major_diameter + pm.minor_diameter);
    out.planes.push_back(pm);
  }
  t.cm_thickness = thickness_cm / std::max<long>(thickness_samples, 1);
  t.lm_thickness = thickness_lm / std::max<long>(thickness_samples, 1);
  return out;
}

MeshMeasurements measure_stomach_mesh(const TetMesh& mesh, const StomachLayout& layout, double junction_angle,
                                      int first_thickness_plane, int last_thickness_plane) {
  MeshMeasurements out = measure_sections(mesh, layout.planes(), layout.pylorus_plane(),
                                          {{layout.planes().back().origin, layout.planes().back().normal}},
                                          first_thickness_plane, last_thickness_plane);
  Table1Figures& t = out.table1;
  const SectionPlane& p1 = layout.plane(1);
  const double s_pylorus = layout.plane(layout.pylorus_plane()).arc_length;

  // Curvatures: the cavity wall cut by the symmetry plane, each piece assigned to the lesser or
  // greater side by where it lies (dome angle above plane 1, section side below it).
  for (const auto& seg : cut(mesh, triangles_of(mesh, {"cavity"}), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY())) {
    const Eigen::Vector3d mid = 0.5 * (seg[0] + seg[1]);
    const double length = (seg[1] - seg[0]).norm();
    if ((mid - p1.origin).dot(p1.normal) < 0) {
      double psi = layout.dome_angle(mid);
      if (psi < -kPi / 2) psi += 2 * kPi;
      (psi < junction_angle ? t.lesser_curvature : t.greater_curvature) += length;
    } else {
      const double s = layout.cap_depth() + layout.centerline().closest_arc_length(mid);
      if (s > s_pylorus) continue;
      const bool greater = (mid - layout.center(s)).dot(layout.major_axis(s)) > 0;
      (greater ? t.greater_curvature : t.lesser_curvature) += length;
    }
  }
  t.centerline = s_pylorus;
  return out;
}

BendPlane centerline_bend_plane(const Centerline& centerline) {
  BendPlane b;
  const long n = centerline.points.rows();
  b.origin = centerline.points.colwise().mean().transpose();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (long i = 0; i < n; ++i) {
    const Eigen::Vector3d d = centerline.points.row(i).transpose() - b.origin;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  b.normal = eig.eigenvectors().col(0);
  b.along = eig.eigenvectors().col(2);
  // Fundus to pylorus along `along`, and `across` completing a right-handed (along, across, normal).
  if ((centerline.points.row(n - 1) - centerline.points.row(0)).dot(b.along.transpose()) < 0) b.along = -b.along;
  b.across = b.normal.cross(b.along);
  for (long i = 0; i < n; ++i)
    b.max_offset = std::max(b.max_offset, std::abs((centerline.points.row(i).transpose() - b.origin).dot(b.normal)));
  return b;
}

void measure_bend_curvatures(const TetMesh& mesh, const PlanesFile& planes, int pylorus_plane, Table1Figures& t) {
  const Centerline& c = planes.centerline;
  const double s1 = planes.planes.front().arc_length, s_pylorus = planes.planes.at(pylorus_plane - 1).arc_length;
  const BendPlane bend = centerline_bend_plane(c);
  // Each piece of the cavity's cut by the bend plane lies on one side of the centerline; the
  // greater curvature is, by its name, the longer side.
  double left = 0, right = 0;
  for (const auto& seg : cut(mesh, triangles_of(mesh, {"cavity"}), bend.origin, bend.normal)) {
    const Eigen::Vector3d mid = 0.5 * (seg[0] + seg[1]);
    Eigen::Index nearest = 0;
    (c.points.rowwise() - mid.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
    if (c.s(nearest) < s1 || c.s(nearest) > s_pylorus) continue;
    const Eigen::Vector3d r = mid - c.points.row(nearest).transpose(), tangent = c.tangents.row(nearest).transpose();
    (tangent.cross(r).dot(bend.normal) > 0 ? left : right) += (seg[1] - seg[0]).norm();
  }
  t.lesser_curvature = std::min(left, right);
  t.greater_curvature = std::max(left, right);
  t.centerline = s_pylorus;
}

MeshMeasurements measure_imported_mesh(const TetMesh& mesh, const PlanesFile& planes, int pylorus_plane,
                                       const std::vector<CapPlane>& cap_planes, int first_thickness_plane,
                                       int last_thickness_plane) {
  MeshMeasurements out =
      measure_sections(mesh, planes.planes, pylorus_plane, cap_planes, first_thickness_plane, last_thickness_plane);
  measure_bend_curvatures(mesh, planes, pylorus_plane, out.table1);
  return out;
}

}  // namespace gisim::geom
