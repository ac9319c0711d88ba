// Force sources: the fluid sums its registered sources into the force density of the momentum
// equation and of the initial pressure balance, each given the face density the solver
// advances momentum with. A source adding rho g must reproduce gravity given the usual way,
// on one fluid (a periodic channel driven along its axis) and on two (Rayleigh-Taylor growth
// of a single mode, heavy over light), and two sources must add up to their sum exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "libsolver/fluid/flow_solver.hpp"
#include "libsolver/fluid/force_source.hpp"
#include "libsolver/run/simulation.hpp"
#include "support.hpp"

using namespace gisim::solver;

namespace {

const Eigen::Vector3d kAlong(0.5, 0.0, 0.0);  // [m/s^2]
constexpr double kDensity = 1000;
constexpr double kDt = 0.01;  // [s], below the advective (h / u = 0.1 s), viscous and gravity bounds

FlowParameters channel() {
  FlowParameters p = test::periodic_box(16, 4, 12, 1.0 / 16);
  for (auto& s : p.boundaries.side[2]) s.kind = BoundaryKind::NoSlip;
  p.fluids[0] = p.fluids[1] = FluidProperties{kDensity, 5.0};
  p.dt_max = 1.0;
  return p;
}

// rho g [N/m^3] with the solver's face density: gravity as a force source.
class BodyAcceleration final : public ForceSource {
 public:
  explicit BodyAcceleration(const Eigen::Vector3d& g) : g_(g) {}
  void add_force_density(double, const FaceField& rho, FaceField& f) const override {
    for (int c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < f.c[c].size(); ++i) f.c[c][i] += rho.c[c][i] * g_[c];
  }

 private:
  Eigen::Vector3d g_;
};

// A uniform force density [N/m^3].
class UniformForce final : public ForceSource {
 public:
  explicit UniformForce(const Eigen::Vector3d& f) : f_(f) {}
  void add_force_density(double, const FaceField&, FaceField& f) const override {
    for (int c = 0; c < 3; ++c)
      for (double& v : f.c[c]) v += f_[c];
  }

 private:
  Eigen::Vector3d f_;
};

// Initial pressure balance, then `steps` steps of dt [s] (one dt for every run: gravity given
// the usual way adds its own dt bound).
void run(FlowSolver& s, int steps, double dt) {
  s.apply_boundary_conditions();
  s.initialise_pressure();
  for (int n = 0; n < steps; ++n) s.step(dt);
}

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", v);
  return b;
}

double max_difference(const FaceField& a, const FaceField& b) {
  double d = 0;
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < a.c[c].size(); ++i) d = std::max(d, std::abs(a.c[c][i] - b.c[c][i]));
  return d;
}

double max_abs(const FaceField& a) {
  double m = 0;
  for (int c = 0; c < 3; ++c)
    for (double v : a.c[c]) m = std::max(m, std::abs(v));
  return m;
}

// Pressure up to its constant: the difference of the two fields minus its mean, max norm.
double max_pressure_difference(const FlowSolver& a, const FlowSolver& b) {
  const Grid& g = a.grid();
  double mean = 0, count = 0, d = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i, ++count)
        mean += a.state().pressure[g.index(i, j, k)] - b.state().pressure[g.index(i, j, k)];
  mean /= count;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i)
        d = std::max(d, std::abs(a.state().pressure[g.index(i, j, k)] - b.state().pressure[g.index(i, j, k)] - mean));
  return d;
}

}  // namespace

TEST(ForceSource, RhoGSourceDrivesTheChannelLikeGravity) {
  constexpr int kSteps = 60;
  FlowParameters with_gravity = channel();
  with_gravity.gravity = kAlong;
  FlowSolver a(with_gravity);
  run(a, kSteps, kDt);
  FlowParameters without = channel();
  without.gravity.setZero();
  const BodyAcceleration along(kAlong);
  FlowSolver b(without);
  b.add_force_source(along);
  run(b, kSteps, kDt);

  // The force acts: the core of the channel, 6 cells from the walls (the wall's diffusion
  // length sqrt(nu t) is 0.9 cells), accelerates nearly freely, u = g t (measured 2.5e-5 below).
  const double t = a.state().time, umax = max_abs(a.state().velocity);
  EXPECT_NEAR(umax, kAlong[0] * t, 1e-3 * kAlong[0] * t);
  const double du = max_difference(a.state().velocity, b.state().velocity);
  const double dp = max_pressure_difference(a, b);
  RecordProperty("max_speed_m_s", sci(umax));
  RecordProperty("max_velocity_difference_m_s", sci(du));
  RecordProperty("max_pressure_difference_Pa", sci(dp));
  std::printf("channel t = %.4g s, max speed %.4g m/s; source vs gravity: velocity %.3g m/s, pressure %.3g Pa\n", t,
              umax, du, dp);
  // One fluid, no pressure share: rho g added as a source is gravity's arithmetic, bit for bit.
  EXPECT_EQ(du, 0.0);
  EXPECT_EQ(dp, 0.0);
}

