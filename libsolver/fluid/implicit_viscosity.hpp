#pragma once
// Implicit step of the variable-viscosity stress on the staggered grid:
//   rho u - c div[mu (grad u + grad u^T)] = b   for the face velocity u,
// c = theta dt (theta = 1 backward Euler, 1/2 Crank-Nicolson). The three components are
// coupled by the transposed gradient, so all three are solved together. The operator is the
// one of add_viscous_force (fluid/viscous.hpp): a conservative stress exchange, hence
// symmetric, and with rho > 0 positive definite, so conjugate gradients apply. The
// preconditioner is the operator's own diagonal (Jacobi): it takes out the density and
// viscosity contrast face by face, which is where the conditioning of a two-phase problem is
// lost (a gas face beside liquid viscosities is 10^4 times stiffer than its neighbours at
// air/water contrast).
#include <array>

#include "libsolver/fluid/face_loops.hpp"
#include "libsolver/grid/boundary.hpp"
#include "libsolver/grid/grid.hpp"

namespace gisim::solver {

struct ViscousSolveStats {
  int iterations = 0;
  /// max over faces of |residual| / diagonal (the velocity correction [m/s] a Jacobi sweep would
  /// still make) divided by the same of the right-hand side (max |b| / diagonal, about the largest
  /// velocity): a relative velocity error, whatever the densities.
  double relative_residual = 0;
};

class ImplicitViscousSolver {
 public:
  /// grid, boundaries and the unknown faces of each component (FlowSolver::unknown_faces()).
  ImplicitViscousSolver(const Grid& grid, const Boundaries& bc, const std::array<FaceBox, 3>& unknowns);

  /// Solves rho u - c div[mu (grad u + grad u^T)] = b at the unknown faces.
  /// rho [kg/m^3] on faces, mu [Pa s] at cells (ghosts filled), c [s], b [kg/(m^2 s)]
  /// (momentum density) at the unknown faces. u [m/s]: in, the first guess with its boundary
  /// values and ghosts filled; out, the solution with ghosts filled. Stops when
  /// relative_residual <= tolerance or after max_iterations.
  ViscousSolveStats solve(const FaceField& rho, const Field& mu, double c, const FaceField& b, FaceField& u,
                          double tolerance, int max_iterations);

 private:
  /// out = rho x - c div[mu (grad x + grad x^T)] at the unknown faces; x's ghosts filled.
  void apply(const FaceField& rho, const Field& mu, double c, const FaceField& x, FaceField& out) const;

  Grid grid_;
  Boundaries bc_;
  /// bc_ with the prescribed inflow velocities set to zero: the search directions' conditions.
  Boundaries homogeneous_bc_;
  std::array<FaceBox, 3> unknowns_;
  FaceField diagonal_, residual_, preconditioned_, direction_, product_;
};

}  // namespace gisim::solver
