#include "libsolver/fluid/viscous.hpp"

namespace gisim::solver {

void add_viscous_force(const Grid& grid, const std::array<FaceBox, 3>& unknowns, const FaceField& u, const Field& mu,
                       FaceField& rhs) {
  const double inv_h = 1.0 / grid.h, inv_h2 = inv_h * inv_h;
  for (int c = 0; c < 3; ++c) {
    const std::ptrdiff_t sc = grid.stride(c);
    const double* uc = u.c[c].data();
    double* out = rhs.c[c].data();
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
      out[f] += (normal + t1 + t2) * inv_h2;
    });
  }
}

}  // namespace gisim::solver
