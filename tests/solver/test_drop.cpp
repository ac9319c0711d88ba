// A heavy drop with the paper's bolus ratios (density 1.5x, viscosity 3x the
// ambient) falling in a closed box: phase mass conservation and a divergence-free
// velocity after every projection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "libsolver/case/case.hpp"
#include "libsolver/run/simulation.hpp"

using namespace gisim;
using namespace gisim::solver;

TEST(HeavyDrop, ConservesPhaseMassAndStaysDivergenceFree) {
  Case c = load_case(std::string(GISIM_DATA_DIR) + "/cases/bolus_drop.json");
  // The example case as shipped (capsule radius 6.4 cells), up to before the drop
  // reaches the floor.
  FlowSolver solver(c.flow);
  set_initial_state(c, solver);
  const Diagnostics d0 = solver.diagnostics();
  const double rho_in = c.flow.fluids[0].density;
  double worst_div = 0, worst_mass = 0;
  for (int n = 0; n < 40; ++n) {
    const StepReport r = solver.step(solver.compute_dt(1e9).first);
    const Diagnostics d = solver.diagnostics();
    worst_div = std::max(worst_div, r.max_divergence * c.flow.grid.h / std::max(d.max_speed, 1e-30));
    const double m_in = rho_in * d.phases[0].volume, m0 = rho_in * d0.phases[0].volume;
    worst_mass = std::max(worst_mass, std::abs(m_in - m0) / m0);
  }
  const Diagnostics d = solver.diagnostics();
  std::printf(
      "heavy drop, 40 steps to t = %.4f s: centroid z %.5f -> %.5f m, max |u| %.4f m/s, "
      "max relative drop-mass change %.3e, max h|div u|/max|u| %.2e\n",
      solver.state().time, d0.phases[0].centroid[2], d.phases[0].centroid[2], d.max_speed, worst_mass, worst_div);
  EXPECT_LT(d.phases[0].centroid[2], d0.phases[0].centroid[2]);  // it falls
  // The level set is not conservative: the rotated-sphere test loses 0.25% per
  // revolution; a deforming drop loses ~1% in this window.
  EXPECT_LT(worst_mass, 0.02);
  EXPECT_LT(worst_div, 1e-7);
}
