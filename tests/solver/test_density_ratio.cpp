// Two fluids at air/water contrast: the transported face density must stay between the two
// fluids' densities, or the pressure matrix loses definiteness and PCG breaks down.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "libgeom/core/json_reader.hpp"
#include "libsolver/case/case.hpp"
#include "libsolver/pressure/poisson.hpp"
#include "libsolver/run/simulation.hpp"
#include "support.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

struct BubbleRun {
  long steps = 0, unconverged = 0, bounded = 0, implicit_steps = 0;
  double worst_residual = 0, fastest = 0, centroid_y = 0, largest_shift = 0, uncorrected_volume_change = 0;
  double volume_change = 0;
};

// The rising-bubble benchmark (data/cases/rising_bubble.json, ratio 1000) at 32^3 to t = 0.5.
BubbleRun rising_bubble_32(const std::string& scheme) {
  nlohmann::json j = core::load_json(std::string(GISIM_DATA_DIR) + "/cases/rising_bubble.json");
  j["grid"]["cells"] = {32, 32, 32};
  j["time"]["end"] = 0.5;
  j["viscous"]["scheme"] = scheme;
  const Case c = parse_case(j, "rising_bubble.json (32^3)");
  FlowSolver solver(c.flow);
  set_initial_state(c, solver);
  const Diagnostics d0 = solver.diagnostics();
  BubbleRun r;
  double shifted = 0;
  while (solver.state().time < 0.5 - 1e-12) {
    const StepReport s = solver.step(solver.compute_dt(0.5 - solver.state().time).first);
    ++r.steps;
    r.bounded += s.bounded_density_faces;
    r.implicit_steps += s.viscous_implicit;
    r.worst_residual = std::max(r.worst_residual, s.poisson.relative_residual);
    r.unconverged += !(s.poisson.relative_residual <= c.flow.poisson_tolerance);
    r.fastest = std::max(r.fastest, solver.diagnostics().max_speed);
    r.largest_shift = std::max(r.largest_shift, std::abs(s.level_set_shift));
    shifted += s.level_set_shift;
  }
  const Diagnostics d = solver.diagnostics();
  r.centroid_y = d.phases[0].centroid[1];
  r.volume_change = d.phases[0].volume / d0.phases[0].volume - 1;
  // The volume the level set alone would have kept: a shift s of phi changes the inside volume
  // by about -s times the interface's area (4 pi R^2 for the sphere of radius 0.25).
  r.uncorrected_volume_change = (d.phases[0].volume + shifted * 4 * M_PI * 0.25 * 0.25) / d0.phases[0].volume - 1;
  std::printf(
      "rising bubble 32^3 to t = 0.5, viscous scheme %s: %ld steps (%ld implicit), worst relative residual %.3g, "
      "centroid y %.4f, max |u| over the run %.3g, %ld bounded face densities, largest level-set shift %.2e m "
      "(h = %.4f m), gas volume change without the correction about %.3f%%\n",
      scheme.c_str(), r.steps, r.implicit_steps, r.worst_residual, r.centroid_y, r.fastest, r.bounded, r.largest_shift,
      c.flow.grid.h, 100 * r.uncorrected_volume_change);
  return r;
}

// Checks common to both schemes. No spurious velocities: the bubble rises at about 0.4 and
// the liquid around it moves at about 1 at most. The bubble rises as in Basilisk, whose
// centroid is at y = 0.0284 (64^3) and 0.0303 (128^3) at t = 0.5, from -0.1: within 0.01 of
// those, 8% of the rise. The gas volume stays within 0.05% (the level set alone lost 0.53%
// with explicit viscosity, 0.09% with implicit), and the volume correction that keeps it
// moves the interface by less than 1% of a cell per step, so it does not reshape it.
void expect_a_clean_rise(const BubbleRun& r, double h) {
  EXPECT_EQ(r.unconverged, 0);
  EXPECT_LT(r.fastest, 1.5);
  EXPECT_GT(r.centroid_y, 0.0284 - 0.01);
  EXPECT_LT(r.centroid_y, 0.0303 + 0.01);
  EXPECT_LT(std::abs(r.volume_change), 5e-4);
  EXPECT_LT(r.largest_shift, 0.01 * h);
}

}  // namespace

