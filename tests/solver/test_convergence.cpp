// Second-order convergence in space and time: dt shrinks with h at fixed CFL, so the
// error ratio per halving of h measures the combined order (>= 3.5 means ~2nd order).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

using FaceFn = std::function<double(int, const std::array<double, 3>&)>;

// Periodic [0, 2pi]^2 in x-y; one cell in z between free-slip walls (exactly 2D).
FlowParameters planar_box(int n) {
  FlowParameters p = test::periodic_box(n, n, 1, 2 * M_PI / n);
  for (auto& s : p.boundaries.side[2]) s.kind = BoundaryKind::FreeSlip;
  p.cfl = 0.4;
  p.dt_max = 1.0;
  return p;
}

// Taylor-Green vortex: u = -cos x sin y e^{-2 nu t}, v = sin x cos y e^{-2 nu t}.
double taylor_green_error(int n) {
  const double nu = 0.05, t_end = 1.0;
  FlowParameters p = planar_box(n);
  p.fluids[0] = p.fluids[1] = FluidProperties{1.0, nu};
  FlowSolver solver(p);
  auto exact = [&](double t) -> FaceFn {
    const double decay = std::exp(-2 * nu * t);
    return [=](int c, const std::array<double, 3>& x) {
      if (c == 0) return -decay * std::cos(x[0]) * std::sin(x[1]);
      if (c == 1) return decay * std::sin(x[0]) * std::cos(x[1]);
      return 0.0;
    };
  };
  test::set_faces(p.grid, solver.state().velocity, exact(0));
  solver.apply_boundary_conditions();
  test::run_until(solver, t_end);
  return test::max_face_error(solver, exact(t_end));
}

// Variable-density, variable-viscosity manufactured solution. The level set
// phi = sin(x - sin t sin y) is transported exactly by u = (cos t sin y, 0, 0), and
// with a Heaviside half-width of 1 (> max |phi|) rho(phi), mu(phi) are smooth, so
// rho_t + u.grad rho = 0 holds exactly; p = sin x sin y sin t. The forcing f is
// the residual of the momentum equation for this (rho, u, p, mu).
double manufactured_error(int n, double rho_in, double rho_out, double mu_in, double mu_out) {
  const double t_end = 1.0, eps = 1.0;
  FlowParameters p = planar_box(n);
  p.fluids[0] = FluidProperties{rho_in, mu_in};
  p.fluids[1] = FluidProperties{rho_out, mu_out};
  p.interface_half_width_cells = eps / p.grid.h;
  FlowSolver solver(p);
  auto H = [&](double phi) { return smoothed_heaviside(phi, eps); };
  auto dH = [&](double phi) { return std::abs(phi) >= eps ? 0.0 : 0.5 / eps * (1 + std::cos(M_PI * phi / eps)); };
  auto exact = [](double t) -> FaceFn {
    return [=](int c, const std::array<double, 3>& x) { return c == 0 ? std::cos(t) * std::sin(x[1]) : 0.0; };
  };
  const FunctionForce force([&](double t, const FaceField&, FaceField& f) {
    const Grid& g = p.grid;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < g.n[2]; ++k)
        for (int j = 0; j <= g.n[1]; ++j)
          for (int i = 0; i <= g.n[0]; ++i) {
            const auto x = g.position(i, j, k, c);
            const double arg = x[0] - std::sin(t) * std::sin(x[1]);
            const double phi = std::sin(arg), phi_x = std::cos(arg),
                         phi_y = -std::cos(arg) * std::sin(t) * std::cos(x[1]);
            const double rho = rho_in + (rho_out - rho_in) * H(phi), mu = mu_in + (mu_out - mu_in) * H(phi);
            const double mu_x = (mu_out - mu_in) * dH(phi) * phi_x, mu_y = (mu_out - mu_in) * dH(phi) * phi_y;
            const double U_t = -std::sin(t) * std::sin(x[1]), U_y = std::cos(t) * std::cos(x[1]);
            const double U_yy = -std::cos(t) * std::sin(x[1]);
            double value = 0;
            if (c == 0) value = rho * U_t + std::cos(x[0]) * std::sin(x[1]) * std::sin(t) - (mu_y * U_y + mu * U_yy);
            if (c == 1) value = std::sin(x[0]) * std::cos(x[1]) * std::sin(t) - mu_x * U_y;
            f.c[c][g.index(i, j, k)] += value;
          }
  });
  solver.add_force_source(force);
  const Grid& g = p.grid;
  for (int k = -kGhost; k <= g.n[2] + kGhost; ++k)
    for (int j = -kGhost; j <= g.n[1] + kGhost; ++j)
      for (int i = -kGhost; i <= g.n[0] + kGhost; ++i)
        solver.state().level_set[g.index(i, j, k)] = std::sin(g.position(i, j, k, -1)[0]);
  test::set_faces(g, solver.state().velocity, exact(0));
  solver.apply_boundary_conditions();
  test::run_until(solver, t_end);
  return test::max_face_error(solver, exact(t_end));
}

void expect_second_order(const char* name, const std::function<double(int)>& error) {
  const double e16 = error(16), e32 = error(32), e64 = error(64);
  std::printf("%s max velocity error: n=16 %.3e, n=32 %.3e, n=64 %.3e; ratios %.2f %.2f\n", name, e16, e32, e64,
              e16 / e32, e32 / e64);
  EXPECT_GT(e32 / e64, 3.5) << name;
}

}  // namespace

TEST(Convergence, TaylorGreenVortexIsSecondOrder) { expect_second_order("Taylor-Green", taylor_green_error); }

TEST(Convergence, ManufacturedDensityRatio10IsSecondOrder) {
  expect_second_order("manufactured rho 1:10, mu 1:5",
                      [](int n) { return manufactured_error(n, 1.0, 10.0, 0.01, 0.05); });
}

TEST(Convergence, ManufacturedDensityRatio1000IsSecondOrder) {
  expect_second_order("manufactured rho 1:1000, mu 1:100",
                      [](int n) { return manufactured_error(n, 1.0, 1000.0, 0.01, 1.0); });
}
