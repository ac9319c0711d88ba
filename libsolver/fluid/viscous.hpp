#pragma once
// Variable-viscosity stress divergence on the staggered grid.
#include <array>

#include "libsolver/fluid/face_loops.hpp"
#include "libsolver/grid/grid.hpp"

namespace gisim::solver {

/// Calls out(c, f, value) once for every unknown face f of each component c, value being
/// div[mu (grad u + grad u^T)]_c [N/m^3] there. u [m/s] on faces, mu [Pa s] at cells, both with
/// ghosts filled. Normal stresses use cell viscosities, shear stresses the mean of the four
/// cells around each edge (second-order, conservative face-to-face stress exchange). Threaded
/// over k: out may write face f of component c but must not read what it writes.
template <class Out>
void for_each_viscous_force(const Grid& grid, const std::array<FaceBox, 3>& unknowns, const FaceField& u,
                            const Field& mu, Out&& out) {
  const double inv_h2 = 1.0 / (grid.h * grid.h);
  for (int c = 0; c < 3; ++c) {
    const std::ptrdiff_t sc = grid.stride(c);
    const double* uc = u.c[c].data();
    const int d1 = (c + 1) % 3, d2 = (c + 2) % 3;
    const std::ptrdiff_t s1 = grid.stride(d1), s2 = grid.stride(d2);
    const double* u1 = u.c[d1].data();
    const double* u2 = u.c[d2].data();
    // Shear stress on the edge between faces f and f + sd, times h.
    auto shear = [&](std::ptrdiff_t f, std::ptrdiff_t sd, const double* ud) {
      const double m = 0.25 * (mu[f] + mu[f - sc] + mu[f + sd] + mu[f + sd - sc]);
      return m * ((uc[f + sd] - uc[f]) + (ud[f + sd] - ud[f + sd - sc]));
    };
    for_each_face(grid, unknowns[c], [&](int, int, int, std::ptrdiff_t f) {
      const double normal = 2 * (mu[f] * (uc[f + sc] - uc[f]) - mu[f - sc] * (uc[f] - uc[f - sc]));
      const double t1 = shear(f, s1, u1) - shear(f - s1, s1, u1);
      const double t2 = shear(f, s2, u2) - shear(f - s2, s2, u2);
      out(c, f, (normal + t1 + t2) * inv_h2);
    });
  }
}

/// The stress operator's diagonal at face f of component c, times h^2 [Pa s]:
/// 2 mu_above + 2 mu_below + the means of the four edges around f (the coefficient of u_f in
/// for_each_viscous_force's stencil away from walls). mu(cell) gives a cell's viscosity.
template <class Mu>
double viscous_diagonal(const Grid& grid, int c, std::ptrdiff_t f, Mu&& mu) {
  const std::ptrdiff_t sc = grid.stride(c);
  double sum = 2 * (mu(f) + mu(f - sc));
  for (int d = 0; d < 3; ++d) {
    if (d == c) continue;
    const std::ptrdiff_t sd = grid.stride(d);
    for (const std::ptrdiff_t e : {f, f - sd})  // the edges above and below along d
      sum += 0.25 * (mu(e) + mu(e - sc) + mu(e + sd) + mu(e + sd - sc));
  }
  return sum;
}

/// Adds div[mu (grad u + grad u^T)] [N/m^3] to rhs at the unknown faces of each component
/// (for_each_viscous_force).
void add_viscous_force(const Grid& grid, const std::array<FaceBox, 3>& unknowns, const FaceField& u, const Field& mu,
                       FaceField& rhs);

}  // namespace gisim::solver
