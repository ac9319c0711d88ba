#pragma once
// Boundary conditions of the six box faces and the ghost-layer fills they imply.
#include <array>
#include <string>

#include "libsolver/grid/grid.hpp"

namespace gisim::solver {

enum class BoundaryKind { NoSlip, FreeSlip, Periodic, Inflow, Outflow };

/// Case-file spelling of a kind ("no_slip", ...).
std::string to_string(BoundaryKind kind);

struct BoundaryFace {
  BoundaryKind kind = BoundaryKind::NoSlip;
  std::array<double, 3> velocity{{0, 0, 0}};  ///< prescribed velocity [m/s] (inflow only)
};

/// side[d][0] is the low face of direction d, side[d][1] the high face.
struct Boundaries {
  std::array<std::array<BoundaryFace, 2>, 3> side;
  bool periodic(int d) const { return side[d][0].kind == BoundaryKind::Periodic; }
  /// True where the normal velocity on that box face is imposed (walls, inflow).
  bool normal_velocity_fixed(int d, int s) const {
    BoundaryKind k = side[d][s].kind;
    return k == BoundaryKind::NoSlip || k == BoundaryKind::FreeSlip || k == BoundaryKind::Inflow;
  }
};

/// Half-open range [lo, hi) of face indices of component c along direction c whose
/// velocity is an unknown (boundary faces with imposed normal velocity are excluded).
std::array<int, 2> face_unknown_range(const Grid& grid, const Boundaries& bc, int c);

/// Ghost layers of a cell-centred scalar (level set, pressure-like fields): periodic
/// wrap or even reflection (zero normal gradient).
void fill_cell_ghosts(const Grid& grid, const Boundaries& bc, Field& q);

/// Ghost layers and imposed boundary values of the face velocity u [m/s]:
/// no-slip/inflow odd reflection about the wall value, free-slip even reflection of
/// tangential components, outflow zero gradient, periodic wrap.
void fill_velocity_ghosts(const Grid& grid, const Boundaries& bc, FaceField& u);

/// Ghost layers of the pressure (or a pressure increment): even reflection at walls
/// and inflow (zero normal gradient), odd at outflow (zero on the face), wrap.
void fill_pressure_ghosts(const Grid& grid, const Boundaries& bc, Field& p);

/// Ghost layers of a face-centred scalar (face density): even reflection or wrap.
void fill_face_scalar_ghosts(const Grid& grid, const Boundaries& bc, FaceField& q);

}  // namespace gisim::solver
