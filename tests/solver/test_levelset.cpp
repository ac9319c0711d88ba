// Level-set transport (WENO5 + SSP-RK3) and reinitialisation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "libsolver/levelset/levelset.hpp"
#include "libsolver/levelset/shapes.hpp"
#include "support.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

Grid unit_box(int n) {
  Grid g;
  g.n = {n, n, n};
  g.h = 1.0 / n;
  return g;
}

Boundaries free_slip_box() {
  Boundaries bc;
  for (auto& d : bc.side)
    for (auto& s : d) s.kind = BoundaryKind::FreeSlip;
  return bc;
}

// Largest displacement [m] of the zero crossings along x-grid lines between phi_a and
// phi_b (crossings found by linear interpolation on the same edges).
double max_contour_shift(const Grid& g, const Field& a, const Field& b) {
  double worst = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i + 1 < g.n[0]; ++i) {
        const std::ptrdiff_t c = g.index(i, j, k), e = c + 1;
        if ((a[c] < 0) != (a[e] < 0) && (b[c] < 0) != (b[e] < 0)) {
          const double xa = a[c] / (a[c] - a[e]), xb = b[c] / (b[c] - b[e]);
          worst = std::max(worst, std::abs(xa - xb) * g.h);
        }
      }
  return worst;
}

}  // namespace

TEST(LevelSet, ReinitialisationKeepsContourAndRestoresDistance) {
  const Grid g = unit_box(48);
  const Boundaries bc = free_slip_box();
  Shape sphere;
  sphere.type = Shape::Type::Sphere;
  sphere.point = Eigen::Vector3d(0.52, 0.47, 0.5);
  sphere.radius = 0.3;
  Field exact, phi = make_field(g), work = make_field(g);
  sample_level_set(g, sphere, exact);
  // Same zero contour, |grad phi| from 0.5 to 2.5 (smooth positive factor, as in
  // Russo & Smereka 2000).
  for (int k = -kGhost; k <= g.n[2] + kGhost; ++k)
    for (int j = -kGhost; j <= g.n[1] + kGhost; ++j)
      for (int i = -kGhost; i <= g.n[0] + kGhost; ++i) {
        const auto x = g.position(i, j, k, -1);
        const std::ptrdiff_t c = g.index(i, j, k);
        phi[c] = exact[c] * (0.5 + 2 * x[0]);
      }
  const Field before = phi;
  reinitialise(g, bc, phi, work);
  const double shift = max_contour_shift(g, before, phi);
  const double input_error = max_contour_shift(g, exact, before), output_error = max_contour_shift(g, exact, phi);
  // Near cells keep slopes within 10% of 1 by design; beyond the 3h kept band the
  // sweep must give distances.
  double dist_err = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::ptrdiff_t c = g.index(i, j, k);
        if (std::abs(exact[c]) > 4 * g.h && std::abs(exact[c]) < 8 * g.h)
          dist_err = std::max(dist_err, std::abs(phi[c] - exact[c]));
      }
  std::printf(
      "reinitialisation: max zero-contour shift %.4f h (crossings vs exact sphere: before %.4f h, after %.4f h), "
      "max distance error at 4h..8h %.3f h\n",
      shift / g.h, input_error / g.h, output_error / g.h, dist_err / g.h);
  EXPECT_LT(shift, 0.1 * g.h);
  EXPECT_LT(dist_err, 0.5 * g.h);
}

TEST(LevelSet, ReinitialisationOfADistanceFunctionIsIdempotent) {
  const Grid g = unit_box(64);
  const Boundaries bc = free_slip_box();
  Shape capsule;  // paper eqs. 9-10
  capsule.type = Shape::Type::Capsule;
  capsule.point = Eigen::Vector3d(0.3, 0.5, 0.5);
  capsule.point2 = Eigen::Vector3d(0.7, 0.5, 0.5);
  capsule.radius = 0.15;
  Field phi, work = make_field(g);
  sample_level_set(g, capsule, phi);
  const double eps = 1.5 * g.h;
  reinitialise(g, bc, phi, work);
  const Field once = phi;
  const double v1 = phase_measures(g, phi, eps)[0].volume;
  for (int r = 0; r < 5; ++r) reinitialise(g, bc, phi, work);
  const double v6 = phase_measures(g, phi, eps)[0].volume;
  const double exact = M_PI * 0.15 * 0.15 * 0.4 + 4.0 / 3.0 * M_PI * std::pow(0.15, 3);
  std::printf("capsule: volume %.6f (exact %.6f), change over 5 more reinitialisations %.2e, contour shift %.2e h\n",
              v1, exact, (v6 - v1) / v1, max_contour_shift(g, once, phi) / g.h);
  EXPECT_EQ(max_contour_shift(g, once, phi), 0.0);
  EXPECT_NEAR(v6, v1, 1e-12 * v1);
  EXPECT_NEAR(v1, exact, 0.01 * exact);
}

TEST(LevelSet, SphereRotatedOneRevolutionReturns) {
  const int n = 64;
  const Grid g = unit_box(n);
  const Boundaries bc = free_slip_box();
  Shape sphere;
  sphere.type = Shape::Type::Sphere;
  sphere.point = Eigen::Vector3d(0.5, 0.75, 0.5);
  sphere.radius = 0.15;
  const double omega = 2 * M_PI, period = 1.0;  // rigid rotation about the z axis through the centre
  FaceField u;
  u.resize(g);
  test::set_faces(g, u, [&](int c, const std::array<double, 3>& x) {
    return c == 0 ? -omega * (x[1] - 0.5) : (c == 1 ? omega * (x[0] - 0.5) : 0.0);
  });
  Field phi, phi0 = make_field(g), rhs = make_field(g), work = make_field(g);
  sample_level_set(g, sphere, phi);
  const Field initial = phi;
  const double eps = 1.5 * g.h;
  const double volume0 = phase_measures(g, phi, eps)[0].volume;
  const int steps = int(std::ceil(period / (0.9 * g.h / (2 * omega * 0.5))));
  const double dt = period / steps;
  const double alpha[3] = {0.0, 0.75, 1.0 / 3.0};
  for (int s = 1; s <= steps; ++s) {
    phi0 = phi;
    for (int stage = 0; stage < 3; ++stage) {
      level_set_advection_rhs(g, u, phi, 12 * g.h, rhs);
      for (std::size_t i = 0; i < phi.size(); ++i)
        phi[i] = alpha[stage] * phi0[i] + (1 - alpha[stage]) * (phi[i] + dt * rhs[i]);
      fill_cell_ghosts(g, bc, phi);
    }
    if (s % 10 == 0) reinitialise(g, bc, phi, work, 15 * g.h);
  }
  const double volume1 = phase_measures(g, phi, eps)[0].volume;
  double mismatch = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::ptrdiff_t c = g.index(i, j, k);
        mismatch += std::abs(smoothed_heaviside(phi[c], eps) - smoothed_heaviside(initial[c], eps)) * g.cell_volume();
      }
  const double volume_change = (volume1 - volume0) / volume0, shape_error = mismatch / volume0;
  std::printf(
      "sphere R=%.2f (%.1f cells), %d steps: volume change %.3f%%, shape error |H1-H0| volume / V = %.3f%%, "
      "exact volume %.5f vs initial %.5f\n",
      sphere.radius, sphere.radius / g.h, steps, 100 * volume_change, 100 * shape_error,
      4.0 / 3.0 * M_PI * std::pow(sphere.radius, 3), volume0);
  EXPECT_LT(std::abs(volume_change), 0.01);
  EXPECT_LT(shape_error, 0.05);
}
