#include "libsolver/grid/boundary.hpp"

namespace gisim::solver {

std::string to_string(BoundaryKind kind) {
  switch (kind) {
    case BoundaryKind::NoSlip:
      return "no_slip";
    case BoundaryKind::FreeSlip:
      return "free_slip";
    case BoundaryKind::Periodic:
      return "periodic";
    case BoundaryKind::Inflow:
      return "inflow";
    case BoundaryKind::Outflow:
      return "outflow";
  }
  return "?";
}

std::array<int, 2> face_unknown_range(const Grid& grid, const Boundaries& bc, int c) {
  const int n = grid.n[c];
  if (bc.periodic(c)) return {0, n};
  return {bc.normal_velocity_fixed(c, 0) ? 1 : 0, bc.normal_velocity_fixed(c, 1) ? n : n + 1};
}

namespace {

enum class Rule { Even, Odd, Copy };

// Applies `assign(ghost_index, source_index, side)` along direction d for every line
// through the full stored extent of the other two directions (so corners are filled
// once all three directions have been processed in order).
template <class F>
void for_each_line(const Grid& grid, int d, F&& visit) {
  const int a = (d + 1) % 3, b = (d + 2) % 3;
  const int na = grid.extent(a), nb = grid.extent(b);
#pragma omp parallel for collapse(2) schedule(static) if (grid.threaded())
  for (int jb = 0; jb < nb; ++jb)
    for (int ja = 0; ja < na; ++ja) {
      std::array<int, 3> idx{};
      idx[a] = ja - kGhost;
      idx[b] = jb - kGhost;
      idx[d] = 0;
      visit(grid.index(idx[0], idx[1], idx[2]));
    }
}

// Ghost fill along d for a quantity centred in cells along d (stagger = false) or on
// faces normal to d (stagger = true). `wall[s]` is the value on the box face used by
// odd reflection.
void fill_direction(const Grid& grid, const Boundaries& bc, int d, bool on_faces, Rule low, Rule high,
                    const std::array<double, 2>& wall, bool set_boundary_face, Field& q) {
  const int n = grid.n[d];
  const std::ptrdiff_t s = grid.stride(d);
  const bool periodic = bc.periodic(d);
  for_each_line(grid, d, [&](std::ptrdiff_t base) {
    double* line = q.data() + base;  // line[m * s] is index m along d
    if (periodic) {
      if (on_faces) line[n * s] = line[0];
      for (int m = 1; m <= kGhost; ++m) line[-m * s] = line[(n - m) * s];
      for (int m = on_faces ? 1 : 0; m <= kGhost; ++m) line[(n + m) * s] = line[m * s];
      return;
    }
    if (on_faces) {
      if (set_boundary_face && low == Rule::Odd) line[0] = wall[0];
      if (set_boundary_face && high == Rule::Odd) line[n * s] = wall[1];
      for (int m = 1; m <= kGhost; ++m) {
        line[-m * s] = low == Rule::Odd ? 2 * wall[0] - line[m * s] : (low == Rule::Even ? line[m * s] : line[0]);
        line[(n + m) * s] = high == Rule::Odd ? 2 * wall[1] - line[(n - m) * s]
                                              : (high == Rule::Even ? line[(n - m) * s] : line[n * s]);
      }
    } else {
      for (int m = 1; m <= kGhost; ++m) {
        line[-m * s] = low == Rule::Odd ? 2 * wall[0] - line[(m - 1) * s] : line[(m - 1) * s];
        line[(n - 1 + m) * s] = high == Rule::Odd ? 2 * wall[1] - line[(n - m) * s] : line[(n - m) * s];
      }
      line[(n + kGhost) * s] = line[(n + kGhost - 1) * s];
    }
  });
}

}  // namespace

void fill_cell_ghosts(const Grid& grid, const Boundaries& bc, Field& q) {
  for (int d = 0; d < 3; ++d) fill_direction(grid, bc, d, false, Rule::Even, Rule::Even, {0, 0}, false, q);
}

void fill_pressure_ghosts(const Grid& grid, const Boundaries& bc, Field& p) {
  for (int d = 0; d < 3; ++d) {
    std::array<Rule, 2> rule{};
    for (int s = 0; s < 2; ++s) rule[s] = bc.side[d][s].kind == BoundaryKind::Outflow ? Rule::Odd : Rule::Even;
    fill_direction(grid, bc, d, false, rule[0], rule[1], {0, 0}, false, p);
  }
}

void fill_face_scalar_ghosts(const Grid& grid, const Boundaries& bc, FaceField& q) {
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) fill_direction(grid, bc, d, c == d, Rule::Even, Rule::Even, {0, 0}, false, q.c[c]);
}

void fill_velocity_ghosts(const Grid& grid, const Boundaries& bc, FaceField& u) {
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) {
      std::array<Rule, 2> rule{};
      std::array<double, 2> wall{};
      for (int s = 0; s < 2; ++s) {
        const BoundaryFace& f = bc.side[d][s];
        switch (f.kind) {
          case BoundaryKind::NoSlip:
            rule[s] = Rule::Odd;
            wall[s] = 0;
            break;
          case BoundaryKind::Inflow:
            rule[s] = Rule::Odd;
            wall[s] = f.velocity[c];
            break;
          case BoundaryKind::FreeSlip:
            rule[s] = c == d ? Rule::Odd : Rule::Even;
            wall[s] = 0;
            break;
          // Zero-gradient: the normal component on the face itself is an unknown.
          case BoundaryKind::Outflow:
            rule[s] = c == d ? Rule::Copy : Rule::Even;
            break;
          case BoundaryKind::Periodic:
            rule[s] = Rule::Copy;
            break;
        }
      }
      fill_direction(grid, bc, d, c == d, rule[0], rule[1], wall, true, u.c[c]);
    }
}

}  // namespace gisim::solver
