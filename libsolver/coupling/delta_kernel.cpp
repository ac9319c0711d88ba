#include "libsolver/coupling/delta_kernel.hpp"

#include <stdexcept>

namespace gisim::solver {

std::string to_string(DeltaKernel kernel) {
  switch (kernel) {
    case DeltaKernel::IB_4:
      return "IB_4";
    case DeltaKernel::IB_3:
      return "IB_3";
    case DeltaKernel::BSPLINE_3:
      return "BSPLINE_3";
  }
  return "?";
}

DeltaKernel parse_delta_kernel(const std::string& name) {
  for (DeltaKernel k : {DeltaKernel::IB_4, DeltaKernel::IB_3, DeltaKernel::BSPLINE_3})
    if (to_string(k) == name) return k;
  throw std::invalid_argument("unknown delta kernel \"" + name + "\" (allowed IB_4, IB_3, BSPLINE_3)");
}

double kernel_value(DeltaKernel kernel, double r) {
  const double a = std::abs(r);
  switch (kernel) {
    case DeltaKernel::IB_4:
      if (a < 1) return (3 - 2 * a + std::sqrt(1 + 4 * a - 4 * a * a)) / 8;
      if (a < 2) return (5 - 2 * a - std::sqrt(std::max(0.0, -7 + 12 * a - 4 * a * a))) / 8;
      return 0;
    case DeltaKernel::IB_3:
      if (a <= 0.5) return (1 + std::sqrt(1 - 3 * a * a)) / 3;
      if (a < 1.5) return (5 - 3 * a - std::sqrt(std::max(0.0, 1 - 3 * (1 - a) * (1 - a)))) / 6;
      return 0;
    case DeltaKernel::BSPLINE_3:
      if (a < 0.5) return 0.75 - a * a;
      if (a < 1.5) return 0.5 * (1.5 - a) * (1.5 - a);
      return 0;
  }
  return 0;
}

}  // namespace gisim::solver
