// The implicit viscous step (fluid/implicit_viscosity.hpp): its time order on an exact decaying
// shear mode, the coupled solve's residual with variable viscosity, and a creeping-flow drop
// reaching the same terminal velocity as the explicit scheme in far fewer steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "libsolver/fluid/viscous.hpp"
#include "support.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

// u_x = sin(k y) in a periodic box decays as exp(lambda nu t) with the MAC grid's eigenvalue
// lambda = -(4 / h^2) sin^2(k h / 2) (the semi-discrete solution); u . grad u = 0 and
// div u = 0, so advection and projection leave it alone and only the viscous step acts.
struct ShearDecay {
  double error_semi_discrete;  ///< amplitude error vs the semi-discrete solution at t_end [m/s]
  double error_exact;          ///< vs the continuous solution exp(-nu k^2 t) sin(k y)
  double dt_over_bound;        ///< dt / explicit viscous bound
};

ShearDecay shear_decay(int n, int steps, ViscousScheme scheme) {
  const double length = 1.0, h = length / n, nu = 0.01, k = 2 * M_PI / length;
  const double t_end = 1.0 / (nu * k * k);  // one e-folding
  FlowParameters p = test::periodic_box(4, n, 1, h);
  p.fluids[0] = p.fluids[1] = FluidProperties{1.0, nu};
  p.viscous_scheme = scheme;
  p.viscous_tolerance = 1e-13;
  FlowSolver solver(p);
  auto mode = [&](double amplitude) {
    return [=](int c, const std::array<double, 3>& x) { return c == 0 ? amplitude * std::sin(k * x[1]) : 0.0; };
  };
  test::set_faces(p.grid, solver.state().velocity, mode(1.0));
  solver.apply_boundary_conditions();
  const double dt = t_end / steps;
  ShearDecay r;
  r.dt_over_bound = dt / solver.explicit_viscous_dt();
  for (int i = 0; i < steps; ++i) {
    const StepReport report = solver.step(dt);
    EXPECT_TRUE(report.viscous_implicit);
  }
  const double lambda = -4 / (h * h) * std::pow(std::sin(0.5 * k * h), 2);
  // As amplitude errors: the x faces sit at y = (j + 1/2) h, where |sin(k y)| <= cos(pi / n).
  const double peak = std::cos(M_PI / n);
  r.error_semi_discrete = test::max_face_error(solver, mode(std::exp(lambda * nu * t_end))) / peak;
  r.error_exact = test::max_face_error(solver, mode(std::exp(-nu * k * k * t_end))) / peak;
  return r;
}

}  // namespace

// Backward Euler is first order in time, Crank-Nicolson second, at steps 8-60x the explicit
// bound, on two grids. The errors are against the semi-discrete solution, so the spatial error
// (0.3% of the amplitude at 32 cells) does not hide the temporal one.
TEST(ImplicitViscosity, ShearModeDecaysAtTheSchemesOrderInTime) {
  for (const int n : {16, 32}) {
    const ShearDecay be1 = shear_decay(n, 5, ViscousScheme::BackwardEuler);
    const ShearDecay be2 = shear_decay(n, 10, ViscousScheme::BackwardEuler);
    const ShearDecay cn1 = shear_decay(n, 5, ViscousScheme::CrankNicolson);
    const ShearDecay cn2 = shear_decay(n, 10, ViscousScheme::CrankNicolson);
    const double order_be = std::log2(be1.error_semi_discrete / be2.error_semi_discrete);
    const double order_cn = std::log2(cn1.error_semi_discrete / cn2.error_semi_discrete);
    std::printf(
        "shear mode, %d cells, dt = %.0f and %.0f x the explicit bound: backward Euler errors %.3e %.3e (order "
        "%.2f), Crank-Nicolson %.3e %.3e (order %.2f); vs the continuous solution %.3e\n",
        n, be1.dt_over_bound, be2.dt_over_bound, be1.error_semi_discrete, be2.error_semi_discrete, order_be,
        cn1.error_semi_discrete, cn2.error_semi_discrete, order_cn, cn2.error_exact);
    EXPECT_GT(be1.dt_over_bound, 10);
    EXPECT_NEAR(order_be, 1.0, 0.15);
    EXPECT_NEAR(order_cn, 2.0, 0.15);
    // Backward Euler's error at 5 steps per e-folding: (1 + 1/5)^-5 - e^-1 = 0.0340, and
    // Crank-Nicolson's e^-1 - (0.9 / 1.1)^5 = 0.00122 (the mode's own decay rate sets both).
    EXPECT_NEAR(be1.error_semi_discrete, 0.0340, 0.002);
    EXPECT_NEAR(cn1.error_semi_discrete, 0.00122, 0.0001);
    // Against the continuous solution the error is the spatial one, the eigenvalue's
    // |exp(-sin^2(kh/2) / (kh/2)^2) - exp(-1)|: 0.0047 at 16 cells, 0.0012 at 32.
    const double half_kh = M_PI / n;
    const double spatial = std::exp(-1.0) - std::exp(-std::pow(std::sin(half_kh) / half_kh, 2));
    EXPECT_NEAR(cn2.error_exact, std::abs(spatial), cn2.error_semi_discrete + 1e-12);
  }
}

