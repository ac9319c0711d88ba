#include "libsolver/coupling/mac_interaction.hpp"

#include <limits>
#include <sstream>
#include <stdexcept>

namespace gisim::solver {

namespace {

using Weights = std::array<double, kMaxKernelWidth>;

/// The 1-D stencils of a point along each direction d, for the two staggerings a face
/// component sees: [0] cell-centred (d != c, node i at lower + h (i + 1/2)) and [1] on the faces
/// normal to d (d == c, node i at lower + h i). Six 1-D stencils serve all three components.
struct PointStencils {
  int first[2][3];
  Weights w[2][3];
};

/// The stencil of face component c: staggered (the "1" stencil) along axis c, cell-centred
/// (the "0" stencil) along the other two.
struct ComponentStencil {
  const Weights* w[3];
  int first[3];
};

inline ComponentStencil component_stencil(const PointStencils& st, int c) {
  ComponentStencil cs;
  for (int d = 0; d < 3; ++d) {
    const int v = d == c ? 1 : 0;
    cs.w[d] = &st.w[v][d];
    cs.first[d] = st.first[v][d];
  }
  return cs;
}

inline void point_stencils(const Grid& g, DeltaKernel kernel, double x, double y, double z, PointStencils& s) {
  const double p[3] = {x, y, z};
  for (int d = 0; d < 3; ++d) {
    const double t = (p[d] - g.lower[d]) / g.h;
    s.first[0][d] = kernel_stencil(kernel, t - 0.5, s.w[0][d]);
    s.first[1][d] = kernel_stencil(kernel, t, s.w[1][d]);
  }
}

}  // namespace

void fold_periodic_ghosts(const Grid& grid, const Boundaries& bc, FaceField& f) {
  for (int d = 0; d < 3; ++d) {
    if (!bc.periodic(d)) continue;
    const int n = grid.n[d], a = (d + 1) % 3, b = (d + 2) % 3;
    const std::ptrdiff_t s = grid.stride(d);
    for (auto& field : f.c)
      for (int jb = -kGhost; jb <= grid.n[b] + kGhost; ++jb)
        for (int ja = -kGhost; ja <= grid.n[a] + kGhost; ++ja) {
          std::array<int, 3> idx{};
          idx[a] = ja;
          idx[b] = jb;
          double* line = field.data() + grid.index(idx[0], idx[1], idx[2]);  // line[m * s]: index m along d
          for (int m = -kGhost; m <= n + kGhost; ++m) {
            if (m >= 0 && m < n) continue;
            line[(((m % n) + n) % n) * s] += line[m * s];
            line[m * s] = 0;
          }
        }
  }
}

MacInteraction::MacInteraction(const Grid& grid, DeltaKernel kernel) : grid_(grid), kernel_(kernel) {
  if (!(grid.h > 0) || grid.n[0] < 1 || grid.n[1] < 1 || grid.n[2] < 1)
    throw std::invalid_argument("MacInteraction: grid needs h > 0 and at least one cell per direction");
  for (int d = 1; d < 3; ++d)
    if (grid.n[d] > grid.n[slab_axis_]) slab_axis_ = d;
  slab_width_ = kernel_width(kernel) + 2;
  slab_count_ = (grid.n[slab_axis_] + 2 * kGhost + 2) / slab_width_ + 1;
}

Eigen::Index MacInteraction::first_point_outside(const geom::Points3& X) const {
  const int width = kernel_width(kernel_);
  Eigen::Index first = std::numeric_limits<Eigen::Index>::max();
#pragma omp parallel for reduction(min : first) schedule(static) if (X.rows() > 4096)
  for (Eigen::Index q = 0; q < X.rows(); ++q) {
    bool inside = X.row(q).allFinite();
    if (inside) {
      PointStencils st;
      point_stencils(grid_, kernel_, X(q, 0), X(q, 1), X(q, 2), st);
      for (int v = 0; v < 2; ++v)
        for (int d = 0; d < 3; ++d)
          inside = inside && st.first[v][d] >= -kGhost && st.first[v][d] + width - 1 <= grid_.n[d] + kGhost;
    }
    if (!inside && q < first) first = q;
  }
  return first == std::numeric_limits<Eigen::Index>::max() ? -1 : first;
}

void MacInteraction::throw_outside(const geom::Points3& X, Eigen::Index q) const {
  std::ostringstream msg;
  msg << "IB interaction: point " << q << " at (" << X(q, 0) << ", " << X(q, 1) << ", " << X(q, 2) << ") m has a "
      << to_string(kernel_) << " stencil outside the grid's stored faces (keep the structure "
      << "at least " << kernel_width(kernel_) / 2 << " cells inside the domain)";
  throw std::runtime_error(msg.str());
}

void MacInteraction::interpolate(const FaceField& u, const geom::Points3& X, geom::Points3& U) const {
  const Eigen::Index q_bad = first_point_outside(X);
  if (q_bad >= 0) throw_outside(X, q_bad);
  const int width = kernel_width(kernel_);
  U.resize(X.rows(), 3);
#pragma omp parallel for schedule(static) if (X.rows() > 4096)
  for (Eigen::Index q = 0; q < X.rows(); ++q) {
    PointStencils st;
    point_stencils(grid_, kernel_, X(q, 0), X(q, 1), X(q, 2), st);
    for (int c = 0; c < 3; ++c) {
      const ComponentStencil cs = component_stencil(st, c);
      const Weights* const* w = cs.w;
      const int* i0 = cs.first;
      const double* field = u.c[c].data();
      double sum = 0;
      for (int p = 0; p < width; ++p)
        for (int n = 0; n < width; ++n) {
          const double wpn = (*w[2])[p] * (*w[1])[n];
          const double* row = field + grid_.index(i0[0], i0[1] + n, i0[2] + p);
          for (int m = 0; m < width; ++m) sum += wpn * (*w[0])[m] * row[m];
        }
      U(q, c) = sum;
    }
  }
}

void MacInteraction::spread(const geom::Points3& X, const geom::Points3& F, FaceField& f) {
  if (F.rows() != X.rows()) throw std::invalid_argument("MacInteraction::spread: X and F need the same number of rows");
  for (int c = 0; c < 3; ++c)
    if (f.c[c].size() != grid_.size())
      throw std::invalid_argument("MacInteraction::spread: f does not have the grid's shape");
  const Eigen::Index q_bad = first_point_outside(X);
  if (q_bad >= 0) throw_outside(X, q_bad);

  // Counting sort of the points into slabs along the longest axis.
  const Eigen::Index count = X.rows();
  slab_start_.assign(static_cast<std::size_t>(slab_count_) + 1, 0);
  slab_points_.resize(static_cast<std::size_t>(count));
  auto slab_of = [&](Eigen::Index q) {
    const double s = (X(q, slab_axis_) - grid_.lower[slab_axis_]) / grid_.h + kGhost + 1;
    return std::min(slab_count_ - 1, std::max(0, static_cast<int>(s) / slab_width_));
  };
  for (Eigen::Index q = 0; q < count; ++q) ++slab_start_[static_cast<std::size_t>(slab_of(q)) + 1];
  for (int s = 0; s < slab_count_; ++s) slab_start_[s + 1] += slab_start_[s];
  slab_fill_.assign(slab_start_.begin(), slab_start_.end() - 1);
  for (Eigen::Index q = 0; q < count; ++q)
    slab_points_[static_cast<std::size_t>(slab_fill_[slab_of(q)]++)] = static_cast<int>(q);

  const int width = kernel_width(kernel_);
  const double inv_volume = 1 / grid_.cell_volume();
  for (int parity = 0; parity < 2; ++parity) {
#pragma omp parallel for schedule(dynamic, 1) if (count > 4096)
    for (int s = parity; s < slab_count_; s += 2) {
      for (int k = slab_start_[s]; k < slab_start_[s + 1]; ++k) {
        const Eigen::Index q = slab_points_[static_cast<std::size_t>(k)];
        PointStencils st;
        point_stencils(grid_, kernel_, X(q, 0), X(q, 1), X(q, 2), st);
        for (int c = 0; c < 3; ++c) {
          const ComponentStencil cs = component_stencil(st, c);
          const Weights* const* w = cs.w;
          const int* i0 = cs.first;
          const double value = F(q, c) * inv_volume;
          double* field = f.c[c].data();
          for (int p = 0; p < width; ++p)
            for (int n = 0; n < width; ++n) {
              const double wpn = value * (*w[2])[p] * (*w[1])[n];
              double* row = field + grid_.index(i0[0], i0[1] + n, i0[2] + p);
              for (int m = 0; m < width; ++m) row[m] += wpn * (*w[0])[m];
            }
        }
      }
    }
  }
}

}  // namespace gisim::solver
