#include "libsolver/monitor/distal_volume.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <map>

namespace gisim::solver {

namespace {

Eigen::Vector3d node(const geom::Points3& x, int i) { return x.row(i).transpose(); }

// Six times the signed volume of triangle (a, b, c) clipped to (p - o).n >= 0, seen from o,
// for a triangle oriented into the cavity (hence the minus of the usual a . (b x c)).
double clipped_six_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                          const Eigen::Vector3d& o, const Eigen::Vector3d& n) {
  const std::array<Eigen::Vector3d, 3> p = {a - o, b - o, c - o};
  const std::array<double, 3> d = {p[0].dot(n), p[1].dot(n), p[2].dot(n)};
  if (d[0] >= 0 && d[1] >= 0 && d[2] >= 0) return -p[0].dot(p[1].cross(p[2]));
  if (d[0] < 0 && d[1] < 0 && d[2] < 0) return 0;
  // Sutherland-Hodgman against one plane: at most four vertices.
  std::array<Eigen::Vector3d, 4> poly;
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    const int l = (k + 1) % 3;
    if (d[k] >= 0) poly[count++] = p[k];
    if ((d[k] >= 0) != (d[l] >= 0)) poly[count++] = p[k] + d[k] / (d[k] - d[l]) * (p[l] - p[k]);
  }
  double six_v = 0;
  for (int k = 1; k + 1 < count; ++k) six_v -= poly[0].dot(poly[k].cross(poly[k + 1]));
  return six_v;
}

}  // namespace

DistalVolumeMonitor::DistalVolumeMonitor(const std::vector<geom::SectionPlane>& planes,
                                         const std::vector<std::array<int, 3>>& wall,
                                         const std::vector<std::vector<int>>& rims, const geom::Points3& reference,
                                         double reach)
    : planes_(planes), wall_(wall), rims_(rims) {
  // Triangles sharing an edge (the flood fill) and sharing a node (the widening).
  std::map<std::pair<int, int>, std::vector<int>> by_edge;
  std::vector<std::vector<int>> by_node(static_cast<std::size_t>(reference.rows()));
  for (std::size_t t = 0; t < wall_.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int p = wall_[t][static_cast<std::size_t>(k)], q = wall_[t][static_cast<std::size_t>((k + 1) % 3)];
      by_edge[{std::min(p, q), std::max(p, q)}].push_back(static_cast<int>(t));
      by_node[static_cast<std::size_t>(p)].push_back(static_cast<int>(t));
    }
  std::vector<std::vector<int>> edge_neighbours(wall_.size());
  for (const auto& [edge, list] : by_edge)
    for (int s : list)
      for (int t : list)
        if (s != t) edge_neighbours[static_cast<std::size_t>(s)].push_back(t);

  for (const geom::SectionPlane& pl : planes_) {
    const double radius = reach * std::max(pl.semi_major, pl.semi_minor);
    auto side = [&](int t) {
      const auto& tri = wall_[static_cast<std::size_t>(t)];
      const Eigen::Vector3d c = (node(reference, tri[0]) + node(reference, tri[1]) + node(reference, tri[2])) / 3;
      return (c - pl.origin).dot(pl.normal);
    };
    // 1. Seeds: the triangles the plane cuts near its origin.
    std::vector<char> in(wall_.size(), 0);
    std::vector<int> queue;
    std::array<Eigen::Vector3d, 2> piece;
    for (std::size_t t = 0; t < wall_.size(); ++t) {
      const auto& tri = wall_[t];
      if (!geom::triangle_plane_cut(node(reference, tri[0]), node(reference, tri[1]), node(reference, tri[2]),
                                    pl.origin, pl.normal, piece))
        continue;
      if ((0.5 * (piece[0] + piece[1]) - pl.origin).norm() > radius) continue;
      in[t] = 1;
      queue.push_back(static_cast<int>(t));
    }
    // 2. Flood fill across edges through triangles beyond the plane.
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (int s : edge_neighbours[static_cast<std::size_t>(queue[q])])
        if (!in[static_cast<std::size_t>(s)] && side(s) > 0) {
          in[static_cast<std::size_t>(s)] = 1;
          queue.push_back(s);
        }
    // 3. Two rings of node neighbours, so the region still holds the whole cut when the wall
    // has moved by up to about two element sizes against the fixed plane.
    for (int ring = 0; ring < 2; ++ring) {
      std::vector<int> added;
      for (std::size_t t = 0; t < wall_.size(); ++t)
        if (in[t])
          for (int v : wall_[t])
            for (int s : by_node[static_cast<std::size_t>(v)])
              if (!in[static_cast<std::size_t>(s)]) added.push_back(s);
      for (int s : added) in[static_cast<std::size_t>(s)] = 1;
    }
    Region region;
    for (std::size_t t = 0; t < wall_.size(); ++t)
      if (in[t]) region.wall_triangles.push_back(static_cast<int>(t));
    if (!queue.empty())
      for (std::size_t r = 0; r < rims_.size(); ++r) {
        // A cap belongs to the region when its rim does: every rim edge is an edge of one wall
        // triangle, so test the rim's first node's triangles.
        bool touches = false;
        for (int s : by_node[static_cast<std::size_t>(rims_[r].front())])
          touches = touches || in[static_cast<std::size_t>(s)];
        if (touches) region.caps.push_back(static_cast<int>(r));
      }
    regions_.push_back(std::move(region));
  }
}

void DistalVolumeMonitor::measure(const geom::Points3& x, std::vector<double>& volumes) const {
  volumes.assign(planes_.size(), 0.0);
  for (std::size_t p = 0; p < planes_.size(); ++p) {
    const geom::SectionPlane& pl = planes_[p];
    double six_v = 0;
    for (int t : regions_[p].wall_triangles) {
      const auto& tri = wall_[static_cast<std::size_t>(t)];
      six_v += clipped_six_volume(node(x, tri[0]), node(x, tri[1]), node(x, tri[2]), pl.origin, pl.normal);
    }
    for (int r : regions_[p].caps) {
      const auto& loop = rims_[static_cast<std::size_t>(r)];
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (int i : loop) centre += node(x, i);
      centre /= double(loop.size());
      // Cap triangle (b, a, centre) for the rim edge a -> b, as CavityMonitor closes the cavity.
      for (std::size_t i = 0; i < loop.size(); ++i)
        six_v +=
            clipped_six_volume(node(x, loop[(i + 1) % loop.size()]), node(x, loop[i]), centre, pl.origin, pl.normal);
    }
    volumes[p] = six_v / 6;
  }
}

}  // namespace gisim::solver