// With a level set and viscosity contrast 100 at density contrast 1000, the solve's answer
// satisfies rho u - c div[mu (grad u + grad u^T)] = b, recomputed here with the explicit
// operator: the coupled components and the variable coefficients are those of the stress.
TEST(ImplicitViscosity, CoupledSolveSatisfiesTheStressEquationAtHighContrast) {
  FlowParameters p = test::periodic_box(16, 16, 16, 1.0 / 16);
  p.fluids[0] = FluidProperties{0.001, 1e-4};
  p.fluids[1] = FluidProperties{1.0, 1e-2};
  FlowSolver flow(p);
  Grid g = p.grid;
  Field mu = make_field(g);
  FaceField rho, b, u, check;
  for (FaceField* f : {&rho, &b, &u, &check}) f->resize(g);
  const double eps = 1.5 * g.h, c = 0.01;
  for (int k = -kGhost; k <= g.n[2] + kGhost; ++k)
    for (int j = -kGhost; j <= g.n[1] + kGhost; ++j)
      for (int i = -kGhost; i <= g.n[0] + kGhost; ++i) {
        const auto x = g.position(i, j, k, -1);
        const double phi = std::hypot(x[0] - 0.5, x[1] - 0.45, x[2] - 0.5) - 0.25;
        mu[g.index(i, j, k)] = 1e-4 + (1e-2 - 1e-4) * smoothed_heaviside(phi, eps);
      }
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) {
          const auto x = g.position(i, j, k, d);
          const double phi = std::hypot(x[0] - 0.5, x[1] - 0.45, x[2] - 0.5) - 0.25;
          const std::ptrdiff_t f = g.index(i, j, k);
          rho.c[d][f] = 0.001 + (1 - 0.001) * smoothed_heaviside(phi, eps);
          b.c[d][f] = rho.c[d][f] * std::sin(2 * M_PI * (x[0] + 2 * x[1] - x[2] + d / 3.0));
        }
  ImplicitViscousSolver solver(g, p.boundaries, flow.unknown_faces());
  const ViscousSolveStats stats = solver.solve(rho, mu, c, b, u, 1e-10, 2000);
  add_viscous_force(g, flow.unknown_faces(), u, mu, check);
  double worst = 0, largest = 0;
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) {
          const std::ptrdiff_t f = g.index(i, j, k);
          // In velocity units: the residual over the face's density plus its viscous stiffness.
          const double stiffness = rho.c[d][f] + c * 16 * 1e-2 / (g.h * g.h);
          worst = std::max(worst, std::abs(rho.c[d][f] * u.c[d][f] - c * check.c[d][f] - b.c[d][f]) / stiffness);
          largest = std::max(largest, std::abs(u.c[d][f]));
        }
  std::printf("coupled viscous solve, 16^3, ratios 1000 / 100: %d iterations, residual %.2e, max |u| %.3f\n",
              stats.iterations, worst, largest);
  EXPECT_LE(stats.relative_residual, 1e-10);
  EXPECT_LT(worst, 1e-8 * largest);
  EXPECT_LT(stats.iterations, 300);
}

