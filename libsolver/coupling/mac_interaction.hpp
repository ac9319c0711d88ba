#pragma once
// Eulerian-Lagrangian interaction on the flow core's MAC grid (paper eqs. 5 and 6):
//   spreading      f_c(x) += sum_q F_q,c delta_h(x - X_q)          [N] -> [N/m^3]
//   interpolation  U_q,c   = sum_x u_c(x) delta_h(x - X_q) h^3      [m/s] -> [m/s]
// for each face component c at its own staggered position (grid.hpp: component c lives on
// faces normal to c, at lower + h (i + 1/2 - delta_cd/2) along d). The two operators are
// adjoint in the stored arrays: sum_x h^3 (S F)(x) . u(x) = sum_q F_q . (J u)_q.
//
// The stencil of every point must lie inside the stored array (ghosts included, index -g to
// n + g per direction); otherwise the call throws std::runtime_error naming the point.
// Spreading adds into whatever stored faces the stencil covers, ghost and boundary faces
// included; interpolation reads them, so fill the velocity ghosts first. In periodic
// directions fold_periodic_ghosts moves the ghost contributions onto their images; next to
// walls the structure must stay 2 cells inside (forces on ghost faces are lost there).
#include <vector>

#include "libsolver/coupling/delta_kernel.hpp"
#include "libsolver/grid/boundary.hpp"
#include "libsolver/grid/grid.hpp"
#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::solver {

/// Adds every stored entry of f outside the valid index range [0, n) of a periodic direction
/// onto its periodic image (index mod n) and zeroes it, direction by direction, so spread
/// forces that reached ghost faces act on the fluid's unknowns. With the flow core's wrap
/// ghost fill this keeps spreading the adjoint of interpolation over the unknown faces.
void fold_periodic_ghosts(const Grid& grid, const Boundaries& bc, FaceField& f);

class MacInteraction {
 public:
  MacInteraction(const Grid& grid, DeltaKernel kernel);

  const Grid& grid() const { return grid_; }
  DeltaKernel kernel() const { return kernel_; }

  /// U (P x 3, resized) [m/s]: the face velocity u interpolated at points X (P x 3) [m].
  /// Threaded over points.
  void interpolate(const FaceField& u, const geom::Points3& X, geom::Points3& U) const;

  /// Adds the point forces F (P x 3) [N] at X (P x 3) [m] to the face force density f
  /// [N/m^3] (f must have the grid's storage shape). Threaded over slabs of the longest axis
  /// wide enough that no two stencils of a pass overlap, so the sum order, and with it every
  /// bit of the result, does not depend on the thread count.
  void spread(const geom::Points3& X, const geom::Points3& F, FaceField& f);

 private:
  /// Index of the first point whose stencil leaves the stored array, or -1.
  Eigen::Index first_point_outside(const geom::Points3& X) const;
  [[noreturn]] void throw_outside(const geom::Points3& X, Eigen::Index q) const;

  Grid grid_;
  DeltaKernel kernel_;
  int slab_axis_ = 0, slab_width_ = 1, slab_count_ = 0;
  std::vector<int> slab_start_, slab_fill_, slab_points_;
};

}  // namespace gisim::solver
