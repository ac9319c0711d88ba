#include "libsolver/levelset/levelset.hpp"

#include <algorithm>
#include <cmath>

namespace gisim::solver {

double smoothed_heaviside(double phi, double eps) {
  if (phi <= -eps) return 0.0;
  if (phi >= eps) return 1.0;
  return 0.5 * (1.0 + phi / eps + std::sin(M_PI * phi / eps) / M_PI);
}

namespace {

// Fifth-order WENO derivative from the five one-sided differences v1..v5.
inline double weno5(double v1, double v2, double v3, double v4, double v5) {
  const double s1 =
      13.0 / 12.0 * (v1 - 2 * v2 + v3) * (v1 - 2 * v2 + v3) + 0.25 * (v1 - 4 * v2 + 3 * v3) * (v1 - 4 * v2 + 3 * v3);
  const double s2 = 13.0 / 12.0 * (v2 - 2 * v3 + v4) * (v2 - 2 * v3 + v4) + 0.25 * (v2 - v4) * (v2 - v4);
  const double s3 =
      13.0 / 12.0 * (v3 - 2 * v4 + v5) * (v3 - 2 * v4 + v5) + 0.25 * (3 * v3 - 4 * v4 + v5) * (3 * v3 - 4 * v4 + v5);
  const double e = 1e-6 * std::max({v1 * v1, v2 * v2, v3 * v3, v4 * v4, v5 * v5}) + 1e-99;
  const double a1 = 0.1 / ((s1 + e) * (s1 + e)), a2 = 0.6 / ((s2 + e) * (s2 + e)), a3 = 0.3 / ((s3 + e) * (s3 + e));
  const double p1 = v1 / 3 - 7 * v2 / 6 + 11 * v3 / 6, p2 = -v2 / 6 + 5 * v3 / 6 + v4 / 3,
               p3 = v3 / 3 + 5 * v4 / 6 - v5 / 6;
  return (a1 * p1 + a2 * p2 + a3 * p3) / (a1 + a2 + a3);
}

// Upwind WENO5 derivative of q along stride s at pointer p for advection speed a.
inline double upwind_derivative(const double* p, std::ptrdiff_t s, double a, double inv_h) {
  auto d = [&](int m) { return (p[m * s] - p[(m - 1) * s]) * inv_h; };  // backward difference at offset m
  if (a > 0) return weno5(d(-2), d(-1), d(0), d(1), d(2));
  return weno5(d(3), d(2), d(1), d(0), d(-1));
}

}  // namespace

void level_set_advection_rhs(const Grid& grid, const FaceField& u, const Field& phi, double band, Field& rhs) {
  const double inv_h = 1.0 / grid.h;
  const std::ptrdiff_t s[3] = {grid.stride(0), grid.stride(1), grid.stride(2)};
#pragma omp parallel for schedule(static) if (grid.threaded())
  for (int k = 0; k < grid.n[2]; ++k)
    for (int j = 0; j < grid.n[1]; ++j)
      for (int i = 0; i < grid.n[0]; ++i) {
        const std::ptrdiff_t c = grid.index(i, j, k);
        double r = 0;
        if (std::abs(phi[c]) > band) {
          rhs[c] = 0;
          continue;
        }
        for (int d = 0; d < 3; ++d) {
          const double a = 0.5 * (u.c[d][c] + u.c[d][c + s[d]]);
          if (a != 0) r -= a * upwind_derivative(&phi[c], s[d], a, inv_h);
        }
        rhs[c] = r;
      }
}

namespace {

// Godunov update of the eikonal |grad d| = 1 from the three smallest neighbour
// distances a, b, c (any order) and spacing h.
inline double eikonal_update(double a, double b, double c, double h) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  double x = a + h;
  if (x <= b) return x;
  x = 0.5 * (a + b + std::sqrt(std::max(0.0, 2 * h * h - (a - b) * (a - b))));
  if (x <= c) return x;
  const double s = a + b + c;
  return (s + std::sqrt(std::max(0.0, s * s - 3 * (a * a + b * b + c * c - h * h)))) / 3;
}

}  // namespace