// Before face densities were bounded, a gas face's transported density went negative (an
// undershoot of 0.1% of the jump), the matrix became indefinite, PCG stopped after one
// iteration at relative residual 1.6 and the velocity blew up: `gisim run` of this case
// stopped at step 405 (|u| = 104.6 > limits.max_velocity = 100), at 64^3 at step 288. The
// undershoots came from an explicit viscous instability at the interface faces (a gas density
// beside liquid viscosities), which the explicit viscous time-step bound now takes into
// account (with the phases' bound alone, h^2 / (6 nu_gas), 2.9x the step of the interface
// faces', the speed grew twofold per step from t = 0.055 and reached 45 m/s); the density bound
// stays as the guarantee that the matrix is definite.
TEST(DensityRatio1000, RisingBubbleWithExplicitViscosityRunsWithEveryPressureSolveConverged) {
  const BubbleRun r = rising_bubble_32("explicit");
  expect_a_clean_rise(r, 1.0 / 32);
  EXPECT_EQ(r.implicit_steps, 0);
}

// The default, backward Euler where the explicit bound would set the step: the step is the
// case's dt_max (0.01 s, 50 steps to t = 0.5 where the explicit scheme takes 1226), with the
// same rise.
TEST(DensityRatio1000, RisingBubbleWithImplicitViscosityTakesTheStepsOfItsDtMax) {
  const BubbleRun r = rising_bubble_32("backward_euler");
  expect_a_clean_rise(r, 1.0 / 32);
  EXPECT_EQ(r.steps, 50);
  EXPECT_EQ(r.implicit_steps, 50);
}

// The explicit response to an indefinite matrix: a face coefficient that is not positive stops
// the solve with the face named, instead of PCG breaking down after an iteration or two.
TEST(DensityRatio1000, NonPositiveFaceCoefficientIsRefusedNamingTheFace) {
  Grid g;
  g.n = {8, 8, 8};
  g.h = 1e-3;
  Boundaries bc;
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s) bc.side[d][s].kind = BoundaryKind::FreeSlip;
  FaceField beta;
  beta.resize(g);
  for (auto& c : beta.c) std::fill(c.begin(), c.end(), 1e-3);
  Field rhs = make_field(g), q = make_field(g);
  for (int k = 0; k < 8; ++k) rhs[g.index(3, 4, k)] = k % 2 ? 1.0 : -1.0;
  PoissonSolver solver(g, bc);
  EXPECT_LE(solver.solve(beta, rhs, q, 1e-9, 200).relative_residual, 1e-9);  // the same problem, positive
  beta.c[2][g.index(5, 2, 6)] = -6.5e3;  // 1/rho of a face density of -1.5e-4 kg/m^3
  try {
    solver.solve(beta, rhs, q, 1e-9, 200);
    FAIL() << "an indefinite matrix was solved";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("-6500"), std::string::npos) << m;
    EXPECT_NE(m.find("z face between cells (5, 2, 5) and (5, 2, 6)"), std::string::npos) << m;
  }
}

namespace {

// A sphere of radius 0.25 m at the centre of the unit box [0, 1]^3, 24^3 cells, inside density
// and viscosity `ratio` times (drop) or 1/ratio times (bubble) the outside's (1 kg/m^3,
// 0.01 Pa s); no gravity and no surface tension, so the exact solution keeps the initial
// velocity U: zero (at rest) or uniform (a translating interface in a periodic box). Returns
// max over 40 steps and faces of |u - U| / max(|U|, 1 m/s).
double departure_from_uniform_flow(double ratio, bool drop, const Eigen::Vector3d& velocity) {
  const int n = 24;
  FlowParameters p;
  p.grid.n = {n, n, n};
  p.grid.h = 1.0 / n;
  for (auto& d : p.boundaries.side)
    for (auto& s : d) s.kind = velocity.norm() > 0 ? BoundaryKind::Periodic : BoundaryKind::FreeSlip;
  p.gravity.setZero();
  const double factor = drop ? ratio : 1 / ratio;
  p.fluids[0] = FluidProperties{factor, 0.01 * factor};
  p.fluids[1] = FluidProperties{1.0, 0.01};
  p.dt_max = 0.01;
  p.conserve_inside_volume = true;
  FlowSolver solver(p);
  const Grid& g = p.grid;
  for (int c = 0; c < 3; ++c) {
    Field& u = solver.state().velocity.c[c];
    std::fill(u.begin(), u.end(), velocity[c]);
  }
  test::set_sphere(solver, {0.5, 0.5, 0.5}, 0.25);
  solver.initialise_pressure();
  double worst = 0;
  for (int step = 0; step < 40; ++step) {
    solver.step(solver.compute_dt(1e9).first);
    for (int c = 0; c < 3; ++c) {
      const FaceBox& b = solver.unknown_faces()[c];
      for (int k = b.lo[2]; k < b.hi[2]; ++k)
        for (int j = b.lo[1]; j < b.hi[1]; ++j)
          for (int i = b.lo[0]; i < b.hi[0]; ++i)
            worst = std::max(worst, std::abs(solver.state().velocity.c[c][g.index(i, j, k)] - velocity[c]));
    }
  }
  return worst / std::max(velocity.norm(), 1.0);
}

}  // namespace

