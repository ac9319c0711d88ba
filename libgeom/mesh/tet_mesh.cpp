#include "libgeom/mesh/tet_mesh.hpp"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gisim::geom {

namespace {
int index_of(const std::vector<std::string>& names, const std::string& name) {
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}
}  // namespace

int TetMesh::region_index(const std::string& name) const { return index_of(region_names, name); }
int TetMesh::surface_index(const std::string& name) const { return index_of(surface_names, name); }

double tet_signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         const Eigen::Vector3d& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

bool triangle_plane_cut(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
                        std::array<Eigen::Vector3d, 2>& segment) {
  const std::array<const Eigen::Vector3d*, 3> p{&a, &b, &c};
  std::array<double, 3> d;
  for (std::size_t k = 0; k < 3; ++k) d[k] = (*p[k] - origin).dot(normal);
  std::array<Eigen::Vector3d, 2> hits;
  int found = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t j = (k + 1) % 3;
    if ((d[k] < 0) == (d[j] < 0)) continue;
    hits[static_cast<std::size_t>(found++)] = *p[k] + d[k] / (d[k] - d[j]) * (*p[j] - *p[k]);
  }
  if (found != 2) return false;  // sign changes round a triangle come in pairs: 0 or 2
  segment = hits;
  return true;
}

void validate_tet_mesh(const TetMesh& mesh, const std::string& source) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(source + ": " + what); };
  const long n = mesh.nodes.rows();
  if (n == 0) fail("mesh has no nodes");
  if (mesh.tets.rows() == 0) fail("mesh has no tetrahedra");
  for (long i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mesh.nodes(i, k))) {
        std::ostringstream s;
        s << "node " << i << " has a non-finite coordinate " << mesh.nodes(i, k);
        fail(s.str());
      }
  if (mesh.tet_region.size() != mesh.tets.rows()) fail("tet_region size differs from tet count");
  if (mesh.tri_surface.size() != mesh.tris.rows()) fail("tri_surface size differs from triangle count");
  for (long e = 0; e < mesh.tets.rows(); ++e) {
    for (int k = 0; k < 4; ++k)
      if (mesh.tets(e, k) < 0 || mesh.tets(e, k) >= n) {
        std::ostringstream s;
        s << "tet " << e << " has node index " << mesh.tets(e, k) << ", allowed 0.." << n - 1;
        fail(s.str());
      }
    const double v = tet_signed_volume(mesh.nodes.row(mesh.tets(e, 0)), mesh.nodes.row(mesh.tets(e, 1)),
                                       mesh.nodes.row(mesh.tets(e, 2)), mesh.nodes.row(mesh.tets(e, 3)));
    if (!(v != 0.0)) {
      std::ostringstream s;
      s << "tet " << e << " is degenerate (zero volume)";
      fail(s.str());
    }
    const int r = mesh.tet_region(e);
    if (r < 0 || r >= static_cast<int>(mesh.region_names.size())) {
      std::ostringstream s;
      s << "tet " << e << " has region id " << r << ", allowed 0.." << mesh.region_names.size() - 1;
      fail(s.str());
    }
  }
  for (long t = 0; t < mesh.tris.rows(); ++t) {
    for (int k = 0; k < 3; ++k)
      if (mesh.tris(t, k) < 0 || mesh.tris(t, k) >= n) {
        std::ostringstream s;
        s << "triangle " << t << " has node index " << mesh.tris(t, k) << ", allowed 0.." << n - 1;
        fail(s.str());
      }
    const int r = mesh.tri_surface(t);
    if (r < 0 || r >= static_cast<int>(mesh.surface_names.size())) {
      std::ostringstream s;
      s << "triangle " << t << " has surface id " << r << ", allowed 0.."
        << static_cast<long>(mesh.surface_names.size()) - 1;
      fail(s.str());
    }
  }
}

double region_volume(const TetMesh& mesh, int region) {
  double v = 0.0;
  for (long e = 0; e < mesh.tets.rows(); ++e) {
    if (region >= 0 && mesh.tet_region(e) != region) continue;
    v += tet_signed_volume(mesh.nodes.row(mesh.tets(e, 0)), mesh.nodes.row(mesh.tets(e, 1)),
                           mesh.nodes.row(mesh.tets(e, 2)), mesh.nodes.row(mesh.tets(e, 3)));
  }
  return v;
}

}  // namespace gisim::geom
