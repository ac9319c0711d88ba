#pragma once
// Regularized 1-D delta kernels phi(r), r the distance in grid cells; the 3-D kernel is
// delta_h(x) = phi(x/h) phi(y/h) phi(z/h) / h^3 (IBAMR's LEInteractor names).
//  IB_4      Peskin's 4-point kernel (IBAMR's default):
//            |r| < 1: (3 - 2|r| + sqrt(1 + 4|r| - 4 r^2)) / 8
//            |r| < 2: (5 - 2|r| - sqrt(-7 + 12|r| - 4 r^2)) / 8
//            sum_i phi(r - i) = 1, sum_i (r - i) phi(r - i) = 0, even and odd sums 1/2 each,
//            sum_i phi(r - i)^2 = 3/8 for every shift r.
//  IB_3      Roma-Peskin-Berger 3-point kernel:
//            |r| <= 1/2: (1 + sqrt(1 - 3 r^2)) / 3
//            |r| < 3/2:  (5 - 3|r| - sqrt(1 - 3 (1 - |r|)^2)) / 6
//            zeroth and first moments as IB_4, sum of squares 1/2.
//  BSPLINE_3 quadratic B-spline (support 3 cells):
//            |r| < 1/2: 3/4 - r^2;  |r| < 3/2: (3/2 - |r|)^2 / 2
//            reproduces polynomials up to degree 2: second moment sum (r - i)^2 phi = 1/4.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace gisim::solver {

enum class DeltaKernel { IB_4, IB_3, BSPLINE_3 };

/// Case-file spelling "IB_4", "IB_3", "BSPLINE_3".
std::string to_string(DeltaKernel kernel);
/// Inverse of to_string; throws std::invalid_argument naming the accepted spellings.
DeltaKernel parse_delta_kernel(const std::string& name);

/// Number of grid points in the stencil (4, 3, 3).
constexpr int kernel_width(DeltaKernel k) { return k == DeltaKernel::IB_4 ? 4 : 3; }
constexpr int kMaxKernelWidth = 4;

/// phi(r), r in grid cells; zero outside the support.
double kernel_value(DeltaKernel kernel, double r);

/// The stencil of a point at index coordinate s (grid node i sits at s = i): first index i0 and
/// weights w[m] = phi(s - (i0 + m)) for m < kernel_width(kernel).
inline int kernel_stencil(DeltaKernel kernel, double s, std::array<double, kMaxKernelWidth>& w) {
  if (kernel == DeltaKernel::IB_4) {
    // The four IB_4 weights share one square root: with r = s - floor(s) and
    // q = sqrt(1 + 4r - 4r^2), phi at distances 1 + r, r, 1 - r, 2 - r is
    // (3 - 2r - q)/8, (3 - 2r + q)/8, (1 + 2r + q)/8, (1 + 2r - q)/8 (profiling: the per-weight
    // evaluation was a quarter of a coupled step).
    const double base = std::floor(s), r = s - base;
    const double q = std::sqrt(std::max(0.0, 1 + 4 * r - 4 * r * r));
    w[0] = (3 - 2 * r - q) / 8;
    w[1] = (3 - 2 * r + q) / 8;
    w[2] = (1 + 2 * r + q) / 8;
    w[3] = (1 + 2 * r - q) / 8;
    return static_cast<int>(base) - 1;
  }
  const int width = kernel_width(kernel);
  const int i0 = width % 2 == 0 ? static_cast<int>(std::floor(s)) - width / 2 + 1
                                : static_cast<int>(std::floor(s + 0.5)) - (width - 1) / 2;
  for (int m = 0; m < width; ++m) w[static_cast<std::size_t>(m)] = kernel_value(kernel, s - (i0 + m));
  return i0;
}

}  // namespace gisim::solver
