#include "libsolver/fluid/transport.hpp"

#include <cmath>

namespace gisim::solver {

double cui_face_value(double U, double C, double D) {
  // Normalised variable c = (C - U)/(D - U), classified without dividing:
  // with s = sign(D - U), num = s (C - U) and den = |D - U|, c <= x  <=>  num <= x den.
  const double range = D - U;
  const double num = range >= 0 ? C - U : U - C, den = std::abs(range);
  if (num <= 0 || num > den) return C;                     // local extremum: first-order upwind
  if (13 * num <= 2 * den) return U + 3 * (C - U);         // c in (0, 2/13]
  if (5 * num <= 4 * den) return (5 * C + 2 * D - U) / 6;  // cubic upwind: 5/6 C + 1/3 D - 1/6 U
  return D;                                                // c in (4/5, 1]
}

void convective_rhs(const Grid& grid, const std::array<FaceBox, 3>& unknowns, const FaceField& a, const FaceField& rho,
                    const FaceField& u, Field& flux_rho, Field& flux_m, FaceField& rhs_rho, FaceField& rhs_m) {
  const double inv_h = 1.0 / grid.h;
  for (int c = 0; c < 3; ++c) {
    const FaceBox& box = unknowns[c];
    for_each_face(grid, box, [&](int, int, int, std::ptrdiff_t f) {
      rhs_rho.c[c][f] = 0;
      rhs_m.c[c][f] = 0;
    });
    const std::ptrdiff_t sc = grid.stride(c);
    const double* r = rho.c[c].data();
    const double* q = u.c[c].data();
    for (int d = 0; d < 3; ++d) {
      const std::ptrdiff_t sd = grid.stride(d);
      const double* ad = a.c[d].data();
      // Fluxes through the upper d-side of every control volume from lo-1 to hi-1.
      FaceBox fbox = box;
      fbox.lo[d] -= 1;
      for_each_face(grid, fbox, [&](int, int, int, std::ptrdiff_t f) {
        // Advecting velocity on the control-volume side: at a cell centre when
        // d == c, on an edge otherwise.
        const double vel = d == c ? 0.5 * (ad[f] + ad[f + sd]) : 0.5 * (ad[f + sd] + ad[f + sd - sc]);
        double rs, us;
        if (vel >= 0) {
          rs = cui_face_value(r[f - sd], r[f], r[f + sd]);
          us = cui_face_value(q[f - sd], q[f], q[f + sd]);
        } else {
          rs = cui_face_value(r[f + 2 * sd], r[f + sd], r[f]);
          us = cui_face_value(q[f + 2 * sd], q[f + sd], q[f]);
        }
        flux_rho[f] = vel * rs;
        flux_m[f] = vel * rs * us;
      });
      for_each_face(grid, box, [&](int, int, int, std::ptrdiff_t f) {
        rhs_rho.c[c][f] -= (flux_rho[f] - flux_rho[f - sd]) * inv_h;
        rhs_m.c[c][f] -= (flux_m[f] - flux_m[f - sd]) * inv_h;
      });
    }
  }
}

}  // namespace gisim::solver
