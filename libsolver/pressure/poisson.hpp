#pragma once
// Variable-coefficient pressure Poisson problem  div(beta grad q) = r  on the cells of
// a MAC grid, solved with hypre's structured-grid PCG preconditioned by PFMG
// multigrid (one V(2,2) cycle per iteration), retried with SMG multigrid where that
// fails. Walls and inflow faces give homogeneous Neumann conditions, outflow faces
// q = 0 on the face, periodic wraps.
// hypre and MPI types stay inside poisson.cpp.
#include <memory>

#include "libsolver/grid/boundary.hpp"
#include "libsolver/grid/grid.hpp"

namespace gisim::solver {

struct PoissonStats {
  int iterations = 0;            ///< of the first solver, PCG + PFMG
  double relative_residual = 0;  ///< at the end (after the retry, if there was one)
  /// A first solve that ended above the tolerance is retried once by PCG + SMG from its last
  /// iterate: then retried is set, first_relative_residual is where the first one ended and
  /// retry_iterations counts the second one's iterations.
  bool retried = false;
  double first_relative_residual = 0;
  int retry_iterations = 0;
};

class PoissonSolver {
 public:
  /// Builds the hypre grid and matrix structure (calls MPI_Init if nobody has).
  PoissonSolver(const Grid& grid, const Boundaries& bc);
  ~PoissonSolver();
  PoissonSolver(const PoissonSolver&) = delete;
  PoissonSolver& operator=(const PoissonSolver&) = delete;

  /// Solves div(beta grad q) = rhs for q at interior cells, starting from the q passed
  /// in (the previous step's increment is a good first guess).
  /// beta [m^3/kg] on faces (1/rho), rhs at cells (the projection passes
  /// div(u*)/dt [1/s^2], giving q in Pa), all in the grid's storage shape. Without a
  /// Dirichlet (outflow) face the problem is singular: rhs is shifted to zero mean
  /// and the returned q has zero mean. tolerance is relative to ||rhs||_2. A solve above it
  /// is retried once with the stronger PCG + SMG (PoissonStats::retried).
  PoissonStats solve(const FaceField& beta, const Field& rhs, Field& q, double tolerance, int max_iterations);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gisim::solver
