#include "libsolver/fluid/viscous.hpp"

namespace gisim::solver {

void add_viscous_force(const Grid& grid, const std::array<FaceBox, 3>& unknowns, const FaceField& u, const Field& mu,
                       FaceField& rhs) {
  for_each_viscous_force(grid, unknowns, u, mu, [&](int c, std::ptrdiff_t f, double value) { rhs.c[c][f] += value; });
}

}  // namespace gisim::solver
