#include "libsolver/monitor/section_monitor.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace gisim::solver {

SectionMonitor::SectionMonitor(std::vector<geom::SectionPlane> planes, std::vector<std::array<int, 3>> wall,
                               const geom::Points3& reference, double h, double reach)
    : wall_(std::move(wall)), spacing_(0.5 * h), reach_(reach) {
  for (const geom::SectionPlane& p : planes) {
    cut(reference, p);
    if (!segments_.empty()) planes_.push_back(p);
  }
}

void SectionMonitor::cut(const geom::Points3& x, const geom::SectionPlane& pl) {
  const double radius = reach_ * std::max(pl.semi_major, pl.semi_minor);
  segments_.clear();
  std::array<Eigen::Vector3d, 2> piece;
  for (const auto& t : wall_) {
    const Eigen::Vector3d v0 = x.row(t[0]).transpose(), v1 = x.row(t[1]).transpose(), v2 = x.row(t[2]).transpose();
    if (!geom::triangle_plane_cut(v0, v1, v2, pl.origin, pl.normal, piece)) continue;
    const Eigen::Vector3d mid = 0.5 * (piece[0] + piece[1]) - pl.origin;
    if (mid.norm() > radius) continue;
    const Eigen::Vector3d wall_normal = (v1 - v0).cross(v2 - v0);
    if ((piece[1] - piece[0]).dot(pl.normal.cross(wall_normal)) < 0) std::swap(piece[0], piece[1]);
    const Eigen::Vector3d a = piece[0] - pl.origin, b = piece[1] - pl.origin;
    segments_.push_back({a.dot(pl.major_axis), a.dot(pl.minor_axis), b.dot(pl.major_axis), b.dot(pl.minor_axis)});
  }
}

void SectionMonitor::measure(const geom::Points3& x, const FaceField& u, const MacInteraction& interaction,
                             std::vector<SectionMeasure>& out) {
  out.assign(planes_.size(), SectionMeasure{});
  for (std::size_t p = 0; p < planes_.size(); ++p) {
    const geom::SectionPlane& pl = planes_[p];
    const double radius = reach_ * std::max(pl.semi_major, pl.semi_minor);
    // 1. Cut the wall: segments in plane coordinates (s along major, t along minor), each
    // directed along normal x wall normal so that every lumen loop runs the same way round.
    cut(x, pl);
    if (segments_.empty()) continue;
    double twice_area = 0;
    for (const auto& s : segments_) twice_area += s[0] * s[3] - s[2] * s[1];
    out[p].area = 0.5 * std::abs(twice_area);

    // 2. Velocity samples on a lattice inside the lumen: per row t, the crossings of the
    // segments sorted along s; points between odd and even crossings are inside.
    const int half = int(std::ceil(radius / spacing_));
    Eigen::Index count = 0;
    samples_.resize((2 * half + 1) * (2 * half + 1), 3);
    for (int row = -half; row <= half; ++row) {
      const double tr = (row + 0.5 * (row >= 0 ? 1 : -1) * 1e-7) * spacing_;  // off the lattice line
      crossings_.clear();
      for (const auto& s : segments_)
        if ((s[1] < tr) != (s[3] < tr)) crossings_.push_back(s[0] + (tr - s[1]) / (s[3] - s[1]) * (s[2] - s[0]));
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
