#pragma once
// Consistent mass-momentum transport on the staggered grid (Nangia et al. 2019):
// the face density and the face momentum are advected with the same mass flux.
#include <array>

#include "libsolver/fluid/face_loops.hpp"
#include "libsolver/grid/grid.hpp"

namespace gisim::solver {

/// Cubic upwind interpolation (CUI) limited in normalised-variable form: the value
/// on a control-volume face from the far-upwind U, upwind C and downwind D values.
/// Bounded (TVD) and third order where the profile is smooth and monotone.
double cui_face_value(double U, double C, double D);

/// Convective right-hand sides at the unknown faces of each component c:
///   rhs_rho_c = -div(a rho*),   rhs_m_c = -div(a rho* u*),
/// where a [m/s] is the advecting face velocity interpolated to the faces of the
/// staggered control volumes, and rho* [kg/m^3], u* [m/s] are CUI-upwinded values of
/// the face density rho and face velocity u. All ghosts must be filled.
/// flux_rho and flux_m are scratch fields of the storage shape.
void convective_rhs(const Grid& grid, const std::array<FaceBox, 3>& unknowns, const FaceField& a, const FaceField& rho,
                    const FaceField& u, Field& flux_rho, Field& flux_m, FaceField& rhs_rho, FaceField& rhs_m);

}  // namespace gisim::solver
