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

void orient_tets(TetMesh& mesh, const std::string& source) {
  const long m = mesh.tets.rows();
  auto node = [&](int i) -> Eigen::Vector3d { return mesh.nodes.row(i).transpose(); };
  for (long e = 0; e < m; ++e)
    if (tet_signed_volume(node(mesh.tets(e, 0)), node(mesh.tets(e, 1)), node(mesh.tets(e, 2)), node(mesh.tets(e, 3))) <
        0)
      std::swap(mesh.tets(e, 2), mesh.tets(e, 3));

  // Every face once per tet, as its sorted node triple, with the tet and its opposite node;
  // sorted, the (at most two) tets of an interior face are adjacent.
  struct Face {
    std::array<int, 3> key;
    long tet;
    int opposite;
  };
  std::vector<Face> faces;
  faces.reserve(static_cast<std::size_t>(4 * m));
  for (long e = 0; e < m; ++e)
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> key{};
      for (int j = 0, i = 0; j < 4; ++j)
        if (j != k) key[static_cast<std::size_t>(i++)] = mesh.tets(e, j);
      std::sort(key.begin(), key.end());
      faces.push_back({key, e, mesh.tets(e, k)});
    }
  std::sort(faces.begin(), faces.end(),
            [](const Face& a, const Face& b) { return a.key != b.key ? a.key < b.key : a.tet < b.tet; });
  std::vector<char> tangled(static_cast<std::size_t>(m), 0);
  long first = -1, first_other = -1;
  std::array<int, 3> first_face{};
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    bool bad = j - i > 2;
    if (j - i == 2) {
      const auto& k = faces[i].key;
      const double a = tet_signed_volume(node(k[0]), node(k[1]), node(k[2]), node(faces[i].opposite));
      const double b = tet_signed_volume(node(k[0]), node(k[1]), node(k[2]), node(faces[i + 1].opposite));
      bad = (a < 0) == (b < 0);
    }
    if (bad) {
      for (std::size_t t = i; t < j; ++t) tangled[static_cast<std::size_t>(faces[t].tet)] = 1;
      if (first < 0 || faces[i].tet < first) {
        first = faces[i].tet;
        first_other = faces[i + 1].tet;
        first_face = faces[i].key;
      }
    }
    i = j;
  }
  if (first < 0) return;
  std::ostringstream s;
  s << source << ": " << std::count(tangled.begin(), tangled.end(), 1) << " tangled elements (first: element " << first
    << ", which overlaps element " << first_other << " across their face of nodes " << first_face[0] << ", "
    << first_face[1] << ", " << first_face[2]
    << "): the tets must not overlap (a reversed orientation or vertex order alone is accepted)";
  throw std::runtime_error(s.str());
}

Triangles boundary_faces(const TetMesh& mesh) {
  std::vector<std::pair<std::array<int, 3>, std::array<int, 3>>> faces;  // sorted key, the face as in its tet
  faces.reserve(static_cast<std::size_t>(4 * mesh.tets.rows()));
  static const int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (Eigen::Index e = 0; e < mesh.tets.rows(); ++e)
    for (const auto& f : kFace) {
      std::array<int, 3> face{mesh.tets(e, f[0]), mesh.tets(e, f[1]), mesh.tets(e, f[2])}, key = face;
      std::sort(key.begin(), key.end());
      faces.emplace_back(key, face);
    }
  std::sort(faces.begin(), faces.end());
  std::vector<std::array<int, 3>> once;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].first == faces[i].first) ++j;
    if (j - i == 1) once.push_back(faces[i].second);
    i = j;
  }
  Triangles t(static_cast<Eigen::Index>(once.size()), 3);
  for (std::size_t i = 0; i < once.size(); ++i)
    for (int k = 0; k < 3; ++k) t(static_cast<Eigen::Index>(i), k) = once[i][static_cast<std::size_t>(k)];
  return t;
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
