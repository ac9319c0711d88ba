#include "libsolver/pressure/poisson.hpp"

#include <HYPRE_struct_ls.h>
#include <string>
#include <stdexcept>
#include <cstdio>
#include <cmath>
#include <mpi.h>

#include <cstdlib>
#include <vector>

namespace gisim::solver {

namespace {
void finalize_mpi() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}
void ensure_mpi() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    MPI_Init(nullptr, nullptr);
    std::atexit(finalize_mpi);
  }
}
}  // namespace

struct PoissonSolver::Impl {
  Grid grid;
  Boundaries bc;
  HYPRE_StructGrid hgrid = nullptr;
  HYPRE_StructStencil stencil = nullptr;
  HYPRE_StructMatrix A = nullptr;
  HYPRE_StructVector b = nullptr, x = nullptr;
  int lower[3] = {0, 0, 0}, upper[3] = {0, 0, 0};
  std::vector<double> matrix_values, vector_values;
  std::vector<double> plane_sums;
  bool singular = true;
  bool any_periodic = false;  ///< picks PFMG's smoother (see solve())
};

PoissonSolver::PoissonSolver(const Grid& grid, const Boundaries& bc) : impl_(new Impl) {
  ensure_mpi();
  Impl& m = *impl_;
  m.grid = grid;
  m.bc = bc;
  for (int d = 0; d < 3; ++d) {
    m.upper[d] = grid.n[d] - 1;
    for (int s = 0; s < 2; ++s)
      if (bc.side[d][s].kind == BoundaryKind::Outflow) m.singular = false;
  }
  HYPRE_StructGridCreate(MPI_COMM_SELF, 3, &m.hgrid);
  HYPRE_StructGridSetExtents(m.hgrid, m.lower, m.upper);
  int periodic[3];
  for (int d = 0; d < 3; ++d) {
    periodic[d] = bc.periodic(d) ? grid.n[d] : 0;
    m.any_periodic = m.any_periodic || bc.periodic(d);
  }
  HYPRE_StructGridSetPeriodic(m.hgrid, periodic);
  HYPRE_StructGridAssemble(m.hgrid);
  HYPRE_StructStencilCreate(3, 7, &m.stencil);
  int offsets[7][3] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  for (int e = 0; e < 7; ++e) HYPRE_StructStencilSetElement(m.stencil, e, offsets[e]);
  HYPRE_StructMatrixCreate(MPI_COMM_SELF, m.hgrid, m.stencil, &m.A);
  HYPRE_StructMatrixInitialize(m.A);
  HYPRE_StructVectorCreate(MPI_COMM_SELF, m.hgrid, &m.b);
  HYPRE_StructVectorInitialize(m.b);
  HYPRE_StructVectorCreate(MPI_COMM_SELF, m.hgrid, &m.x);
  HYPRE_StructVectorInitialize(m.x);
  m.matrix_values.resize(7 * std::size_t(grid.cell_count()));
  m.vector_values.resize(std::size_t(grid.cell_count()));
  m.plane_sums.resize(grid.n[2]);
}

PoissonSolver::~PoissonSolver() {
  Impl& m = *impl_;
  HYPRE_StructVectorDestroy(m.x);
  HYPRE_StructVectorDestroy(m.b);
  HYPRE_StructMatrixDestroy(m.A);
  HYPRE_StructStencilDestroy(m.stencil);
  HYPRE_StructGridDestroy(m.hgrid);
}

namespace {
// "pressure solve: face coefficient 1/rho = V m^3/kg on the z face between cells (i, j, k-1) and
// (i, j, k) is not a positive number ...", for the first face <= 0 the matrix uses.
std::string first_bad_coefficient(const Grid& g, const FaceField& beta) {
  static const char* axes[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < g.n[2] + (d == 2); ++k)
      for (int j = 0; j < g.n[1] + (d == 1); ++j)
        for (int i = 0; i < g.n[0] + (d == 0); ++i) {
          const double v = beta.c[d][g.index(i, j, k)];
          if (!(v <= 0)) continue;
          int below[3] = {i, j, k};
          --below[d];
          const int at[3] = {i, j, k};
          char where[96];
          if (below[d] < 0)
            std::snprintf(where, sizeof where, "below cell (%d, %d, %d)", i, j, k);
          else if (at[d] == g.n[d])
            std::snprintf(where, sizeof where, "above cell (%d, %d, %d)", below[0], below[1], below[2]);
          else
            std::snprintf(where, sizeof where, "between cells (%d, %d, %d) and (%d, %d, %d)", below[0], below[1],
                          below[2], i, j, k);
          char text[320];
          std::snprintf(text, sizeof text,
                        "pressure solve: face coefficient 1/rho = %.6g m^3/kg on the %s face %s is not a positive "
                        "number (a face density <= 0 makes the pressure matrix indefinite)",
                        v, axes[d], where);
          return text;
        }
  return "pressure solve: a face coefficient is not a positive number";
}

// Makes the singular (pure Neumann/periodic) system regular without changing the
// solution of a compatible right-hand side: q is fixed to 0 in cell (0,0,0), its
// redundant equation is replaced by the identity and its couplings are removed from
// the neighbours' rows, keeping the matrix symmetric positive definite. (PFMG's
// red-black smoother can diverge on the singular hierarchy, hypre issue #1535.)
void pin_first_cell(const Grid& g, const Boundaries& bc, std::vector<double>& matrix, std::vector<double>& rhs) {
  const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
  double* a0 = &matrix[0];
  const double diag = a0[0];
  for (int e = 1; e < 7; ++e) a0[e] = 0;
  rhs[0] = 0;
  // Neighbour rows: entry pointing back at cell 0 (periodic wraps included).
  const int neighbour[6][3] = {{nx - 1, 0, 0}, {1, 0, 0}, {0, ny - 1, 0}, {0, 1, 0}, {0, 0, nz - 1}, {0, 0, 1}};
  const int back_entry[6] = {2, 1, 4, 3, 6, 5};
  for (int n = 0; n < 6; ++n) {
    const int d = n / 2;
    if (g.n[d] == 1) continue;
    if (n % 2 == 0 && !bc.periodic(d)) continue;
    const std::size_t row =
        std::size_t(neighbour[n][0]) + std::size_t(nx) * (neighbour[n][1] + std::size_t(ny) * neighbour[n][2]);
    matrix[7 * row + back_entry[n]] = 0;
  }
  a0[0] = diag > 0 ? diag : 1;
}
}  // namespace

