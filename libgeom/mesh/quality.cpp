#include "libgeom/mesh/quality.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace gisim::geom {

namespace {
std::array<Eigen::Vector3d, 4> corners(const TetMesh& mesh, long e) {
  return {mesh.nodes.row(mesh.tets(e, 0)).transpose(), mesh.nodes.row(mesh.tets(e, 1)).transpose(),
          mesh.nodes.row(mesh.tets(e, 2)).transpose(), mesh.nodes.row(mesh.tets(e, 3)).transpose()};
}
}  // namespace

double tet_gamma(const TetMesh& mesh, long e) {
  const auto p = corners(mesh, e);
  const Eigen::Vector3d a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
  const double six_v = std::abs(a.dot(b.cross(c)));
  if (six_v == 0) return 0.0;
  const double area = 0.5 * ((p[1] - p[0]).cross(p[2] - p[0]).norm() + (p[1] - p[0]).cross(p[3] - p[0]).norm() +
                             (p[2] - p[0]).cross(p[3] - p[0]).norm() + (p[2] - p[1]).cross(p[3] - p[1]).norm());
  const double r_in = 0.5 * six_v / area;  // 3V / A
  // Circumradius: |a^2 (b x c) + b^2 (c x a) + c^2 (a x b)| / (12 V).
  const Eigen::Vector3d num =
      a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b);
  const double r_circ = num.norm() / (2.0 * six_v);
  return 3.0 * r_in / r_circ;
}

double tet_min_dihedral(const TetMesh& mesh, long e) {
  const auto p = corners(mesh, e);
  // Outward face normals; the dihedral angle along the edge shared by faces i and j is
  // pi minus the angle between their outward normals.
  const int faces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::array<Eigen::Vector3d, 4> n;
  for (int f = 0; f < 4; ++f) {
    Eigen::Vector3d v = (p[faces[f][1]] - p[faces[f][0]]).cross(p[faces[f][2]] - p[faces[f][0]]);
    const Eigen::Vector3d inward = p[f] - p[faces[f][0]];
    if (v.dot(inward) > 0) v = -v;
    n[f] = v.normalized();
  }
  double smallest = std::numeric_limits<double>::max();
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      smallest = std::min(smallest, M_PI - std::acos(std::clamp(n[i].dot(n[j]), -1.0, 1.0)));
  return smallest;
}

std::vector<RegionQuality> mesh_quality(const TetMesh& mesh) {
  const int regions = static_cast<int>(mesh.region_names.size());
  std::vector<RegionQuality> q(regions);
  for (int r = 0; r < regions; ++r) {
    q[r].region = mesh.region_names[r];
    q[r].gamma_min = std::numeric_limits<double>::max();
    q[r].min_dihedral = std::numeric_limits<double>::max();
  }
  const long m = mesh.tets.rows();
  std::vector<double> gamma(m), dihedral(m), volume(m), edge(m);
#pragma omp parallel for schedule(static)
  for (long e = 0; e < m; ++e) {
    gamma[e] = tet_gamma(mesh, e);
    dihedral[e] = tet_min_dihedral(mesh, e);
    const auto p = corners(mesh, e);
    volume[e] = tet_signed_volume(p[0], p[1], p[2], p[3]);
    double sum = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) sum += (p[i] - p[j]).norm();
    edge[e] = sum / 6.0;
  }
  for (long e = 0; e < m; ++e) {
    auto& s = q[mesh.tet_region(e)];
    ++s.tets;
    s.volume += volume[e];
    s.gamma_min = std::min(s.gamma_min, gamma[e]);
    s.gamma_mean += gamma[e];
    s.min_dihedral = std::min(s.min_dihedral, dihedral[e]);
    s.gamma_below_0_1 += gamma[e] < 0.1;
    s.edge_mean += edge[e];
  }
  for (auto& s : q)
    if (s.tets > 0) {
      s.gamma_mean /= s.tets;
      s.edge_mean /= s.tets;
    }
  return q;
}

}  // namespace gisim::geom
