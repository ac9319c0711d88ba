#include "libsolver/coupling/ibfe_coupling.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "libsolver/structure/diagnostics.hpp"

namespace gisim::solver {

IBFECoupling::IBFECoupling(FlowSolver& fluid, ElasticModel& structure, const IBFEOptions& options)
    : fluid_(fluid),
      structure_(structure),
      options_(options),
      points_(structure.tets(), structure.node_count(), structure.reference_volumes()),
      projection_(structure.tets(), structure.node_count(), structure.reference_volumes(), options.mass),
      interaction_(fluid.grid(), options.kernel),
      x_(structure.reference()),
      u_(geom::Points3::Zero(structure.node_count(), 3)) {
  previous_velocity_.resize(fluid.grid());
  average_velocity_.resize(fluid.grid());
}

double IBFECoupling::structure_dt(double density) const {
  double c2 = 0;
  const auto& mats = structure_.materials();
  const Eigen::VectorXd& lambda = structure_.fiber_rest_lengths();
  for (std::size_t e = 0; e < mats.size(); ++e) {
    const double l = lambda(static_cast<Eigen::Index>(e));
    c2 = std::max(c2, (mats[e].bulk_modulus + 2 * mats[e].matrix_modulus + mats[e].fiber_modulus / (l * l)) / density);
  }
  return c2 > 0 ? fluid_.grid().h / std::sqrt(c2) : HUGE_VAL;
}

namespace {

double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

void IBFECoupling::set_pressure_load(const PressureLoad* load) { load_ = load ? *load : PressureLoad{}; }

IBFEStepReport IBFECoupling::step(double dt) {
  using clock = std::chrono::steady_clock;
  IBFEStepReport report;
  const auto t0 = clock::now();
  x_half_ = x_ + 0.5 * dt * u_;

  structure_.forces(x_half_, nodal_force_);
  add_pressure_forces(x_half_, load_, nodal_force_);
  const auto t1 = clock::now();
  // Cold start (lumped-mass guess): a warm start from the last step's density would make the
  // step depend on more than the checkpointed state (x, u, fluid) and break bitwise restart.
  force_density_.resize(0, 3);
  report.projection_iterations = projection_.solve(nodal_force_, force_density_);
  points_.update(x_half_, fluid_.grid().h, options_.point_density);
  report.interaction_points = points_.count();
  points_.point_forces_from_density(force_density_, point_force_);
  for (auto& c : fluid_.body_force().c) std::fill(c.begin(), c.end(), 0.0);
  interaction_.spread(points_.positions(), point_force_, fluid_.body_force());
  fold_periodic_ghosts(fluid_.grid(), fluid_.parameters().boundaries, fluid_.body_force());

  for (int c = 0; c < 3; ++c) previous_velocity_.c[c] = fluid_.state().velocity.c[c];
  const auto t2 = clock::now();
  report.fluid = fluid_.step(dt);
  const auto t3 = clock::now();
  const FaceField& now = fluid_.state().velocity;
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < now.c[c].size(); ++i)
      average_velocity_.c[c][i] = 0.5 * (previous_velocity_.c[c][i] + now.c[c][i]);

  interaction_.interpolate(average_velocity_, points_.positions(), point_velocity_);
  points_.weighted_nodal_sums(point_velocity_, rhs_);
  report.projection_iterations = std::max(report.projection_iterations, projection_.solve(rhs_, u_));
  x_ += dt * u_;
  const auto t4 = clock::now();
  times_.structure_forces += seconds_between(t0, t1);
  times_.coupling += seconds_between(t1, t2) + seconds_between(t3, t4);
  times_.fluid += seconds_between(t2, t3);

  structure_.element_measures(x_, J_, stretch_);
  const ElementHealth health = element_health(J_);
  report.min_J = health.min_J;
  report.inverted = health.inverted;
  if (health.inverted > 0) {
    std::ostringstream msg;
    msg << "IBFE: " << health.inverted << " structure elements inverted (det F <= 0) at t = "
        << fluid_.state().time << " s; reduce dt below structure_dt()";
    throw std::runtime_error(msg.str());
  }
  return report;
}

}  // namespace gisim::solver