PoissonStats PoissonSolver::solve(const FaceField& beta, const Field& rhs, Field& q, double tolerance,
                                  int max_iterations) {
  Impl& m = *impl_;
  const Grid& g = m.grid;
  const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
  const double inv_h2 = 1.0 / (g.h * g.h);
  // Assemble -div(beta grad q) (SPD) and b = -rhs, with rhs made compatible when singular.
#pragma omp parallel for schedule(static) if (g.threaded())
  for (int k = 0; k < nz; ++k) {
    double sum = 0;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) sum += rhs[g.index(i, j, k)];
    m.plane_sums[k] = sum;
  }
  double mean = 0;
  for (int k = 0; k < nz; ++k) mean += m.plane_sums[k];
  mean = m.singular ? mean / double(g.cell_count()) : 0.0;
  // A coefficient <= 0 (a face density <= 0) makes the matrix indefinite: PCG would break down
  // or return a wrong pressure without a word.
  bool positive = true;
#pragma omp parallel for schedule(static) reduction(&& : positive) if (g.threaded())
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::ptrdiff_t c = g.index(i, j, k);
        const std::size_t row = std::size_t(i) + std::size_t(nx) * (j + std::size_t(ny) * k);
        double* a = &m.matrix_values[7 * row];
        const int idx[3] = {i, j, k};
        double diag = 0;
        for (int d = 0; d < 3; ++d) {
          const std::ptrdiff_t s = g.stride(d);
          for (int side = 0; side < 2; ++side) {
            const bool on_boundary = side == 0 ? idx[d] == 0 : idx[d] == g.n[d] - 1;
            const double w = beta.c[d][side == 0 ? c : c + s] * inv_h2;
            // NaN passes here: a blow-up is reported by the velocity check that names it.
            positive = positive && !(w <= 0);
            double off = -w;
            if (on_boundary && !m.bc.periodic(d)) {
              off = 0;
              // Outflow: q = 0 on the face, i.e. ghost = -inside.
              diag += m.bc.side[d][side].kind == BoundaryKind::Outflow ? 2 * w : 0;
            } else {
              diag += w;
            }
            a[1 + 2 * d + side] = off;
          }
        }
        a[0] = diag;
        m.vector_values[row] = -(rhs[c] - mean);
      }
  if (!positive) throw std::runtime_error(first_bad_coefficient(g, beta));
  if (m.singular) pin_first_cell(g, m.bc, m.matrix_values, m.vector_values);
  int entries[7] = {0, 1, 2, 3, 4, 5, 6};
  HYPRE_StructMatrixSetBoxValues(m.A, m.lower, m.upper, 7, entries, m.matrix_values.data());
  HYPRE_StructMatrixAssemble(m.A);
  HYPRE_StructVectorSetBoxValues(m.b, m.lower, m.upper, m.vector_values.data());
  HYPRE_StructVectorAssemble(m.b);
  // First guess: the caller's q, shifted so that the pinned cell holds 0.
  const double q0 = m.singular ? q[g.index(0, 0, 0)] : 0.0;
