#pragma once
// Level-set operators: smoothed Heaviside, WENO5 advection, reinitialisation,
// phase volume. phi [m] is cell-centred, negative in the "inside" fluid.
#include <Eigen/Core>
#include <cmath>

#include "libsolver/grid/boundary.hpp"
#include "libsolver/grid/grid.hpp"

namespace gisim::solver {

/// Smoothed Heaviside of half-width eps [m]: 0 for phi <= -eps, 1 for phi >= eps,
/// 1/2 (1 + phi/eps + sin(pi phi/eps)/pi) between.
double smoothed_heaviside(double phi, double eps);

/// rhs = -u . grad(phi) [m/s] at interior cells with fifth-order WENO (Jiang & Peng)
/// upwind derivatives; u is the face velocity [m/s] averaged to cell centres.
/// Cells with |phi| > band [m] get rhs = 0 (narrow band: reinitialisation restores
/// the far field; pass infinity to advect everywhere). phi's ghosts must be filled.
void level_set_advection_rhs(const Grid& grid, const FaceField& u, const Field& phi, double band, Field& rhs);

/// Reinitialises phi toward a signed distance |grad phi| = 1 by fast sweeping
/// (Zhao 2005, first-order Godunov update). Cells adjacent to the zero contour are
/// pinned: to phi/|grad phi| (central slopes) where |grad phi| is off by more than
/// 10%, to their own value otherwise, so the contour stays put; the rest follow by
/// sweeping. Distances are clipped to cap [m] (the solver only needs them inside
/// its advection band). keep_band_cells is the
/// width of the kept band in cells. `work` is caller-owned scratch of the storage
/// shape. Returns the number of pinned (kept or rescaled) cells.
long reinitialise(const Grid& grid, const Boundaries& bc, Field& phi, Field& work, double cap = HUGE_VAL,
                  double keep_band_cells = 3.0);

struct PhaseMeasure {
  double volume = 0;                                   ///< [m^3]
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< [m]
};

/// Volume and centroid of the inside (phi < 0) phase using 1 - H_eps(phi) as the
/// indicator, and of the outside phase using H_eps(phi).
std::array<PhaseMeasure, 2> phase_measures(const Grid& grid, const Field& phi, double eps);

/// Shifts phi [m] by one constant s (every stored entry, ghosts included, so their fills stay
/// valid) such that the inside volume of phase_measures equals target_volume [m^3] to 1e-13
/// of itself (Newton on s, dV/ds = -sum delta_eps(phi + s) h^3). A uniform shift moves the
/// interface along its normal by s everywhere and keeps |grad phi|: it restores the phase's
/// volume without changing the interface's shape. Returns s [m] (0 without an interface).
double correct_inside_volume(const Grid& grid, Field& phi, double eps, double target_volume);

}  // namespace gisim::solver
