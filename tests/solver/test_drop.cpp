// A heavy drop with the paper's bolus ratios (density 1.5x, viscosity 3x the
// ambient) falling in a closed box: phase mass conservation and a divergence-free
// velocity after every projection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "libsolver/case/case.hpp"
#include "libsolver/run/simulation.hpp"
#include "support.hpp"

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
  // The level set alone is not conservative (the rotated-sphere test loses 0.25% per
  // revolution); the case's default volume correction keeps the drop's mass within the 0.1%
  // that Examples 2 and 3 need, here to round-off.
  EXPECT_TRUE(c.flow.conserve_inside_volume);
  EXPECT_LT(worst_mass, 1e-3);
  EXPECT_LT(worst_div, 1e-7);
}

namespace {

struct DropVolume {
  double worst_change = 0;   ///< largest relative change of the drop's volume
  double largest_shift = 0;  ///< largest volume-correction shift of one step [m]
  double fall = 0;           ///< how far the centroid fell [m]
};

// A 5 mm drop of the paper's bolus ratios (1500 kg/m^3 and 3 mPa s in water) released in a
// closed 2 cm box, 16^3 cells (4 cells per radius), steps of 5 us, reinitialised every 10 steps:
// 10^4 steps take it 0.05 s down, through its acceleration and the start of its deformation.
DropVolume drop_volume(long steps, bool corrected) {
  FlowParameters p;
  p.grid.n = {16, 16, 16};
  p.grid.h = 0.02 / 16;
  for (auto& d : p.boundaries.side)
    for (auto& s : d) s.kind = BoundaryKind::NoSlip;
  p.fluids[0] = FluidProperties{1500, 3e-3};
  p.fluids[1] = FluidProperties{1000, 1e-3};
  p.dt_max = 5e-6;
  p.conserve_inside_volume = corrected;
  FlowSolver solver(p);
  const Grid& g = p.grid;
  test::set_sphere(solver, {0.01, 0.01, 0.013}, 0.005);
  solver.initialise_pressure();
  const double eps = p.interface_half_width_cells * g.h;
  const PhaseMeasure start = phase_measures(g, solver.state().level_set, eps)[0];
  DropVolume r;
  for (long n = 0; n < steps; ++n) {
    r.largest_shift = std::max(r.largest_shift, std::abs(solver.step(solver.compute_dt(1e9).first).level_set_shift));
    const PhaseMeasure now = phase_measures(g, solver.state().level_set, eps)[0];
    r.worst_change = std::max(r.worst_change, std::abs(now.volume / start.volume - 1));
    r.fall = start.centroid[2] - now.centroid[2];
  }
  std::printf(
      "drop of 4 cells, %ld steps to t = %.3f s, fallen %.2f mm, volume correction %s: largest volume change "
      "%.3e, largest shift %.2e of a cell\n",
      steps, solver.state().time, 1e3 * r.fall, corrected ? "on" : "off", r.worst_change, r.largest_shift / g.h);
  return r;
}

}  // namespace

// Examples 2 and 3 need a bolus's or bubble's mass within 0.1% over 10^4 steps and more. With
// the volume correction the drop keeps its volume to round-off (1e-13), each step moving its
// interface by at most 0.3% of a cell; without it (measured once, 80 s more than this test) the
// same 10^4 steps change its volume by 1.02%, ten times the bound.
TEST(HeavyDrop, KeepsItsVolumeWithinATenthOfAPercentOver10000Steps) {
  const DropVolume corrected = drop_volume(10000, true);
  EXPECT_GT(corrected.fall, 1e-3);  // it moved: this is not a drop at rest
  EXPECT_LT(corrected.worst_change, 1e-3);
  EXPECT_LT(corrected.largest_shift, 0.01 * 0.02 / 16);
}
