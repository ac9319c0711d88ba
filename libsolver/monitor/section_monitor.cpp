#include "libsolver/monitor/section_monitor.hpp"

#include <Eigen/Geometry>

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
  for (const auto& t : wall_) {
    std::array<Eigen::Vector3d, 3> v;
    std::array<double, 3> d;
    for (std::size_t k = 0; k < 3; ++k) {
      v[k] = x.row(t[k]).transpose();
      d[k] = (v[k] - pl.origin).dot(pl.normal);
    }
    // Same crossing rule as geom::triangle_plane_cut (a vertex on the plane is on the positive
    // side), and the sign of d is a property of the node, so the two triangles on either side
    // of a crossed edge both report that edge.
    std::array<Eigen::Vector3d, 2> hit;
    std::array<std::uint64_t, 2> key{};
    int found = 0;
    for (std::size_t k = 0; k < 3 && found < 2; ++k) {
      const std::size_t j = (k + 1) % 3;
      if ((d[k] < 0) == (d[j] < 0)) continue;
      hit[std::size_t(found)] = v[k] + d[k] / (d[k] - d[j]) * (v[j] - v[k]);
      key[std::size_t(found++)] = edge_key(t[k], t[j]);
    }
    if (found != 2) continue;
    const Eigen::Vector3d wall_normal = (v[1] - v[0]).cross(v[2] - v[0]);
    if ((hit[1] - hit[0]).dot(pl.normal.cross(wall_normal)) < 0) {
      std::swap(hit[0], hit[1]);
      std::swap(key[0], key[1]);
    }
    const Eigen::Vector3d a = hit[0] - pl.origin, b = hit[1] - pl.origin;
    segments_.push_back(
        {a.dot(pl.major_axis), a.dot(pl.minor_axis), b.dot(pl.major_axis), b.dot(pl.minor_axis), key[0], key[1]});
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
