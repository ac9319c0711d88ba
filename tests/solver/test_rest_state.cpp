// Well-balanced hydrostatics: two layers at rest (density ratio 1000) under gravity
// must stay at rest; the consistent face density and the projection balance rho g
// by the pressure gradient to solver tolerance.
#include <gtest/gtest.h>

#include <cstdio>

#include "libsolver/run/simulation.hpp"
#include "support.hpp"

using namespace gisim;
using namespace gisim::solver;

TEST(RestState, TwoLayersRatio1000StayAtRest) {
  FlowParameters p;
  p.grid.n = {16, 16, 32};
  p.grid.h = 0.01 / 16;
  p.fluids[0] = {1000.0, 1e-3};  // inside (phi < 0, below): water-like
  p.fluids[1] = {1.0, 1.8e-5};   // outside (above): air-like
  p.gravity = Eigen::Vector3d(0, 0, -9.81);
  p.dt_max = 1e-3;
  p.poisson_tolerance = 1e-10;
  FlowSolver solver(p);
  Shape layer;
  layer.type = Shape::Type::HalfSpace;
  layer.point = Eigen::Vector3d(0, 0, 0.0101);  // off the cell faces on purpose
  layer.normal = Eigen::Vector3d::UnitZ();
  Case c;
  c.flow = p;
  c.shape = layer;
  set_initial_state(c, solver);
  double worst = 0;
  for (int n = 0; n < 100; ++n) {
    solver.step(solver.compute_dt(1e9).first);
    worst = std::max(worst, solver.diagnostics().max_speed);
  }
  std::printf("rest state, density ratio 1000, 100 steps (dt %.2e s): max spurious |u| = %.3e m/s\n",
              solver.compute_dt(1e9).first, worst);
  // Bound: the pressure solve's relative tolerance (1e-10) times the hydrostatic
  // velocity scale g dt ~ 1e-2 m/s, i.e. ~1e-12 m/s; far below the 1e-6 required.
  EXPECT_LT(worst, 1e-11);
}
