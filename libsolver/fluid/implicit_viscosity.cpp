#include "libsolver/fluid/implicit_viscosity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "libsolver/fluid/viscous.hpp"

namespace gisim::solver {

namespace {

struct SumAndMax {
  double sum = 0, max = 0;
};

// Over the unknown faces of every component: sum of body(c, f).first and max of .second.
template <class Body>
SumAndMax reduce_unknown_faces(const Grid& g, const std::array<FaceBox, 3>& unknowns, Body&& body) {
  double sum = 0, max = 0;
  for (int c = 0; c < 3; ++c) {
    const FaceBox& b = unknowns[c];
#pragma omp parallel for schedule(static) reduction(+ : sum) reduction(max : max) if (g.threaded())
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j) {
        std::ptrdiff_t f = g.index(b.lo[0], j, k);
        for (int i = b.lo[0]; i < b.hi[0]; ++i, ++f) {
          const auto [s, m] = body(c, f);
          sum += s;
          max = std::max(max, m);
        }
      }
  }
  return {sum, max};
}

}  // namespace

ImplicitViscousSolver::ImplicitViscousSolver(const Grid& grid, const Boundaries& bc,
                                             const std::array<FaceBox, 3>& unknowns)
    : grid_(grid), bc_(bc), homogeneous_bc_(bc), unknowns_(unknowns) {
  for (auto& direction : homogeneous_bc_.side)
    for (BoundaryFace& face : direction) face.velocity = {0, 0, 0};
  for (FaceField* f : {&diagonal_, &residual_, &preconditioned_, &direction_, &product_}) f->resize(grid);
}

void ImplicitViscousSolver::apply(const FaceField& rho, const Field& mu, double c, const FaceField& x,
                                  FaceField& out) const {
  for_each_viscous_force(grid_, unknowns_, x, mu, [&](int d, std::ptrdiff_t f, double stress) {
    out.c[d][f] = rho.c[d][f] * x.c[d][f] - c * stress;
  });
}

ViscousSolveStats ImplicitViscousSolver::solve(const FaceField& rho, const Field& mu, double c, const FaceField& b,
                                               FaceField& u, double tolerance, int max_iterations) {
  const Grid& g = grid_;
  const double coefficient = c / (g.h * g.h);
  // The operator's diagonal: rho + c (2 mu_above + 2 mu_below + the four edge means) / h^2
  // (walls add a little more through their ghosts; a preconditioner need not be exact).
  auto cell_mu = [&](std::ptrdiff_t cell) { return mu[cell]; };
  for (int d = 0; d < 3; ++d) {
    double* diag = diagonal_.c[d].data();
    const double* r = rho.c[d].data();
    for_each_face(g, unknowns_[d], [&](int, int, int, std::ptrdiff_t f) {
      diag[f] = r[f] + coefficient * viscous_diagonal(g, d, f, cell_mu);
    });
  }

  fill_velocity_ghosts(g, bc_, u);
  apply(rho, mu, c, u, product_);
  const SumAndMax rhs = reduce_unknown_faces(g, unknowns_, [&](int d, std::ptrdiff_t f) {
    return std::pair{0.0, std::abs(b.c[d][f]) / diagonal_.c[d][f]};
  });
  auto update_preconditioned = [&](int d, std::ptrdiff_t f) {
    const double z = residual_.c[d][f] / diagonal_.c[d][f];
    preconditioned_.c[d][f] = z;
    return std::pair{residual_.c[d][f] * z, std::abs(z)};
  };
  SumAndMax rz = reduce_unknown_faces(g, unknowns_, [&](int d, std::ptrdiff_t f) {
    residual_.c[d][f] = b.c[d][f] - product_.c[d][f];
    return update_preconditioned(d, f);
  });
  // A zero right-hand side has the zero solution: measure against 1 m/s then.
  const double scale = rhs.max > 0 ? rhs.max : 1.0;
  ViscousSolveStats stats;
  stats.relative_residual = rz.max / scale;
  for (int d = 0; d < 3; ++d) direction_.c[d] = preconditioned_.c[d];
  while (stats.relative_residual > tolerance && stats.iterations < max_iterations) {
    fill_velocity_ghosts(g, homogeneous_bc_, direction_);
    apply(rho, mu, c, direction_, product_);
    const double curvature = reduce_unknown_faces(g, unknowns_, [&](int d, std::ptrdiff_t f) {
                               return std::pair{direction_.c[d][f] * product_.c[d][f], 0.0};
                             }).sum;
    if (!(curvature > 0))
      throw std::runtime_error("implicit viscous solve: p.Ap = " + std::to_string(curvature) + " at iteration " +
                               std::to_string(stats.iterations) +
                               ": the operator is not positive definite (a face density <= 0?)");
    const double alpha = rz.sum / curvature;
    const SumAndMax next = reduce_unknown_faces(g, unknowns_, [&](int d, std::ptrdiff_t f) {
      u.c[d][f] += alpha * direction_.c[d][f];
      residual_.c[d][f] -= alpha * product_.c[d][f];
      return update_preconditioned(d, f);
    });
    ++stats.iterations;
    stats.relative_residual = next.max / scale;
    const double beta = next.sum / rz.sum;
    rz = next;
    for (int d = 0; d < 3; ++d) {
      double* p = direction_.c[d].data();
      const double* z = preconditioned_.c[d].data();
      for_each_face(g, unknowns_[d], [&](int, int, int, std::ptrdiff_t f) { p[f] = z[f] + beta * p[f]; });
    }
  }
  fill_velocity_ghosts(g, bc_, u);
  return stats;
}

}  // namespace gisim::solver
