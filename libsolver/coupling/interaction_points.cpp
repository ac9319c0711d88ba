#include "libsolver/coupling/interaction_points.hpp"

#include "libsolver/structure/structure_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gisim::solver {

Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> InteractionPoints::lattice(int n) {
  if (n < 1) throw std::invalid_argument("InteractionPoints::lattice: n must be >= 1");
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> out(n * n * n, 4);
  // Kuhn simplex of unit cube (i, j, k) for the fractional order given by perm: its centroid
  // has fractional coordinates 3/4, 1/2, 1/4 for the largest, middle, smallest coordinate.
  static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  int row = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j)
      for (int k = 0; k <= j; ++k)
        for (const auto& p : perms) {
          std::array<double, 3> frac{};
          frac[p[0]] = 0.75, frac[p[1]] = 0.5, frac[p[2]] = 0.25;
          // Inside {z <= y <= x}: where cube indices tie, the fractional order must agree.
          if (i == j && frac[0] < frac[1]) continue;
          if (j == k && frac[1] < frac[2]) continue;
          const double x = (i + frac[0]) / n, y = (j + frac[1]) / n, z = (k + frac[2]) / n;
          out.row(row++) << 1 - x, x - y, y - z, z;
        }
  if (row != n * n * n) throw std::logic_error("InteractionPoints::lattice: Kuhn tiling miscounted");
  return out;
}

InteractionPoints::InteractionPoints(const geom::Tets& tets, Eigen::Index node_count,
                                     const Eigen::VectorXd& reference_volumes)
    : tets_(tets), volume_(reference_volumes), node_count_(node_count) {
  const Eigen::Index m = tets_.rows();
  if (volume_.size() != m) throw std::invalid_argument("InteractionPoints: one reference volume per tet needed");
  if (m > 0 && (tets_.minCoeff() < 0 || tets_.maxCoeff() >= node_count))
    throw std::invalid_argument("InteractionPoints: tet node index out of range");
  tables_.resize(2);
  tables_[1] = lattice(1);
  order_.assign(static_cast<std::size_t>(m), 1);
  offset_.assign(static_cast<std::size_t>(m) + 1, 0);
  node_entry_offset_.assign(static_cast<std::size_t>(node_count) + 1, 0);
  for (Eigen::Index e = 0; e < m; ++e)
    for (int a = 0; a < 4; ++a) ++node_entry_offset_[tets_(e, a) + 1];
  for (Eigen::Index i = 0; i < node_count; ++i) node_entry_offset_[i + 1] += node_entry_offset_[i];
  node_entry_.resize(static_cast<std::size_t>(4 * m));
  std::vector<int> fill(node_entry_offset_.begin(), node_entry_offset_.end() - 1);
  for (Eigen::Index e = 0; e < m; ++e)
    for (int a = 0; a < 4; ++a) node_entry_[fill[tets_(e, a)]++] = static_cast<int>(4 * e + a);
  element_sum_.resize(static_cast<std::size_t>(12 * m));
}

void InteractionPoints::update(const geom::Points3& x, double h, double point_density) {
  if (x.rows() != node_count_) throw std::invalid_argument("InteractionPoints::update: x has the wrong number of rows");
  if (!(h > 0) || !(point_density > 0))
    throw std::invalid_argument("InteractionPoints::update: h and point_density must be positive");
  const Eigen::Index m = tets_.rows();
  int largest = 1;
  Eigen::Index bad = -1;
#pragma omp parallel for reduction(max : largest, bad) schedule(static) if (m >= kThreadedMinElements)
  for (Eigen::Index e = 0; e < m; ++e) {
    double longest = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) longest = std::max(longest, (x.row(tets_(e, a)) - x.row(tets_(e, b))).norm());
    const double want = std::ceil(point_density * longest / (2 * h));
    int n = 1;
    if (!(want <= kMaxSubdivision))
      bad = std::max(bad, e);
    else
      n = std::max(1, static_cast<int>(want));
    order_[static_cast<std::size_t>(e)] = n;
    largest = std::max(largest, n);
  }
  if (bad >= 0)
    throw std::runtime_error("InteractionPoints: element " + std::to_string(bad) + " needs more than " +
                             std::to_string(kMaxSubdivision) + " subdivisions per edge at h = " + std::to_string(h) +
                             " m (element far larger than the grid spacing, or non-finite positions)");
  for (int n = static_cast<int>(tables_.size()); n <= largest; ++n) tables_.push_back(lattice(n));
  for (Eigen::Index e = 0; e < m; ++e) {
    const Eigen::Index n = order_[static_cast<std::size_t>(e)];
    offset_[static_cast<std::size_t>(e) + 1] = offset_[static_cast<std::size_t>(e)] + n * n * n;
  }
  const Eigen::Index count = offset_.back();
  if (positions_.rows() != count) {
    positions_.resize(count, 3);
    weights_.resize(count);
  }
