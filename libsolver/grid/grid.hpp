#pragma once
// Uniform Cartesian MAC grid and its index space.
//
// Every field (cell-centred or face-centred) is stored in one array shape:
// (nx + 1 + 2g) x (ny + 1 + 2g) x (nz + 1 + 2g) doubles, x fastest, with g ghost
// layers on each side. Using one shape for all fields costs ~5% memory at 64^3 but
// lets every stencil use the same strides. Index (i, j, k) means:
//   cell (i,j,k):   centre at lower + h*(i+1/2, j+1/2, k+1/2), valid 0 <= i < nx;
//   x-face (i,j,k): centre at lower + h*(i, j+1/2, k+1/2),     valid 0 <= i <= nx;
//   (y- and z-faces likewise). Ghost indices reach -g and n+g.
#include <array>
#include <cstddef>
#include <vector>

namespace gisim::solver {

/// Number of ghost layers: WENO5 needs 3 upwind cells.
constexpr int kGhost = 3;

/// Below this many stored entries loops run on one thread: thread start-up and
/// barriers cost more than the work, badly so on a loaded machine.
constexpr std::size_t kThreadedMinEntries = std::size_t(1) << 16;

struct Grid {
  std::array<int, 3> n{{0, 0, 0}};         ///< cells per direction
  std::array<double, 3> lower{{0, 0, 0}};  ///< domain lower corner [m]
  double h = 0;                            ///< cell size [m] (uniform)

  /// Stored extent per direction, ghosts included.
  int extent(int d) const { return n[d] + 1 + 2 * kGhost; }
  std::ptrdiff_t stride(int d) const {
    return d == 0 ? 1 : (d == 1 ? extent(0) : std::ptrdiff_t(extent(0)) * extent(1));
  }
  std::size_t size() const { return std::size_t(extent(0)) * extent(1) * extent(2); }
  std::ptrdiff_t index(int i, int j, int k) const {
    return (i + kGhost) + std::ptrdiff_t(extent(0)) * ((j + kGhost) + std::ptrdiff_t(extent(1)) * (k + kGhost));
  }
  bool threaded() const { return size() >= kThreadedMinEntries; }
  long cell_count() const { return long(n[0]) * n[1] * n[2]; }
  double cell_volume() const { return h * h * h; }
  /// Coordinate [m] of a cell centre (stagger = -1) or of the face normal to `stagger`.
  std::array<double, 3> position(int i, int j, int k, int stagger) const {
    std::array<double, 3> x{{lower[0] + h * (i + 0.5), lower[1] + h * (j + 0.5), lower[2] + h * (k + 0.5)}};
    if (stagger >= 0) x[stagger] -= 0.5 * h;
    return x;
  }
};

/// A scalar array over the grid's storage shape.
using Field = std::vector<double>;

/// Face-centred vector: component d lives on faces normal to d.
struct FaceField {
  std::array<Field, 3> c;
  void resize(const Grid& g, double value = 0) {
    for (auto& f : c) f.assign(g.size(), value);
  }
};

inline Field make_field(const Grid& g, double value = 0) { return Field(g.size(), value); }

}  // namespace gisim::solver