long reinitialise(const Grid& grid, const Boundaries& bc, Field& phi, Field& work, double cap, double keep_band_cells) {
  const int nx = grid.n[0], ny = grid.n[1], nz = grid.n[2];
  const double h = grid.h, big = 1e30, keep_band = keep_band_cells * h;
  const std::ptrdiff_t s[3] = {grid.stride(0), grid.stride(1), grid.stride(2)};
  fill_cell_ghosts(grid, bc, phi);
  // work holds |d| and is negative where the distance is pinned (interface cells).
  long pinned = 0;
#pragma omp parallel for schedule(static) reduction(+ : pinned) if (grid.threaded())
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::ptrdiff_t c = grid.index(i, j, k);
        const bool positive = phi[c] >= 0;
        const int idx[3] = {i, j, k};
        bool crossing = false;
        double g2 = 0;
        for (int d = 0; d < 3; ++d) {
          const bool has_lo = bc.periodic(d) || idx[d] > 0, has_hi = bc.periodic(d) || idx[d] < grid.n[d] - 1;
          const double lo = phi[c - s[d]], hi = phi[c + s[d]];
          if ((has_lo && (lo >= 0) != positive) || (has_hi && (hi >= 0) != positive)) crossing = true;
          const double slope = 0.5 * (hi - lo) / h;
          g2 += slope * slope;
        }
        // The first-order sweep is only O(h) accurate next to the interface, and
        // WENO advection of those values moves the contour (a rotated sphere lost
        // 9% of its volume with every near-interface value recomputed vs 0.1%
        // with none). So cells within keep_band of the contour whose slope is
        // within 10% of 1 keep their value; interface cells with a worse slope are
        // rescaled by 1/|grad phi|; everything else is recomputed by sweeping.
        const double grad = std::sqrt(g2);
        const bool good_slope = grad > 0.9 && grad < 1.11;
        if (!crossing && std::abs(phi[c]) >= cap) {
          work[c] = cap;  // far field: starts clipped, lowered if the interface came closer
        } else if ((crossing || std::abs(phi[c]) < keep_band) && (good_slope || crossing)) {
          const double scale = good_slope || grad < 1e-12 ? 1.0 : 1.0 / grad;
          work[c] = -std::abs(phi[c]) * scale - 1e-300;  // pinned marker: stored negative
          ++pinned;
        } else {
          work[c] = big;
        }
      }
  auto relax = [&](int i, int j, int k) {
    const std::ptrdiff_t c = grid.index(i, j, k);
    double& w = work[c];
    if (w < 0) return;
    const int idx[3] = {i, j, k};
    double m[3];
    for (int d = 0; d < 3; ++d) {
      const int n = grid.n[d];
      const std::ptrdiff_t lo = idx[d] > 0 ? c - s[d] : (bc.periodic(d) ? c + (n - 1) * s[d] : -1);
      const std::ptrdiff_t hi = idx[d] < n - 1 ? c + s[d] : (bc.periodic(d) ? c - (n - 1) * s[d] : -1);
      m[d] = std::min(lo < 0 ? big : std::abs(work[lo]), hi < 0 ? big : std::abs(work[hi]));
    }
    const double nearest = std::min({m[0], m[1], m[2]});
    if (nearest + h * 0.5773502691896258 >= w) return;  // no update can go below min + h/sqrt(3)
    w = std::min(w, eikonal_update(m[0], m[1], m[2], h));
  };
  // Two rounds of the eight sweep orderings settle distances around simple shapes.
  for (int round = 0; round < 2; ++round)
    for (int order = 0; order < 8; ++order) {
      const bool fi = order & 1, fj = order & 2, fk = order & 4;
      for (int kk = 0; kk < nz; ++kk) {
        const int k = fk ? nz - 1 - kk : kk;
        for (int jj = 0; jj < ny; ++jj) {
          const int j = fj ? ny - 1 - jj : jj;
          for (int ii = 0; ii < nx; ++ii) relax(fi ? nx - 1 - ii : ii, j, k);
        }
      }
    }
#pragma omp parallel for schedule(static) if (grid.threaded())
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::ptrdiff_t c = grid.index(i, j, k);
        const double d = std::min(std::abs(work[c]), cap);
        phi[c] = phi[c] >= 0 ? d : -d;
      }
  fill_cell_ghosts(grid, bc, phi);
  return pinned;
}

std::array<PhaseMeasure, 2> phase_measures(const Grid& grid, const Field& phi, double eps) {
  double v[2] = {0, 0}, m[2][3] = {{0, 0, 0}, {0, 0, 0}};
  const double dv = grid.cell_volume();
#pragma omp parallel for schedule(static) reduction(+ : v[:2], m[:2][:3]) if (grid.threaded())
  for (int k = 0; k < grid.n[2]; ++k)
    for (int j = 0; j < grid.n[1]; ++j)
      for (int i = 0; i < grid.n[0]; ++i) {
        const double outside = smoothed_heaviside(phi[grid.index(i, j, k)], eps);
        const auto x = grid.position(i, j, k, -1);
        const double w[2] = {(1 - outside) * dv, outside * dv};
        for (int p = 0; p < 2; ++p) {
          v[p] += w[p];
          for (int d = 0; d < 3; ++d) m[p][d] += w[p] * x[d];
        }
      }
  std::array<PhaseMeasure, 2> out;
  for (int p = 0; p < 2; ++p) {
    out[p].volume = v[p];
    if (v[p] > 0) out[p].centroid = Eigen::Vector3d(m[p][0], m[p][1], m[p][2]) / v[p];
  }
  return out;
}

double correct_inside_volume(const Grid& grid, Field& phi, double eps, double target_volume) {
  const double dv = grid.cell_volume();
  double shift = 0;
  for (int iteration = 0; iteration < 8; ++iteration) {
    double volume = 0, slope = 0;
#pragma omp parallel for schedule(static) reduction(+ : volume, slope) if (grid.threaded())
    for (int k = 0; k < grid.n[2]; ++k)
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i) {
          const double x = phi[grid.index(i, j, k)] + shift;
          volume += (1 - smoothed_heaviside(x, eps)) * dv;
          if (std::abs(x) < eps) slope += 0.5 / eps * (1 + std::cos(M_PI * x / eps)) * dv;
        }
    const double excess = volume - target_volume;
    if (std::abs(excess) <= 1e-13 * target_volume || slope <= 0) break;
    shift += excess / slope;
  }
  if (shift != 0) {
    const std::ptrdiff_t n = std::ptrdiff_t(grid.size());
#pragma omp parallel for schedule(static) if (grid.threaded())
    for (std::ptrdiff_t i = 0; i < n; ++i) phi[i] += shift;
  }
  return shift;
}

}  // namespace gisim::solver
