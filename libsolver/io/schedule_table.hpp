#pragma once
// lambda(t) of every plane of an activation schedule as a CSV table, so that plots of the
// schedule show what the solver applies instead of a second copy of its formula.
#include <ostream>

#include "libsolver/activation/activation_schedule.hpp"

namespace gisim::solver {

/// Sample times from, from + step, ..., up to `to` (included when it lies on the grid within
/// 1e-9 step). rows() throws core::InputError "option '--step' = VALUE: ..." unless all three are
/// finite, step > 0, to >= from, and the table has at most 10^7 rows.
struct ScheduleSampling {
  double from = 0, to = 4, step = 0.005;  ///< [s]
  long rows() const;
};

/// Writes "t_s,lambda_<p>,..." (the schedule's planes in increasing id) and one row per
/// sample time, each lambda from ActivationSchedule::rest_length, 10 significant digits.
void write_schedule_csv(std::ostream& out, const ActivationSchedule& schedule, const ScheduleSampling& sampling);

}  // namespace gisim::solver
