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
  /// the grid's storage shape; only faces that are unknowns of the flow act on it).
  virtual void add_force_density(double t, FaceField& f) const = 0;

  /// False for a force held constant over a step (an immersed body spreads its midpoint force
  /// once before the fluid steps): the solver then asks once per step, not at every stage.
  virtual bool varies_within_step() const { return true; }
};

/// A force given by a function that adds its density at time t onto f (manufactured
/// solutions, tests, one-off loads).
class FunctionForce final : public ForceSource {
 public:
  explicit FunctionForce(std::function<void(double, FaceField&)> add) : add_(std::move(add)) {}
  void add_force_density(double t, FaceField& f) const override { add_(t, f); }

 private:
  std::function<void(double, FaceField&)> add_;
};

}  // namespace gisim::solver
