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

using namespace gisim;
using namespace gisim::solver;

// The rising-bubble benchmark (data/cases/rising_bubble.json, ratio 1000) at 32^3 to t = 0.5.
// Before face densities were bounded, a gas face's transported density went negative (an
// undershoot of 0.1% of the jump), the matrix became indefinite, PCG stopped after one
// iteration at relative residual 1.6 and the velocity blew up: `gisim run` of this case
// stopped at step 405 (|u| = 104.6 > limits.max_velocity = 100), at 64^3 at step 288. The
// undershoots came from an explicit viscous instability at the interface faces (a gas density
// beside liquid viscosities), which the viscous time-step bound now takes into account; the
// density bound stays as the guarantee that the matrix is definite.
TEST(DensityRatio1000, RisingBubbleRunsWithEveryPressureSolveConverged) {
  nlohmann::json j = core::load_json(std::string(GISIM_DATA_DIR) + "/cases/rising_bubble.json");
  j["grid"]["cells"] = {32, 32, 32};
  j["time"]["end"] = 0.5;
  const Case c = parse_case(j, "rising_bubble.json (32^3)");
  FlowSolver solver(c.flow);
  set_initial_state(c, solver);
  const Diagnostics d0 = solver.diagnostics();
  long steps = 0, unconverged = 0, bounded = 0;
  double worst_residual = 0, fastest = 0;
  while (solver.state().time < 0.5 - 1e-12) {
    const StepReport r = solver.step(solver.compute_dt(0.5 - solver.state().time).first);
    ++steps;
    bounded += r.bounded_density_faces;
    worst_residual = std::max(worst_residual, r.poisson.relative_residual);
    unconverged += !(r.poisson.relative_residual <= c.flow.poisson_tolerance);
    fastest = std::max(fastest, solver.diagnostics().max_speed);
  }
  const Diagnostics d = solver.diagnostics();
  const double rise = d.phases[0].centroid[1] - d0.phases[0].centroid[1];
  const double volume_change = d.phases[0].volume / d0.phases[0].volume - 1;
  std::printf(
      "rising bubble 32^3 to t = 0.5: %ld steps, worst relative residual %.3g, centroid y %.4f (rise %.4f), "
      "gas volume change %.3f%%, max |u| at the end %.3g, over the run %.3g, %ld bounded face densities\n",
      steps, worst_residual, d.phases[0].centroid[1], rise, 100 * volume_change, d.max_speed, fastest, bounded);
  EXPECT_EQ(unconverged, 0);
  // No spurious velocities: the bubble rises at about 0.4 and the liquid around it moves at
  // about 1 at most. With the viscous bound of the phases alone (h^2 / (6 nu_gas), 2.9x the
  // step of the interface faces' bound) the speed grew twofold per step from t = 0.055 and
  // reached 45 m/s, with undershooting face densities.
  EXPECT_LT(fastest, 1.5);
  EXPECT_LE(worst_residual, c.flow.poisson_tolerance);
  // The bubble rises as in Basilisk, whose centroid is at y = 0.0284 (64^3) and 0.0303 (128^3)
  // at t = 0.5, from -0.1: within 0.01 of those, 8% of the rise.
  EXPECT_GT(d.phases[0].centroid[1], 0.0284 - 0.01);
  EXPECT_LT(d.phases[0].centroid[1], 0.0303 + 0.01);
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
