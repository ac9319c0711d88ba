// Rayleigh-Taylor linear growth against the viscous dispersion relation for two
// semi-infinite fluids (Chandrasekhar 1961, ch. X): heavy fluid over light, single
// mode, small amplitude.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <vector>

#include "libsolver/run/simulation.hpp"
#include "support.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

// Determinant of the interface conditions for w ~ e^{ikx + nt}: lower fluid 1
// (w = A1 e^{kz} + B1 e^{q1 z}), upper fluid 2 (w = A2 e^{-kz} + B2 e^{-q2 z}),
// q_j^2 = k^2 + n/nu_j; continuity of w, dw/dz, tangential stress
// mu (D^2 + k^2) w, and the normal stress balance with the gravity jump.
double dispersion_determinant(double n, double k, double g, double r1, double m1, double r2, double m2) {
  const double q1 = std::sqrt(k * k + n * r1 / m1), q2 = std::sqrt(k * k + n * r2 / m2);
  Eigen::Matrix4d M;
  M << 1, 1, -1, -1, k, q1, k, q2, 2 * m1 * k * k, m1 * (q1 * q1 + k * k), -2 * m2 * k * k, -m2 * (q2 * q2 + k * k),
      r1 * n / k + 2 * m1 * k + (r1 - r2) * g / n, 2 * m1 * q1 + (r1 - r2) * g / n, r2 * n / k + 2 * m2 * k,
      2 * m2 * q2;
  return M.determinant();
}

// Positive growth rate n [1/s] by bisection below the inviscid rate.
double viscous_growth_rate(double k, double g, double r1, double m1, double r2, double m2) {
  const double inviscid = std::sqrt(g * k * (r2 - r1) / (r1 + r2));
  double lo = 1e-6 * inviscid, hi = inviscid * (1 + 1e-9);
  const double f_lo = dispersion_determinant(lo, k, g, r1, m1, r2, m2);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if ((dispersion_determinant(mid, k, g, r1, m1, r2, m2) > 0) == (f_lo > 0))
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

// First Fourier mode [m] of the interface height along x, from the zero crossing of
// phi in every column.
double interface_amplitude(const FlowSolver& s, double k) {
  const Grid& g = s.grid();
  const Field& phi = s.state().level_set;
  double sum = 0;
  for (int i = 0; i < g.n[0]; ++i) {
    for (int j = 0; j + 1 < g.n[2]; ++j) {
      const double a = phi[g.index(i, 0, j)], b = phi[g.index(i, 0, j + 1)];
      if ((a < 0) != (b < 0)) {
        const double z = g.position(i, 0, j, -1)[2] + g.h * a / (a - b);
        sum += z * std::cos(k * g.position(i, 0, j, -1)[0]);
        break;
      }
    }
  }
  return 2 * sum / g.n[0];
}

}  // namespace

TEST(RayleighTaylor, DispersionRelationReducesToInviscidLimit) {
  const double k = 2 * M_PI / 0.01, g = 9.81;
  const double n = viscous_growth_rate(k, g, 1000, 1e-9, 3000, 3e-9);
  EXPECT_NEAR(n, std::sqrt(0.5 * g * k), 1e-3 * n);
}

TEST(RayleighTaylor, SingleModeGrowsAtViscousLinearRate) {
  const double lambda = 0.01, k = 2 * M_PI / lambda, g = 9.81, nu = 5e-5;
  const double r_light = 1000, r_heavy = 3000;
  const int nx = 32;
  FlowParameters p;
  p.grid.n = {nx, 1, 2 * nx};
  p.grid.h = lambda / nx;
  p.grid.lower = {0, 0, -lambda};
  p.boundaries.side[0][0].kind = p.boundaries.side[0][1].kind = BoundaryKind::Periodic;
  p.boundaries.side[1][0].kind = p.boundaries.side[1][1].kind = BoundaryKind::FreeSlip;
  p.fluids[0] = {r_light, r_light * nu};  // inside (phi < 0): below
  p.fluids[1] = {r_heavy, r_heavy * nu};
  p.gravity = Eigen::Vector3d(0, 0, -g);
  p.reinit_interval = 0;
  p.interface_half_width_cells = 1.0;
  p.dt_max = 1.0;
  p.poisson_tolerance = 1e-10;
  Case c;
  c.flow = p;
  c.shape.type = Shape::Type::HalfSpace;
  c.shape.normal = Eigen::Vector3d::UnitZ();
  c.shape.amplitude = 1e-3 * lambda;
  c.shape.wavenumber = Eigen::Vector3d(k, 0, 0);
  FlowSolver solver(p);
  set_initial_state(c, solver);

  const double n_theory = viscous_growth_rate(k, g, r_light, r_light * nu, r_heavy, r_heavy * nu);
  const double n_inviscid = std::sqrt(g * k * (r_heavy - r_light) / (r_heavy + r_light));
  // a(t) = C+ e^{nt} + C- e^{-nt} gives a(t+tau) + a(t-tau) = 2 cosh(n tau) a(t)
  // exactly, whatever mix of the growing and decaying modes the start excites.
  const double tau = 1.0 / n_theory, t_mid = 2.5 / n_theory;
  std::vector<double> times = {t_mid - tau, t_mid, t_mid + tau}, amp;
  for (double t : times) {
    test::run_until(solver, t);
    amp.push_back(interface_amplitude(solver, k));
  }
  const double n_measured = std::acosh((amp[0] + amp[2]) / (2 * amp[1])) / tau;
  const double error = std::abs(n_measured - n_theory) / n_theory;
  std::printf(
      "Rayleigh-Taylor k=%.1f 1/m, nu=%.1e m^2/s: growth rate measured %.3f 1/s, viscous theory %.3f 1/s "
      "(inviscid %.3f), error %.2f%%, amplitude %.2e -> %.2e m\n",
      k, nu, n_measured, n_theory, n_inviscid, 100 * error, amp[0], amp[2]);
  EXPECT_LT(error, 0.05);
}
