#pragma once
// Small helpers shared by the solver tests.
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>

#include "libsolver/fluid/flow_solver.hpp"

namespace gisim::solver::test {

/// A small case file (8 x 8 x 16 cells, a heavy drop in a closed box) running `max_steps`
/// steps, for the case-file, restart and run-safety tests.
inline nlohmann::json small_drop_case(long max_steps) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "grid": {"cells": [8, 8, 16], "lower": [0, 0, 0], "upper": [0.01, 0.01, 0.02]},
    "fluids": {"inside": {"density": 1500, "viscosity": 3e-3}, "outside": {"density": 1000, "viscosity": 1e-3}},
    "initial": {"shape": {"type": "sphere", "center": [0.005, 0.005, 0.013], "radius": 0.003}},
    "time": {"end": 1.0, "dt_max": 0.002},
    "output": {"interval": 0.01}
  })");
  j["time"]["max_steps"] = max_steps;
  return j;
}

/// Parameters of an all-periodic box [0, L]^3 with n cells per direction (nz may differ)
/// and a single fluid (both phases identical) unless changed by the caller.
inline FlowParameters periodic_box(int nx, int ny, int nz, double h) {
  FlowParameters p;
  p.grid.n = {nx, ny, nz};
  p.grid.h = h;
  for (auto& d : p.boundaries.side)
    for (auto& s : d) s.kind = BoundaryKind::Periodic;
  p.gravity.setZero();
  p.fluids[0] = p.fluids[1] = FluidProperties{1.0, 0.0};
  p.reinit_interval = 0;
  p.poisson_tolerance = 1e-11;
  return p;
}

/// Sets every stored face value of component c to fn(c, x) (x: face centre [m]).
inline void set_faces(const Grid& g, FaceField& u, const std::function<double(int, const std::array<double, 3>&)>& fn) {
  for (int c = 0; c < 3; ++c)
    for (int k = -kGhost; k <= g.n[2] + kGhost; ++k)
      for (int j = -kGhost; j <= g.n[1] + kGhost; ++j)
        for (int i = -kGhost; i <= g.n[0] + kGhost; ++i) u.c[c][g.index(i, j, k)] = fn(c, g.position(i, j, k, c));
}

/// Sets the level set at every stored cell (ghosts included) to the signed distance to the
/// sphere of the given centre and radius [m], negative inside, then fills the boundary
/// conditions.
inline void set_sphere(FlowSolver& s, const std::array<double, 3>& centre, double radius) {
  const Grid& g = s.grid();
  for (int k = -kGhost; k <= g.n[2] + kGhost; ++k)
    for (int j = -kGhost; j <= g.n[1] + kGhost; ++j)
      for (int i = -kGhost; i <= g.n[0] + kGhost; ++i) {
        const auto x = g.position(i, j, k, -1);
        s.state().level_set[g.index(i, j, k)] =
            std::hypot(x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]) - radius;
      }
  s.apply_boundary_conditions();
}

/// Max over the unknown faces of |u_c - fn(c, x)|.
inline double max_face_error(const FlowSolver& s, const std::function<double(int, const std::array<double, 3>&)>& fn) {
  const Grid& g = s.grid();
  double e = 0;
  for (int c = 0; c < 3; ++c) {
    const FaceBox& b = s.unknown_faces()[c];
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i)
          e = std::max(e, std::abs(s.state().velocity.c[c][g.index(i, j, k)] - fn(c, g.position(i, j, k, c))));
  }
  return e;
}

/// Runs to t_end with the solver's own adaptive dt.
inline void run_until(FlowSolver& s, double t_end) {
  while (s.state().time < t_end * (1 - 1e-12)) s.step(s.compute_dt(t_end).first);
}

}  // namespace gisim::solver::test
