#include "libsolver/monitor/section_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gisim::solver {

namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = std::uint64_t(std::min(a, b)), hi = std::uint64_t(std::max(a, b));
  return (lo << 32) | hi;
}

}  // namespace

SectionMonitor::SectionMonitor(std::vector<geom::SectionPlane> planes, std::vector<std::array<int, 3>> wall,
                               const geom::Points3& reference, double h, double reach)
    : wall_(std::move(wall)), spacing_(0.5 * h), reach_(reach) {
  for (const geom::SectionPlane& p : planes)
    if (lumen(reference, p) >= 0) planes_.push_back(p);
}

void SectionMonitor::cut(const geom::Points3& x, const geom::SectionPlane& pl) {
  segments_.clear();
  // Crossing point on edge (i, j), from its lower node id so that both triangles sharing the
  // edge get the same bits.
  auto crossing = [&](int i, int j) -> Eigen::Vector3d {
    if (i > j) std::swap(i, j);
    const Eigen::Vector3d a = x.row(i).transpose(), b = x.row(j).transpose();
    const double da = (a - pl.origin).dot(pl.normal), db = (b - pl.origin).dot(pl.normal);
    return a + da / (da - db) * (b - a) - pl.origin;
  };
  for (const auto& t : wall_) {
    // A node's side is a property of the node (on the plane counts as positive, as in
    // geom::triangle_plane_cut), so the triangles either side of a crossed edge both report it.
    std::array<bool, 3> below;
    for (std::size_t k = 0; k < 3; ++k) below[k] = (x.row(t[k]).transpose() - pl.origin).dot(pl.normal) < 0;
    if (below[0] == below[1] && below[1] == below[2]) continue;
    const std::size_t k = below[0] == below[1] ? 2 : (below[0] == below[2] ? 1 : 0);  // the lone node
    const int lone = t[k], prev = t[(k + 2) % 3], next = t[(k + 1) % 3];
    // Direction along normal x wall normal (right-hand normal of the consistently oriented
    // wall), so every lumen loop runs the same way round; decided from the winding rather than
    // from the cut's geometry, which is degenerate where a node lies on the plane.
    std::array<int, 2> from{lone, next}, to{prev, lone};
    if (below[k]) std::swap(from, to);
    const Eigen::Vector3d a = crossing(from[0], from[1]), b = crossing(to[0], to[1]);
    segments_.push_back({a.dot(pl.major_axis), a.dot(pl.minor_axis), b.dot(pl.major_axis), b.dot(pl.minor_axis),
                         edge_key(from[0], from[1]), edge_key(to[0], to[1])});
  }
}

void SectionMonitor::assemble_loops() {
  const int n = int(segments_.size());
  starts_.clear();
  for (int i = 0; i < n; ++i) starts_.emplace_back(segments_[std::size_t(i)].from, i);
  std::sort(starts_.begin(), starts_.end());
  next_.assign(std::size_t(n), -1);
  for (int i = 0; i < n; ++i) {
    const auto it = std::lower_bound(starts_.begin(), starts_.end(),
                                     std::make_pair(segments_[std::size_t(i)].to, std::numeric_limits<int>::min()));
    if (it != starts_.end() && it->first == segments_[std::size_t(i)].to) next_[std::size_t(i)] = it->second;
  }
  visited_.assign(std::size_t(n), 0);
  order_.clear();
  loops_.clear();
  for (int i = 0; i < n; ++i) {
    if (visited_[std::size_t(i)]) continue;
    const std::size_t begin = order_.size();
    bool closed = false;
    for (int c = i; c >= 0 && !visited_[std::size_t(c)]; c = next_[std::size_t(c)]) {
      visited_[std::size_t(c)] = 1;
      order_.push_back(c);
      closed = next_[std::size_t(c)] == i;
    }
    // An open chain (the wall's open rim, or a chain whose other part was walked from an
    // earlier start) encloses nothing: its shoelace sum would depend on the plane origin.
    if (closed) loops_.push_back({begin, order_.size()});
  }
}