TEST(ForceSource, RhoGSourceGrowsRayleighTaylorLikeGravity) {
  // Heavy (3000 kg/m^3) over light (1000), one mode of 1% amplitude, periodic x, walls in z.
  const double lambda = 0.01, g = 9.81;
  const int nx = 16;
  FlowParameters p;
  p.grid.n = {nx, 1, 2 * nx};
  p.grid.h = lambda / nx;
  p.grid.lower = {0, 0, -lambda};
  p.boundaries.side[0][0].kind = p.boundaries.side[0][1].kind = BoundaryKind::Periodic;
  p.boundaries.side[1][0].kind = p.boundaries.side[1][1].kind = BoundaryKind::FreeSlip;
  p.fluids[0] = {1000, 0.05};
  p.fluids[1] = {3000, 0.15};
  p.reinit_interval = 0;
  p.interface_half_width_cells = 1.0;
  p.dt_max = 1.0;
  Case c;
  c.shape.type = Shape::Type::HalfSpace;
  c.shape.normal = Eigen::Vector3d::UnitZ();
  c.shape.amplitude = 1e-2 * lambda;
  c.shape.wavenumber = Eigen::Vector3d(2 * M_PI / lambda, 0, 0);
  const Eigen::Vector3d down(0, 0, -g);

  c.flow = p;
  c.flow.gravity = down;
  FlowSolver a(c.flow);
  set_initial_state(c, a);
  c.flow.gravity.setZero();
  const BodyAcceleration gravity(down);
  FlowSolver b(c.flow);
  b.add_force_source(gravity);
  set_initial_state(c, b);
  const double p0 = max_pressure_difference(a, b);
  constexpr int kSteps = 100;
  constexpr double dt = 2e-4;  // below the gravity bound cfl sqrt(h / g) = 4e-3 s and the others
  for (int n = 0; n < kSteps; ++n) {
    a.step(dt);
    b.step(dt);
  }
  const double umax = max_abs(a.state().velocity);
  EXPECT_GT(umax, 1e-3);  // the mode grows
  const double du = max_difference(a.state().velocity, b.state().velocity);
  const double dp = max_pressure_difference(a, b);
  const double scale = 2000 * g * lambda;  // rho jump g lambda [Pa]
  RecordProperty("max_speed_m_s", sci(umax));
  RecordProperty("initial_pressure_difference_Pa", sci(p0));
  RecordProperty("max_velocity_difference_m_s", sci(du));
  RecordProperty("max_pressure_difference_Pa", sci(dp));
  std::printf(
      "Rayleigh-Taylor t = %.4g s, max speed %.4g m/s; source vs gravity: initial pressure %.3g Pa, velocity %.3g m/s, "
      "pressure %.3g Pa (%.3g)\n",
      a.state().time, umax, p0, du, dp, scale);
  // The initial pressure balance divides rho g by rho (g + f / rho): the runs start one
  // rounding apart, and stay at round-off (measured 4e-16 of the speed, 1e-16 of the scale).
  EXPECT_LT(p0, 1e-13 * scale);
  EXPECT_LT(du, 1e-13 * umax);
  EXPECT_LT(dp, 1e-13 * scale);
}

TEST(ForceSource, TwoSourcesAddUpToTheirSum) {
  FlowParameters p = channel();
  p.gravity.setZero();
  const UniformForce whole(kDensity * kAlong), half(0.5 * kDensity * kAlong);
  FlowSolver b(p), c(p);
  b.add_force_source(whole);
  c.add_force_source(half);
  c.add_force_source(half);
  run(b, 20, kDt);
  run(c, 20, kDt);
  // 0 + x/2 + x/2 = x exactly.
  EXPECT_EQ(max_difference(b.state().velocity, c.state().velocity), 0.0);
  EXPECT_EQ(max_pressure_difference(b, c), 0.0);
  EXPECT_GT(max_abs(c.state().velocity), 0.5 * kAlong[0] * c.state().time);
  // The solver reports the summed force it used.
  EXPECT_EQ(c.body_force().c[0][c.grid().index(3, 2, 5)], kDensity * kAlong[0]);
}

TEST(ForceSource, RemovedSourceStopsActing) {
  FlowParameters p = channel();
  p.gravity.setZero();
  const UniformForce whole(kDensity * kAlong);
  FlowSolver s(p);
  s.add_force_source(whole);
  s.remove_force_source(whole);
  run(s, 5, kDt);
  EXPECT_EQ(max_abs(s.state().velocity), 0.0);
}
