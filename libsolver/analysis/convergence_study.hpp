#pragma once
// Grid convergence and box-margin sensitivity of Example 1's observations: the same case at
// several grid spacings (and, at one spacing, several box margins), each run judged by the
// peristalsis report, tabulated side by side with the observed order of convergence and a
// Richardson estimate where three grids allow.
//
// For three spacings h1 > h2 > h3 with values f1, f2, f3 of one observation, f(h) = f0 + C h^p
// gives (f1 - f2) / (f2 - f3) = (h1^p - h2^p) / (h2^p - h3^p), solved for p by bisection on
// [0.1, 6] (the refinement ratios differ, so there is no closed form); then
// f0 = f3 - (f2 - f3) / ((h2 / h3)^p - 1), and the finest grid's estimated relative error is
// |f3 - f0| / |f0|. Where the differences change sign (oscillating or not yet asymptotic) or
// the ratio lies outside what p in [0.1, 6] gives, no order is claimed.
#include <optional>
#include <string>
#include <vector>

#include "libsolver/analysis/peristalsis_report.hpp"

namespace gisim::solver {

/// One observation of one run, as the study compares it.
struct StudyValue {
  std::string key;    ///< snake_case with the unit, e.g. "ring_speed_m_s"
  std::string label;  ///< for people, with the unit
  double value = 0;
};

/// The observations of one judged run.
struct StudyRun {
  std::string label;  ///< e.g. "demo" or "6 cells"
  std::string dir;
  double h_m = 0;
  long cells = 0, steps = 0;   ///< fluid cells; steps of the whole run
  double wall_per_step_s = 0;  ///< stepping wall time per step, as the report measured it [s]
  std::string overall;         ///< the report's verdict
  bool pylorus_resolved = false;
  std::vector<StudyValue> values;  ///< the same keys, in the same order, for every run
};

/// The observations the study follows, from a report: minimum relative area of each timed
/// Gaussian plane, ring speed, peak retrograde speed at the ring and through a section, outflow,
/// max volume-balance error, max |J - 1| P99, energy closure residual and the ratio of numerical
/// (advection) to viscous dissipation.
StudyRun study_run(const std::string& label, const PeristalsisReport& report, long cells);

/// Richardson estimate of one observation over three grids (coarse to fine).
struct RichardsonEstimate {
  std::string key;
  bool converging = false;  ///< monotone differences and an order in [0.1, 6]
  double order = 0;         ///< p
  double extrapolated = 0;  ///< f0
  double finest_error = 0;  ///< |f3 - f0| / |f0|
};

/// Order and extrapolation for every key of three runs ordered coarse to fine (h strictly
/// decreasing). Throws std::invalid_argument when the runs are not three, h does not decrease or
/// the keys differ.
std::vector<RichardsonEstimate> richardson(const std::vector<StudyRun>& grids);

/// Writes out_dir/convergence.md (the grid table, the estimates, the margin table with each
/// value's change relative to the first margin run), out_dir/convergence.json (the same numbers)
/// and out_dir/convergence.dat (one row per grid run: h then every value, for gnuplot), each
/// through core::write_atomically. grids: coarse to fine; margins: may be empty.
void write_convergence_study(const std::vector<StudyRun>& grids, const std::vector<StudyRun>& margins,
                             const std::string& out_dir);

}  // namespace gisim::solver