int SectionMonitor::lumen(const geom::Points3& x, const geom::SectionPlane& pl) {
  cut(x, pl);
  assemble_loops();
  const double radius = reach_ * std::max(pl.semi_major, pl.semi_minor);
  int around = -1, largest = -1;
  double around_area = 0, largest_area = 0;
  for (std::size_t l = 0; l < loops_.size(); ++l) {
    double twice_area = 0, cs = 0, ct = 0;
    bool near = false, encloses = false;
    for (std::size_t k = loops_[l].begin; k < loops_[l].end; ++k) {
      const Segment& s = segments_[std::size_t(order_[k])];
      const double cross = s.s0 * s.t1 - s.s1 * s.t0;
      twice_area += cross;
      cs += (s.s0 + s.s1) * cross;
      ct += (s.t0 + s.t1) * cross;
      near = near || std::hypot(s.s0, s.t0) <= radius;
      // Crossing number of the ray t = 0, s > 0 from the origin (half-open in t).
      if ((s.t0 > 0) != (s.t1 > 0) && s.s0 + (0 - s.t0) / (s.t1 - s.t0) * (s.s1 - s.s0) > 0) encloses = !encloses;
    }
    if (!near) continue;
    const double area = 0.5 * std::abs(twice_area);
    // The innermost loop round the origin is the lumen (an enclosing one further out would be
    // the outside of another fold of wall).
    if (encloses && (around < 0 || area < around_area)) around = int(l), around_area = area;
    const bool centred = twice_area != 0 && std::hypot(cs, ct) / (3 * std::abs(twice_area)) <= radius;
    if (centred && area > largest_area) largest = int(l), largest_area = area;
  }
  return around >= 0 ? around : largest;
}

void SectionMonitor::measure(const geom::Points3& x, const FaceField& u, const MacInteraction& interaction,
                             std::vector<SectionMeasure>& out) {
  out.assign(planes_.size(), SectionMeasure{});
  for (std::size_t p = 0; p < planes_.size(); ++p) {
    const geom::SectionPlane& pl = planes_[p];
    // 1. The lumen loop in plane coordinates (s along major, t along minor), its segments
    // directed along normal x wall normal, so it runs the same way round as every other.
    const int l = lumen(x, pl);
    if (l < 0) continue;
    const Loop& loop = loops_[std::size_t(l)];
    double twice_area = 0, extent = 0;
    for (std::size_t k = loop.begin; k < loop.end; ++k) {
      const Segment& s = segments_[std::size_t(order_[k])];
      twice_area += s.s0 * s.t1 - s.s1 * s.t0;
      extent = std::max({extent, std::abs(s.s0), std::abs(s.t0)});
    }
    out[p].area = 0.5 * std::abs(twice_area);

    // 2. Velocity samples on a lattice inside the loop: per row t, the crossings of its
    // segments sorted along s; points between odd and even crossings are inside.
    const int half = int(std::ceil(extent / spacing_));
    Eigen::Index count = 0;
    samples_.resize((2 * half + 1) * (2 * half + 1), 3);
    for (int row = -half; row <= half; ++row) {
      const double tr = (row + 0.5 * (row >= 0 ? 1 : -1) * 1e-7) * spacing_;  // off the lattice line
      crossings_.clear();
      for (std::size_t k = loop.begin; k < loop.end; ++k) {
        const Segment& s = segments_[std::size_t(order_[k])];
        if ((s.t0 < tr) != (s.t1 < tr)) crossings_.push_back(s.s0 + (tr - s.t0) / (s.t1 - s.t0) * (s.s1 - s.s0));
      }
      std::sort(crossings_.begin(), crossings_.end());
      for (std::size_t c = 0; c + 1 < crossings_.size(); c += 2)
        for (int col = int(std::ceil(crossings_[c] / spacing_)); col * spacing_ <= crossings_[c + 1]; ++col)
          samples_.row(count++) = (pl.origin + col * spacing_ * pl.major_axis + tr * pl.minor_axis).transpose();
    }
    if (count == 0) continue;
    sample_u_.resize(count, 3);
    interaction.interpolate(u, samples_.topRows(count), sample_u_);
    const Eigen::VectorXd axial = sample_u_ * pl.normal;
    out[p].axial_mean = axial.mean();
    out[p].axial_min = axial.minCoeff();
    out[p].axial_max = axial.maxCoeff();
  }
}

}  // namespace gisim::solver
