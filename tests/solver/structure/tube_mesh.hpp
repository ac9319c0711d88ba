#pragma once
// Structured thick-walled tube A <= r <= B, 0 <= z <= L for the structure tests: nr x nt x nz
// (r, theta, z) hexes, each split into the 6 Kuhn tets of its index cube (conforming, theta
// wraps), one region "CM" with circular fibers e_theta at each tet centroid.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "libsolver/structure/structure_mesh.hpp"

namespace gisim::solver::test {

struct Tube {
  StructureMesh s;
  int nr = 0, nt = 0, nz = 0;
  double A = 0, B = 0, L = 0;
  int node(int ir, int it, int iz) const { return ir + (nr + 1) * (((it % nt) + nt) % nt + nt * iz); }
};

inline Tube make_tube(double A, double B, double L, int nr, int nt, int nz) {
  Tube t;
  t.nr = nr, t.nt = nt, t.nz = nz, t.A = A, t.B = B, t.L = L;
  geom::TetMesh& m = t.s.mesh;
  m.nodes.resize((nr + 1) * nt * (nz + 1), 3);
  for (int iz = 0; iz <= nz; ++iz)
    for (int it = 0; it < nt; ++it)
      for (int ir = 0; ir <= nr; ++ir) {
        const double r = A + (B - A) * ir / nr, th = 2 * M_PI * it / nt;
        m.nodes.row(t.node(ir, it, iz)) << r * std::cos(th), r * std::sin(th), L * iz / nz;
      }
  static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  m.tets.resize(6 * nr * nt * nz, 4);
  int e = 0;
  for (int iz = 0; iz < nz; ++iz)
    for (int it = 0; it < nt; ++it)
      for (int ir = 0; ir < nr; ++ir)
        for (const auto& p : perms) {
          std::array<int, 3> c{0, 0, 0};
          m.tets(e, 0) = t.node(ir, it, iz);
          for (int s = 0; s < 3; ++s) {
            c[static_cast<std::size_t>(p[s])] = 1;
            m.tets(e, s + 1) = t.node(ir + c[0], it + c[1], iz + c[2]);
          }
          if (geom::tet_signed_volume(m.nodes.row(m.tets(e, 0)).transpose(), m.nodes.row(m.tets(e, 1)).transpose(),
                                      m.nodes.row(m.tets(e, 2)).transpose(), m.nodes.row(m.tets(e, 3)).transpose()) < 0)
            std::swap(m.tets(e, 1), m.tets(e, 2));
          ++e;
        }
  m.tet_region = Eigen::VectorXi::Zero(m.tets.rows());
  m.region_names = {"CM"};
  // Inner surface: the r = 0 faces, split along the same diagonal as the Kuhn tets.
  m.tris.resize(2 * nt * nz, 3);
  for (int iz = 0, k = 0; iz < nz; ++iz)
    for (int it = 0; it < nt; ++it) {
      m.tris.row(k++) << t.node(0, it, iz), t.node(0, it + 1, iz), t.node(0, it + 1, iz + 1);
      m.tris.row(k++) << t.node(0, it, iz), t.node(0, it, iz + 1), t.node(0, it + 1, iz + 1);
    }
  m.tri_surface = Eigen::VectorXi::Zero(m.tris.rows());
  m.surface_names = {"cavity"};
  t.s.fiber.resize(m.tets.rows(), 3);
  for (Eigen::Index k = 0; k < m.tets.rows(); ++k) {
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (int a = 0; a < 4; ++a) c += 0.25 * m.nodes.row(m.tets(k, a));
    const double th = std::atan2(c.y(), c.x());
    t.s.fiber.row(k) << -std::sin(th), std::cos(th), 0;
  }
  t.s.fiber_kind = Eigen::VectorXi::Ones(m.tets.rows());
  t.s.activation_plane = Eigen::VectorXi::Zero(m.tets.rows());
  return t;
}

/// A number for RecordProperty, in scientific notation.
inline std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

/// Element centroid (row e of the returned M x 3 array).
inline geom::Points3 centroids(const geom::TetMesh& m) {
  geom::Points3 c = geom::Points3::Zero(m.tets.rows(), 3);
  for (Eigen::Index e = 0; e < m.tets.rows(); ++e)
    for (int a = 0; a < 4; ++a) c.row(e) += 0.25 * m.nodes.row(m.tets(e, a));
  return c;
}

}  // namespace gisim::solver::test
