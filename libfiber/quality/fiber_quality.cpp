#include "libfiber/quality/fiber_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gisim::fiber {

namespace {
double degrees(double radians) { return radians * 180.0 / M_PI; }
double angle_abs_cos(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return degrees(std::acos(std::min(1.0, std::abs(a.dot(b)))));
}
}  // namespace

AngleStats angle_stats(std::vector<double> angles) {
  AngleStats s;
  s.count = static_cast<long>(angles.size());
  if (angles.empty()) return s;
  s.mean = std::accumulate(angles.begin(), angles.end(), 0.0) / static_cast<double>(angles.size());
  s.max = *std::max_element(angles.begin(), angles.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(angles.size()))) - 1;
  std::nth_element(angles.begin(), angles.begin() + static_cast<long>(k), angles.end());
  s.p95 = angles[k];
  return s;
}

std::vector<LayerQuality> layer_quality(const geom::TetMesh& mesh, const std::vector<FiberKind>& layer_kinds,
                                        const geom::Points3& fibers, const geom::Points3& axes,
                                        const geom::Points3& wall_normals, const FaceNeighbours& neighbours) {
  const std::size_t layers = mesh.region_names.size();
  const long m = mesh.tets.rows();
  std::vector<LayerQuality> out(layers);
  for (std::size_t r = 0; r < layers; ++r) {
    out[r].name = mesh.region_names[r];
    out[r].kind = layer_kinds[r];
  }
  // The angles of every element in parallel (NaN where a figure does not apply), then gathered
  // per layer; the acos calls are the cost.
  const double none = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor> angle(m, 7);  // axis, in-wall, wall, 4 neighbours
  angle.setConstant(none);
  Eigen::VectorXd unit_error = Eigen::VectorXd::Constant(m, none);
#pragma omp parallel for schedule(static)
  for (long e = 0; e < m; ++e) {
    const int r = mesh.tet_region(e);
    const FiberKind kind = layer_kinds[static_cast<std::size_t>(r)];
    const Eigen::Vector3d f = fibers.row(e).transpose();
    if (kind == FiberKind::none || f.norm() <= 0.5) continue;
    unit_error(e) = std::abs(f.norm() - 1.0);
    const Eigen::Vector3d fu = f.normalized();
    const Eigen::Vector3d a = axes.row(e).transpose();
    const double to_axis = angle_abs_cos(fu, a);
    angle(e, 0) = kind == FiberKind::circular ? std::abs(90.0 - to_axis) : to_axis;
    const Eigen::Vector3d n = wall_normals.row(e).transpose();
    if (n.norm() > 0.5) {
      angle(e, 2) = std::abs(90.0 - angle_abs_cos(fu, n));
      const Eigen::Vector3d in_wall = a - a.dot(n) * n;
      if (kind == FiberKind::longitudinal && in_wall.norm() > 1e-6)
        angle(e, 1) = angle_abs_cos(fu, in_wall.normalized());
    }
    for (int k = 0; k < 4; ++k) {
      const int g = neighbours(e, k);
      if (g <= e || mesh.tet_region(g) != r) continue;  // each face pair once, within the layer
      const Eigen::Vector3d fg = fibers.row(g).transpose();
      if (fg.norm() > 0.5) angle(e, 3 + k) = angle_abs_cos(fu, fg.normalized());
    }
  }
  std::vector<std::vector<double>> axis(layers), axis_in_wall(layers), wall(layers), neighbour(layers);
  for (long e = 0; e < m; ++e) {
    const std::size_t r = static_cast<std::size_t>(mesh.tet_region(e));
    LayerQuality& q = out[r];
    ++q.elements;
    if (std::isnan(unit_error(e))) continue;
    ++q.with_fiber;
    q.unit_error_max = std::max(q.unit_error_max, unit_error(e));
    axis[r].push_back(angle(e, 0));
    if (!std::isnan(angle(e, 1))) axis_in_wall[r].push_back(angle(e, 1));
    if (!std::isnan(angle(e, 2))) wall[r].push_back(angle(e, 2));
    for (int k = 3; k < 7; ++k)
      if (!std::isnan(angle(e, k))) neighbour[r].push_back(angle(e, k));
  }
  for (std::size_t r = 0; r < layers; ++r) {
    out[r].axis_deviation = angle_stats(std::move(axis[r]));
    out[r].axis_in_wall_angle = angle_stats(std::move(axis_in_wall[r]));
    out[r].wall_normal_deviation = angle_stats(std::move(wall[r]));
    out[r].neighbour_angle = angle_stats(std::move(neighbour[r]));
  }
  return out;
}

}  // namespace gisim::fiber
