// Inflow/outflow and consistent transport: a heavy sphere (density ratio 1000)
// carried by a uniform stream from an inflow face to an outflow face must leave the
// stream exactly uniform (an inconsistent mass/momentum update would create
// spurious velocities at the density jump) and move at the stream speed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "libsolver/run/simulation.hpp"
#include "support.hpp"

using namespace gisim;
using namespace gisim::solver;

TEST(Boundaries, UniformStreamCarriesHeavySphereUndisturbed) {
  const double U = 0.1, L = 0.02;
  Case c;
  FlowParameters& p = c.flow;
  p.grid.n = {32, 16, 16};
  p.grid.h = L / 16;
  p.boundaries.side[0][0].kind = BoundaryKind::Inflow;
  p.boundaries.side[0][0].velocity = {U, 0, 0};
  p.boundaries.side[0][1].kind = BoundaryKind::Outflow;
  for (int d = 1; d < 3; ++d) p.boundaries.side[d][0].kind = p.boundaries.side[d][1].kind = BoundaryKind::FreeSlip;
  p.fluids[0] = {1000.0, 1e-3};
  p.fluids[1] = {1.0, 1.8e-5};
  p.gravity.setZero();
  p.dt_max = 1.0;
  p.poisson_tolerance = 1e-12;
  c.shape.type = Shape::Type::Sphere;
  c.shape.point = Eigen::Vector3d(0.012, 0.01, 0.01);
  c.shape.radius = 0.004;
  c.initial_velocity = Eigen::Vector3d(U, 0, 0);
  FlowSolver solver(p);
  set_initial_state(c, solver);
  const Eigen::Vector3d x0 = solver.diagnostics().phases[0].centroid;
  double worst = 0;
  for (int n = 0; n < 16; ++n) {  // the sphere moves 8 cells and stays inside the box
    solver.step(solver.compute_dt(1e9).first);
    worst = std::max(worst, test::max_face_error(
                                solver, [&](int comp, const std::array<double, 3>&) { return comp == 0 ? U : 0.0; }));
  }
  const Eigen::Vector3d x1 = solver.diagnostics().phases[0].centroid;
  const double drift = (x1 - x0 - Eigen::Vector3d(U * solver.state().time, 0, 0)).norm();
  std::printf(
      "uniform stream U = %.2f m/s past a sphere (density ratio 1000), 16 steps to t = %.4f s: "
      "max |u - U| = %.2e m/s, centroid error %.4f h\n",
      U, solver.state().time, worst, drift / p.grid.h);
  EXPECT_LT(worst, 1e-9 * U);
  EXPECT_LT(drift, 0.05 * p.grid.h);
}