namespace {

struct SettlingDrop {
  long steps = 0;
  double velocity = 0;  ///< mean vertical velocity of the drop's cells at the end [m/s]
  double reynolds = 0;  ///< rho_ambient |U| 2R / mu_ambient
  long implicit_steps = 0;
  double volume_change = 0;  ///< relative change of the drop's volume
};

// A drop of the paper's bolus ratios (1.5x denser, 3x more viscous) settling in a closed box of
// a very viscous liquid (Re ~ 1e-3), run to t = 0.3 s, 13 viscous times R^2 / nu, by then at
// its terminal velocity (the slowest transient, the box mode, decays as e^{-t / 0.034 s}).
SettlingDrop settling_drop(ViscousScheme scheme, double dt_max) {
  const int n = 20;
  const double radius = 0.15, t_end = 0.3;
  FlowParameters p;
  p.grid.n = {n, n, n};
  p.grid.h = 1.0 / n;
  for (auto& d : p.boundaries.side)
    for (auto& s : d) s.kind = BoundaryKind::NoSlip;
  p.fluids[0] = FluidProperties{1.5, 3.0};
  p.fluids[1] = FluidProperties{1.0, 1.0};
  p.gravity = Eigen::Vector3d(0, 0, -1);
  p.dt_max = dt_max;
  p.viscous_scheme = scheme;
  p.viscous_tolerance = 1e-9;
  // The drop moves 1% of a cell: its level set needs no reinitialisation, and each one changes
  // a 3-cell drop's shape (U by 1.3% after 40 of them, its volume by 6% after 288).
  p.reinit_interval = 0;
  p.conserve_inside_volume = true;
  FlowSolver solver(p);
  const Grid& g = p.grid;
  const Field& phi = solver.state().level_set;
  test::set_sphere(solver, {0.5, 0.5, 0.55}, radius);
  solver.initialise_pressure();
  SettlingDrop r;
  const double v0 = solver.diagnostics().phases[0].volume;
  while (solver.state().time < t_end * (1 - 1e-12)) {
    r.implicit_steps += solver.step(solver.compute_dt(t_end).first).viscous_implicit;
    ++r.steps;
  }
  double sum = 0;
  long cells = 0;
  const Field& w = solver.state().velocity.c[2];
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::ptrdiff_t c = g.index(i, j, k);
        if (phi[c] >= 0) continue;
        sum += 0.5 * (w[c] + w[c + g.stride(2)]);
        ++cells;
      }
  r.velocity = sum / double(cells);
  r.volume_change = solver.diagnostics().phases[0].volume / v0 - 1;
  r.reynolds = std::abs(r.velocity) * 2 * radius / 1.0;
  return r;
}

}  // namespace

// Creeping flow is where the explicit bound h^2 / (6 nu) is most expensive: the implicit
// scheme reaches the same terminal velocity (within 1%) with at least 50x fewer steps.
TEST(ImplicitViscosity, CreepingDropReachesTheExplicitTerminalVelocityIn50xFewerSteps) {
  const SettlingDrop explicit_run = settling_drop(ViscousScheme::Explicit, 1.0);
  const SettlingDrop implicit_run = settling_drop(ViscousScheme::BackwardEuler, 0.3 / 40);
  std::printf(
      "settling drop, 20^3, t = 0.3 s: explicit %ld steps, U = %.6e m/s (Re %.1e); backward Euler %ld steps (%ld "
      "implicit), U = %.6e m/s: %.2fx fewer steps, velocities differ by %.3f%%; drop volume change %.3f%% and %.3f%%\n",
      explicit_run.steps, explicit_run.velocity, explicit_run.reynolds, implicit_run.steps, implicit_run.implicit_steps,
      implicit_run.velocity, double(explicit_run.steps) / double(implicit_run.steps),
      100 * (implicit_run.velocity / explicit_run.velocity - 1), 100 * explicit_run.volume_change,
      100 * implicit_run.volume_change);
  EXPECT_LT(explicit_run.velocity, 0);  // it falls
  EXPECT_LT(explicit_run.reynolds, 0.01);
  EXPECT_EQ(explicit_run.implicit_steps, 0);
  EXPECT_EQ(implicit_run.implicit_steps, implicit_run.steps);
  EXPECT_GE(double(explicit_run.steps) / double(implicit_run.steps), 50);
  EXPECT_NEAR(implicit_run.velocity / explicit_run.velocity, 1.0, 0.01);
}

// A viscous solve that ends far above its tolerance stops the step, naming it and the fix,
// instead of handing an unconverged velocity to the projection.
TEST(ImplicitViscosity, SolveFarAboveToleranceStopsTheStepNamingIt) {
  FlowParameters p = test::periodic_box(16, 16, 16, 1.0 / 16);
  p.fluids[0] = FluidProperties{0.001, 1e-4};
  p.fluids[1] = FluidProperties{1.0, 1e-2};
  p.gravity = Eigen::Vector3d(0, -1, 0);
  p.dt_max = 0.01;
  p.viscous_max_iterations = 2;
  FlowSolver solver(p);
  test::set_sphere(solver, {0.5, 0.4, 0.5}, 0.25);
  solver.initialise_pressure();
  try {
    solver.step(0.01);
    FAIL() << "two iterations were enough";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the implicit viscous solve ended at relative residual"), std::string::npos) << m;
    EXPECT_NE(m.find("raise viscous.max_iterations"), std::string::npos) << m;
    EXPECT_EQ(m.rfind("step 1: ", 0), 0u) << m;
  }
}