#pragma omp parallel for schedule(static) if (g.threaded())
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        m.vector_values[std::size_t(i) + std::size_t(nx) * (j + std::size_t(ny) * k)] = q[g.index(i, j, k)] - q0;
  HYPRE_StructVectorSetBoxValues(m.x, m.lower, m.upper, m.vector_values.data());
  HYPRE_StructVectorAssemble(m.x);

  // PCG on ||r||_2 / ||b||_2, shared by both rungs.
  auto make_pcg = [&] {
    HYPRE_StructSolver solver;
    HYPRE_StructPCGCreate(MPI_COMM_SELF, &solver);
    HYPRE_StructPCGSetMaxIter(solver, max_iterations);
    HYPRE_StructPCGSetTol(solver, tolerance);
    HYPRE_StructPCGSetTwoNorm(solver, 1);
    HYPRE_StructPCGSetRelChange(solver, 0);
    HYPRE_StructPCGSetLogging(solver, 1);
    return solver;
  };
  HYPRE_StructSolver pcg = make_pcg(), pfmg;
  HYPRE_StructPFMGCreate(MPI_COMM_SELF, &pfmg);
  HYPRE_StructPFMGSetMaxIter(pfmg, 1);
  HYPRE_StructPFMGSetTol(pfmg, 0.0);
  HYPRE_StructPFMGSetZeroGuess(pfmg);
  // Symmetric red-black Gauss-Seidel keeps the preconditioner SPD for PCG. Two
  // sweeps each way and no skipped relaxation: on the 64^3 density-ratio-1000
  // benchmark this took 10 PCG iterations per step instead of 24 with one sweep and
  // PFMG's default skipping, and 10% less CPU time per step overall.
  // With a periodic direction PFMG's coarse levels shrink that direction to one or two
  // cells, where a cell is its own red-black neighbour: the smoother is then no longer
  // symmetric and PCG breaks down (a 32x4x32 box periodic in y stopped at relative
  // residual 0.8, or ran 200 iterations without converging). Weighted Jacobi stays
  // symmetric on every level: 9-13 iterations on the same boxes at ratios 1 and 1000.
  HYPRE_StructPFMGSetRelaxType(pfmg, m.any_periodic ? 1 : 2);
  HYPRE_StructPFMGSetNumPreRelax(pfmg, 2);
  HYPRE_StructPFMGSetNumPostRelax(pfmg, 2);
  HYPRE_StructPFMGSetSkipRelax(pfmg, 0);
  HYPRE_StructPCGSetPrecond(pcg, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup, pfmg);
  HYPRE_StructPCGSetup(pcg, m.A, m.b, m.x);
  HYPRE_StructPCGSolve(pcg, m.A, m.b, m.x);
  PoissonStats stats;
  HYPRE_StructPCGGetNumIterations(pcg, &stats.iterations);
  HYPRE_StructPCGGetFinalRelativeResidualNorm(pcg, &stats.relative_residual);
  HYPRE_StructPFMGDestroy(pfmg);
  HYPRE_StructPCGDestroy(pcg);
  HYPRE_ClearAllErrors();  // a not-converged PCG sets an error flag; the caller inspects stats

  // The stronger rung: PCG preconditioned by SMG, whose plane smoothers solve exactly along
  // two directions at a time (robust where coefficients jump across thin layers, which PFMG's
  // point smoothers are not), from PFMG's last iterate. Several times dearer per iteration, so
  // it is the retry, not the default.
  if (!(stats.relative_residual <= tolerance)) {
    stats.first_relative_residual = stats.relative_residual;
    stats.retried = true;
    HYPRE_StructSolver smg;
    pcg = make_pcg();
    HYPRE_StructSMGCreate(MPI_COMM_SELF, &smg);
    HYPRE_StructSMGSetMemoryUse(smg, 0);
    HYPRE_StructSMGSetMaxIter(smg, 1);
    HYPRE_StructSMGSetTol(smg, 0.0);
    HYPRE_StructSMGSetZeroGuess(smg);
    HYPRE_StructSMGSetNumPreRelax(smg, 1);
    HYPRE_StructSMGSetNumPostRelax(smg, 1);
    HYPRE_StructPCGSetPrecond(pcg, HYPRE_StructSMGSolve, HYPRE_StructSMGSetup, smg);
    HYPRE_StructPCGSetup(pcg, m.A, m.b, m.x);
    HYPRE_StructPCGSolve(pcg, m.A, m.b, m.x);
    HYPRE_StructPCGGetNumIterations(pcg, &stats.retry_iterations);
    HYPRE_StructPCGGetFinalRelativeResidualNorm(pcg, &stats.relative_residual);
    HYPRE_StructSMGDestroy(smg);
    HYPRE_StructPCGDestroy(pcg);
    HYPRE_ClearAllErrors();
  }

  HYPRE_StructVectorGetBoxValues(m.x, m.lower, m.upper, m.vector_values.data());
  double q_mean = 0;
  if (m.singular) {
    for (int k = 0; k < nz; ++k) {
      double sum = 0;
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          sum += m.vector_values[std::size_t(i) + std::size_t(nx) * (j + std::size_t(ny) * k)];
      q_mean += sum;
    }
    q_mean /= double(g.cell_count());
  }
#pragma omp parallel for schedule(static) if (g.threaded())
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        q[g.index(i, j, k)] = m.vector_values[std::size_t(i) + std::size_t(nx) * (j + std::size_t(ny) * k)] - q_mean;
  return stats;
}

}  // namespace gisim::solver
