// The pressure Poisson solve on boxes with periodic faces: thin quasi-2D slabs (periodic in
// the thin direction, 4, 8 and 16 cells) and a box periodic in two directions, at density
// ratios 1, 10 and 1000 across a sphere. Each solve must reach its tolerance in few PCG
// iterations, and the residual is recomputed here from our own 7-point stencil (periodic
// wraps included), so a solver that reports convergence it did not reach fails too.
#include <gtest/gtest.h>

#include <cmath>

#include "libsolver/pressure/poisson.hpp"

using namespace gisim::solver;

namespace {

struct Slab {
  int n[3];
  bool periodic[3];
};

// ||div(beta grad q) - (rhs - mean rhs)||_2 / ||rhs - mean rhs||_2 over the cells, walls
// as zero-flux faces.
double independent_relative_residual(const Grid& g, const Boundaries& bc, const FaceField& beta, const Field& rhs,
                                     const Field& q) {
  double mean = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) mean += rhs[g.index(i, j, k)];
  mean /= double(g.cell_count());
  double r2 = 0, b2 = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::ptrdiff_t c = g.index(i, j, k);
        double lap = 0;
        for (int d = 0; d < 3; ++d)
          for (int side = 0; side < 2; ++side) {
            int nb[3] = {i, j, k};
            nb[d] += side == 0 ? -1 : 1;
            const bool outside = nb[d] < 0 || nb[d] >= g.n[d];
            if (outside && !bc.periodic(d)) continue;
            nb[d] = (nb[d] + g.n[d]) % g.n[d];
            const double w = beta.c[d][side == 0 ? c : c + g.stride(d)] / (g.h * g.h);
            lap += w * (q[g.index(nb[0], nb[1], nb[2])] - q[c]);
          }
        const double b = rhs[c] - mean;
        r2 += (lap - b) * (lap - b);
        b2 += b * b;
      }
  return std::sqrt(r2 / b2);
}

void solve_and_check(const Slab& slab, double density_ratio) {
  Grid g;
  g.n = {slab.n[0], slab.n[1], slab.n[2]};
  g.h = 1e-3;
  Boundaries bc;
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s) bc.side[d][s].kind = slab.periodic[d] ? BoundaryKind::Periodic : BoundaryKind::NoSlip;
  // beta = 1/rho, heavy sphere of radius 0.3 L in light fluid; faces beyond the walls too.
  FaceField beta;
  beta.resize(g);
  const double centre[3] = {0.5 * g.n[0] * g.h, 0.5 * g.n[1] * g.h, 0.4 * g.n[2] * g.h};
  const double radius = 0.3 * g.n[0] * g.h;
  for (int d = 0; d < 3; ++d)
    for (int k = -kGhost; k <= g.n[2] + kGhost; ++k)
      for (int j = -kGhost; j <= g.n[1] + kGhost; ++j)
        for (int i = -kGhost; i <= g.n[0] + kGhost; ++i) {
          const auto x = g.position(i, j, k, d);
          const double r2 = std::pow(x[0] - centre[0], 2) + std::pow(x[2] - centre[2], 2);
          beta.c[d][g.index(i, j, k)] = r2 < radius * radius ? 1.0 / (1000.0 * density_ratio) : 1.0 / 1000.0;
        }
  Field rhs = make_field(g), q = make_field(g);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i)
        rhs[g.index(i, j, k)] =
            std::sin(0.7 * i + 0.3 * j) * std::cos(0.45 * k) + 0.1 * std::sin(1.3 * j + 0.2 * i * k);
  PoissonSolver solver(g, bc);
  const double tolerance = 1e-9;
  const PoissonStats stats = solver.solve(beta, rhs, q, tolerance, 200);
  SCOPED_TRACE("box " + std::to_string(g.n[0]) + "x" + std::to_string(g.n[1]) + "x" + std::to_string(g.n[2]) +
               ", density ratio " + std::to_string(density_ratio));
  EXPECT_LE(stats.relative_residual, tolerance);
  EXPECT_LT(stats.iterations, 40);  // free-slip boxes of these sizes take 10-15
  EXPECT_LT(independent_relative_residual(g, bc, beta, rhs, q), 1e-7);
}

}  // namespace

TEST(PeriodicPressure, ThinSlabsPeriodicInTheThinDirectionConverge) {
  for (int thin : {4, 8, 16})
    for (double ratio : {1.0, 10.0, 1000.0}) solve_and_check(Slab{{32, thin, 32}, {false, true, false}}, ratio);
}

TEST(PeriodicPressure, BoxPeriodicInTwoDirectionsConverges) {
  for (double ratio : {1.0, 1000.0}) solve_and_check(Slab{{16, 8, 24}, {true, true, false}}, ratio);
}

TEST(PeriodicPressure, WallBoundedBoxStillConverges) {
  for (double ratio : {1.0, 1000.0}) solve_and_check(Slab{{16, 8, 24}, {false, false, false}}, ratio);
}