#pragma omp parallel for schedule(static) if (m >= kThreadedMinElements)
  for (Eigen::Index e = 0; e < m; ++e) {
    const auto& bary = table(order_[static_cast<std::size_t>(e)]);
    const double w = volume_(e) / static_cast<double>(bary.rows());
    const Eigen::Index first = offset_[static_cast<std::size_t>(e)];
    for (Eigen::Index l = 0; l < bary.rows(); ++l) {
      Eigen::RowVector3d p = Eigen::RowVector3d::Zero();
      for (int a = 0; a < 4; ++a) p += bary(l, a) * x.row(tets_(e, a));
      positions_.row(first + l) = p;
      weights_(first + l) = w;
    }
  }
}

void InteractionPoints::values_from_nodal(const geom::Points3& nodal, geom::Points3& at_points) const {
  if (nodal.rows() != node_count_)
    throw std::invalid_argument("values_from_nodal: nodal field has the wrong number of rows");
  const Eigen::Index m = tets_.rows();
  at_points.resize(count(), 3);
#pragma omp parallel for schedule(static) if (m >= kThreadedMinElements)
  for (Eigen::Index e = 0; e < m; ++e) {
    const auto& bary = table(order_[static_cast<std::size_t>(e)]);
    const Eigen::Index first = offset_[static_cast<std::size_t>(e)];
    for (Eigen::Index l = 0; l < bary.rows(); ++l) {
      Eigen::RowVector3d v = Eigen::RowVector3d::Zero();
      for (int a = 0; a < 4; ++a) v += bary(l, a) * nodal.row(tets_(e, a));
      at_points.row(first + l) = v;
    }
  }
}

void InteractionPoints::weighted_nodal_sums(const geom::Points3& at_points, geom::Points3& nodal) {
  if (at_points.rows() != count()) throw std::invalid_argument("weighted_nodal_sums: one row per point needed");
  const Eigen::Index m = tets_.rows();
#pragma omp parallel for schedule(static) if (m >= kThreadedMinElements)
  for (Eigen::Index e = 0; e < m; ++e) {
    const auto& bary = table(order_[static_cast<std::size_t>(e)]);
    const Eigen::Index first = offset_[static_cast<std::size_t>(e)];
    double* out = &element_sum_[static_cast<std::size_t>(12 * e)];
    for (int i = 0; i < 12; ++i) out[i] = 0;
    for (Eigen::Index l = 0; l < bary.rows(); ++l) {
      const double w = weights_(first + l);
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 3; ++c) out[3 * a + c] += w * bary(l, a) * at_points(first + l, c);
    }
  }
  nodal.resize(node_count_, 3);
#pragma omp parallel for schedule(static) if (m >= kThreadedMinElements)
  for (Eigen::Index i = 0; i < node_count_; ++i) {
    double s[3] = {0, 0, 0};
    for (int k = node_entry_offset_[i]; k < node_entry_offset_[i + 1]; ++k)
      for (int c = 0; c < 3; ++c) s[c] += element_sum_[static_cast<std::size_t>(3 * node_entry_[k] + c)];
    for (int c = 0; c < 3; ++c) nodal(i, c) = s[c];
  }
}

void InteractionPoints::point_forces_from_density(const geom::Points3& nodal_density, geom::Points3& forces) const {
  values_from_nodal(nodal_density, forces);
#pragma omp parallel for schedule(static) if (count() >= kThreadedMinElements)
  for (Eigen::Index q = 0; q < count(); ++q) forces.row(q) *= weights_(q);
}

}  // namespace gisim::solver
