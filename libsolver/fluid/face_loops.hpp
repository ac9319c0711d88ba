#pragma once
// Iteration over the unknown faces of one velocity component.
#include <array>

#include "libsolver/grid/grid.hpp"

namespace gisim::solver {

/// Index box of the unknown faces of component c: [lo[d], hi[d]) per direction;
/// along c it comes from face_unknown_range, across it is [0, n).
struct FaceBox {
  std::array<int, 3> lo{{0, 0, 0}}, hi{{0, 0, 0}};
};

/// Calls body(i, j, k, index) for every face in the box, threaded over k.
template <class Body>
void for_each_face(const Grid& grid, const FaceBox& box, Body&& body) {
#pragma omp parallel for schedule(static) if (grid.threaded())
  for (int k = box.lo[2]; k < box.hi[2]; ++k)
    for (int j = box.lo[1]; j < box.hi[1]; ++j) {
      std::ptrdiff_t c = grid.index(box.lo[0], j, k);
      for (int i = box.lo[0]; i < box.hi[0]; ++i, ++c) body(i, j, k, c);
    }
}

}  // namespace gisim::solver
