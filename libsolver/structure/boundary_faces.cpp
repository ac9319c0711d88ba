#include "libsolver/structure/boundary_faces.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <stdexcept>
#include <string>

namespace gisim::solver {

std::vector<StructureFace> boundary_faces(const geom::Points3& nodes, const geom::Tets& tets) {
  struct Entry {
    std::array<int, 3> key;  // sorted node ids
    int tet, skipped;        // the tet and its local node opposite the face
  };
  std::vector<Entry> all;
  all.reserve(static_cast<std::size_t>(4 * tets.rows()));
  for (Eigen::Index e = 0; e < tets.rows(); ++e)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> k;
      for (int a = 0, q = 0; a < 4; ++a)
        if (a != skip) k[static_cast<std::size_t>(q++)] = tets(e, a);
      std::sort(k.begin(), k.end());
      all.push_back({k, static_cast<int>(e), skip});
    }
  std::sort(all.begin(), all.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
  std::vector<StructureFace> out;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].key == all[i].key) ++j;
    if (j - i > 2)
      throw std::runtime_error("structure mesh: face (" + std::to_string(all[i].key[0]) + ", " +
                               std::to_string(all[i].key[1]) + ", " + std::to_string(all[i].key[2]) +
                               ") is shared by " + std::to_string(j - i) + " tets (at most 2 allowed)");
    if (j - i == 1) {
      const Entry& f = all[i];
      std::array<int, 3> n = f.key;
      const Eigen::Vector3d a = nodes.row(n[0]), b = nodes.row(n[1]), c = nodes.row(n[2]);
      const Eigen::Vector3d opposite = nodes.row(tets(f.tet, f.skipped));
      // Outward: the opposite vertex lies behind the face.
      if ((b - a).cross(c - a).dot(opposite - a) > 0) std::swap(n[1], n[2]);
      out.push_back({n, f.tet});
    }
    i = j;
  }
  return out;
}

}  // namespace gisim::solver
