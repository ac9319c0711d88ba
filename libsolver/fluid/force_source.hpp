#pragma once
// A force acting on the fluid: gravity-like body loads, an immersed body's spread force,
// tethers, surface tension. The flow solver sums every registered source into the force
// density f of its momentum equation, so a new force plugs in without touching the solver
// or the run loop.
#include <functional>
#include <utility>

#include "libsolver/grid/grid.hpp"

namespace gisim::solver {

class ForceSource {
 public:
  virtual ~ForceSource() = default;

  /// Adds this source's force density [N/m^3] at time t [s] onto the face values of f (f has
  /// the grid's storage shape; only faces that are unknowns of the flow act on it). density
  /// [kg/m^3] is the face density the solver advances momentum with at that time (the RK
  /// stage's transported density), so a body load rho a is exactly what gravity would add.
  virtual void add_force_density(double t, const FaceField& density, FaceField& f) const = 0;

  /// False for a force held constant over a step (an immersed body spreads its midpoint force
  /// once before the fluid steps): the solver then asks once per step, not at every stage.
  virtual bool varies_within_step() const { return true; }
};

/// A force given by a function that adds its density at time t onto f (manufactured
/// solutions, tests, one-off loads).
class FunctionForce final : public ForceSource {
 public:
  using Add = std::function<void(double t, const FaceField& density, FaceField& f)>;
  explicit FunctionForce(Add add) : add_(std::move(add)) {}
  void add_force_density(double t, const FaceField& density, FaceField& f) const override { add_(t, density, f); }

 private:
  Add add_;
};

}  // namespace gisim::solver
