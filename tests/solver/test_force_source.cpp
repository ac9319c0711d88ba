// Force sources: the fluid sums its registered sources into the force density of the momentum
// equation and of the initial pressure balance. A source adding rho g must reproduce gravity
// given the usual way to round-off, and two sources must add up to their sum exactly. The case
// is a periodic channel (periodic x, y; no-slip walls in z): g along the channel drives a flow
// the pressure cannot absorb; g across it is what the initial pressure must balance. (Over many
// steps a vertical g is balanced by each step's projection, whose iterative solve stops at a
// residual floor that two runs differing in round-off reach differently, so it is compared in
// the pressure balance, not over steps.) After the first step the stage density differs from
// rho by round-off, so rho g given either way differs in the last bit; the projection's solve,
// stopping at a relative residual of a near-zero divergence, lets such seeds grow into the
// run's own transverse noise (u_y, u_z ~ 1e-7 m/s in the gravity run itself). The two runs
// must agree bit for bit after one step and below that noise floor after many.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "libsolver/fluid/flow_solver.hpp"
#include "libsolver/fluid/force_source.hpp"
#include "support.hpp"

using namespace gisim::solver;

namespace {

const Eigen::Vector3d kAlong(0.5, 0.0, 0.0), kAcross(0.0, 0.0, -9.81);  // [m/s^2]
constexpr double kDensity = 1000;
constexpr double kDt = 0.01;  // [s], below the advective (h / u = 0.1 s), viscous and gravity bounds

FlowParameters channel() {
  FlowParameters p = test::periodic_box(16, 4, 12, 1.0 / 16);
  for (auto& s : p.boundaries.side[2]) s.kind = BoundaryKind::NoSlip;
  p.fluids[0] = p.fluids[1] = FluidProperties{kDensity, 5.0};
  p.dt_max = 1.0;
  return p;
}

// A uniform force density rho g [N/m^3].
class UniformForce final : public ForceSource {
 public:
  explicit UniformForce(const Eigen::Vector3d& g) : g_(g) {}
  void add_force_density(double, FaceField& f) const override {
    for (int c = 0; c < 3; ++c)
      for (double& v : f.c[c]) v += kDensity * g_[c];
  }

 private:
  Eigen::Vector3d g_;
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

double max_abs_component(const FaceField& a, int c) {
  double m = 0;
  for (double v : a.c[c]) m = std::max(m, std::abs(v));
  return m;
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
      for (int i = 0; i < g.n[0]; ++i, ++count) mean += a.state().pressure[g.index(i, j, k)] - b.state().pressure[g.index(i, j, k)];
  mean /= count;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i)
        d = std::max(d, std::abs(a.state().pressure[g.index(i, j, k)] - b.state().pressure[g.index(i, j, k)] - mean));
  return d;
}

}  // namespace

TEST(ForceSource, RhoGSourceDrivesTheChannelLikeGravityAndSourcesAdd) {
  constexpr int kSteps = 60;
  FlowParameters with_gravity = channel();
  with_gravity.gravity = kAlong;
  FlowSolver a(with_gravity);
  run(a, kSteps, kDt);

  FlowParameters without = channel();
  without.gravity.setZero();
  const UniformForce whole(kAlong), half(0.5 * kAlong);
  FlowSolver b(without);
  b.add_force_source(whole);
  run(b, kSteps, kDt);
  FlowSolver c(without);
  c.add_force_source(half);
  c.add_force_source(half);
  run(c, kSteps, kDt);

  // One step: bit for bit.
  {
    FlowSolver a1(with_gravity), b1(without);
    b1.add_force_source(whole);
    run(a1, 1, kDt);
    run(b1, 1, kDt);
    EXPECT_EQ(max_difference(a1.state().velocity, b1.state().velocity), 0.0);
  }
  // The force acts: the core of the channel, 6 cells from the walls (the wall's diffusion
  // length sqrt(nu t) is 0.9 cells), accelerates nearly freely, u = g t (measured 2.5e-5 below).
  const double t = a.state().time, umax = max_abs(a.state().velocity);
  EXPECT_NEAR(umax, kAlong[0] * t, 1e-3 * kAlong[0] * t);
  const double du = max_difference(a.state().velocity, b.state().velocity);
  const double dp = max_pressure_difference(a, b);
  RecordProperty("time_s", sci(t));
  RecordProperty("max_speed_m_s", sci(umax));
  RecordProperty("max_velocity_difference_m_s", sci(du));
  RecordProperty("max_pressure_difference_Pa", sci(dp));
  std::printf("t = %.4g s, max speed %.4g m/s; source vs gravity: velocity %.3g m/s, pressure %.3g Pa\n", t, umax, du, dp);
  const double noise = std::max(max_abs_component(a.state().velocity, 1), max_abs_component(a.state().velocity, 2));
  RecordProperty("transverse_noise_m_s", sci(noise));
  std::printf("transverse velocity noise of the gravity run %.3g m/s\n", noise);
  EXPECT_LT(du, noise);
  EXPECT_LT(du, 1e-8 * umax);
  // Two halves sum to the whole bit for bit (0 + x/2 + x/2 = x).
  EXPECT_EQ(max_difference(b.state().velocity, c.state().velocity), 0.0);
  EXPECT_EQ(max_pressure_difference(b, c), 0.0);
  // The solver reports the summed force it used.
  EXPECT_EQ(c.body_force().c[0][c.grid().index(3, 2, 5)], kDensity * kAlong[0]);
}

TEST(ForceSource, RhoGSourceIsBalancedByTheInitialPressureLikeGravity) {
  FlowParameters with_gravity = channel();
  with_gravity.gravity = kAcross;
  FlowSolver a(with_gravity);
  run(a, 0, kDt);
  FlowParameters without = channel();
  without.gravity.setZero();
  const UniformForce across(kAcross);
  FlowSolver b(without);
  b.add_force_source(across);
  run(b, 0, kDt);
  // Hydrostatic: p varies by rho g H over the height; the two agree to round-off of that.
  const Grid& g = a.grid();
  const double dp_height = a.state().pressure[g.index(0, 0, 0)] - a.state().pressure[g.index(0, 0, g.n[2] - 1)];
  const double scale = kDensity * std::abs(kAcross[2]) * (g.n[2] - 1) * g.h;
  EXPECT_NEAR(dp_height, scale, 0.01 * scale);  // the wall cells' half-cell offsets aside
  const double dp = max_pressure_difference(a, b);
  RecordProperty("max_pressure_difference_relative", sci(dp / scale));
  std::printf("hydrostatic pressure: source vs gravity %.3g of rho g H\n", dp / scale);
  EXPECT_LT(dp, 1e-12 * scale);
}

TEST(ForceSource, RemovedSourceStopsActing) {
  FlowParameters p = channel();
  p.gravity.setZero();
  const UniformForce whole(kAlong);
  FlowSolver s(p);
  s.add_force_source(whole);
  s.remove_force_source(whole);
  run(s, 5, kDt);
  EXPECT_EQ(max_abs(s.state().velocity), 0.0);
}
