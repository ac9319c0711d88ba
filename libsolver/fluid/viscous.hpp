#pragma once
// Variable-viscosity stress divergence on the staggered grid.
#include <array>

#include "libsolver/fluid/face_loops.hpp"
#include "libsolver/grid/grid.hpp"

namespace gisim::solver {

/// Adds div[mu (grad u + grad u^T)] [N/m^3] to rhs at the unknown faces of each
/// component. u [m/s] on faces, mu [Pa s] at cells, both with ghosts filled. Normal
/// stresses use cell viscosities, shear stresses the mean of the four cells around
/// each edge (second-order, conservative face-to-face stress exchange).
void add_viscous_force(const Grid& grid, const std::array<FaceBox, 3>& unknowns, const FaceField& u, const Field& mu,
                       FaceField& rhs);

}  // namespace gisim::solver
