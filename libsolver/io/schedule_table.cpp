#include "libsolver/io/schedule_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "libgeom/core/json_reader.hpp"

namespace gisim::solver {

namespace {

constexpr long kMaxRows = 10'000'000;

[[noreturn]] void refuse(const std::string& option, double value, const std::string& allowed) {
  char v[32];
  std::snprintf(v, sizeof v, "%.10g", value);
  throw core::InputError("option '" + option + "' = " + v + ": " + allowed);
}

}  // namespace

long ScheduleSampling::rows() const {
  if (!std::isfinite(from)) refuse("--from", from, "a finite time [s]");
  if (!std::isfinite(to) || to < from) refuse("--to", to, "a finite time >= --from [s]");
  if (!std::isfinite(step) || !(step > 0)) refuse("--step", step, "a finite time > 0 [s]");
  const double intervals = std::floor((to - from) / step + 1e-9);
  if (!(intervals < double(kMaxRows)))
    refuse("--step", step, "at least (--to - --from) / " + std::to_string(kMaxRows - 1) + " (at most 10^7 rows)");
  return long(intervals) + 1;
}

void write_schedule_csv(std::ostream& out, const ActivationSchedule& schedule, const ScheduleSampling& sampling) {
  const long rows = sampling.rows();
  std::vector<int> planes;
  for (const PlaneActivation& p : schedule.planes()) planes.push_back(p.plane);
  std::sort(planes.begin(), planes.end());
  out << "t_s";
  for (int p : planes) out << ",lambda_" << p;
  out << '\n';
  char buf[32];
  for (long i = 0; i < rows; ++i) {
    // From the index, not by accumulation: 800 additions of 0.005 miss 4.0 by round-off.
    const double t = sampling.from + double(i) * sampling.step;
    std::snprintf(buf, sizeof buf, "%.10g", t);
    out << buf;
    for (int p : planes) {
      std::snprintf(buf, sizeof buf, ",%.10g", schedule.rest_length(p, t));
      out << buf;
    }
    out << '\n';
  }
}

}  // namespace gisim::solver