// No force acts, so nothing may move: a spurious velocity here would come from the transport
// of momentum and mass not sharing their fluxes, from face densities and viscosities that
// disagree, or from the implicit viscous solve, and it would grow with the density ratio.
TEST(DensityRatio, BubbleAndDropAtRestStayAtRestAtRatios1To1000) {
  for (const double ratio : {1.0, 10.0, 1000.0})
    for (const bool drop : {false, true}) {
      const double departure = departure_from_uniform_flow(ratio, drop, Eigen::Vector3d::Zero());
      std::printf("%s at rest, ratio %g: max |u| after 40 steps %.2e m/s\n", drop ? "drop" : "bubble", ratio,
                  departure);
      EXPECT_LT(departure, 1e-12) << (drop ? "drop" : "bubble") << ", ratio " << ratio;
    }
}

// The same in a uniform stream: a bubble or drop carried across a periodic box keeps the
// stream uniform (Galilean invariance), the test in which a non-conservative momentum transport
// at high contrast shows its spurious currents (Rudman 1998).
TEST(DensityRatio, BubbleAndDropInAUniformStreamKeepItUniformAtRatios1To1000) {
  const Eigen::Vector3d stream(1.0, 0.5, 0.25);
  for (const double ratio : {1.0, 10.0, 1000.0})
    for (const bool drop : {false, true}) {
      const double departure = departure_from_uniform_flow(ratio, drop, stream);
      std::printf("%s in a uniform stream, ratio %g: max |u - U| / |U| over 40 steps %.2e\n", drop ? "drop" : "bubble",
                  ratio, departure);
      EXPECT_LT(departure, 1e-9) << (drop ? "drop" : "bubble") << ", ratio " << ratio;
    }
}

// The response to a solve that ends above its tolerance, first rung: one retry with PCG + SMG
// from the first solve's last iterate (the run then marks, warns and stops as
// PressureSolve.FailedSolvesAreMarkedWarnedAndStopTheRunFarAboveTolerance checks). A bubble's
// 1/rho of 1000 against 1 with too few iterations for PFMG makes the first solve fail.
TEST(DensityRatio1000, PressureSolveAboveToleranceIsRetriedWithSMG) {
  Grid g;
  g.n = {24, 24, 24};
  g.h = 1.0 / 24;
  Boundaries bc;
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s) bc.side[d][s].kind = BoundaryKind::FreeSlip;
  FaceField beta;
  beta.resize(g);
  Field rhs = make_field(g), q = make_field(g);
  for (int c = 0; c < 3; ++c)
    for (int k = -kGhost; k <= g.n[2] + kGhost; ++k)
      for (int j = -kGhost; j <= g.n[1] + kGhost; ++j)
        for (int i = -kGhost; i <= g.n[0] + kGhost; ++i) {
          const auto x = g.position(i, j, k, c);
          const bool gas = std::hypot(x[0] - 0.5, x[1] - 0.5, x[2] - 0.5) < 0.25;
          beta.c[c][g.index(i, j, k)] = gas ? 1000.0 : 1.0;
        }
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) rhs[g.index(i, j, k)] = std::cos(M_PI * (i + 0.5) / 24) * (j < 12 ? 1 : -1);
  PoissonSolver solver(g, bc);
  const PoissonStats healthy = solver.solve(beta, rhs, q, 1e-9, 200);
  EXPECT_FALSE(healthy.retried);
  EXPECT_LE(healthy.relative_residual, 1e-9);
  std::fill(q.begin(), q.end(), 0.0);
  const PoissonStats starved = solver.solve(beta, rhs, q, 1e-9, 3);
  std::printf(
      "starved pressure solve: PCG + PFMG %d iterations to %.3e, PCG + SMG retry %d more to %.3e; "
      "with 200 allowed: %d iterations to %.3e\n",
      starved.iterations, starved.first_relative_residual, starved.retry_iterations, starved.relative_residual,
      healthy.iterations, healthy.relative_residual);
  EXPECT_TRUE(starved.retried);
  EXPECT_GT(starved.first_relative_residual, 1e-9);
  EXPECT_GT(starved.retry_iterations, 0);
  EXPECT_LT(starved.relative_residual, 0.5 * starved.first_relative_residual);
}
