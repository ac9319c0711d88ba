#pragma once
// Checks a finished (or still running) gastric-peristalsis run against the observations of
// Example 1 of Acharya et al. ("gastric peristalsis in a closed stomach", Table 2 schedule):
//   1. the contraction travels plane by plane toward the pylorus in step with the schedule,
//   2. the contracting ring drives a retrograde jet (axial velocity back toward the fundus),
//   3. the pylorus is not fully closed: fluid leaves, and the cavity volume change balances
//      the cumulative outflow,
//   4. nothing unphysical happens (no inverted elements, det F > 0, bounded energy).
// Three steps: read_peristalsis_run (the run folder's diagnostics.csv, sections.csv and,
// if present, run_summary.json), compute_peristalsis_report, write_peristalsis_summary
// (summary.md for people, summary.json for scripts). SI units throughout.
#include <optional>
#include <string>
#include <vector>

#include "libsolver/activation/activation_schedule.hpp"

namespace gisim::solver {

/// One section plane's columns of sections.csv, one entry per row.
struct SectionSeries {
  int plane = 0;                       ///< plane index 1..14
  std::vector<double> area_m2;         ///< lumen cross-section area [m^2]
  std::vector<double> axial_mean_m_s;  ///< mean velocity along the fundus->pylorus normal [m/s]
  std::vector<double> axial_min_m_s;   ///< smallest (most retrograde) axial velocity [m/s]
  std::vector<double> axial_max_m_s;   ///< largest axial velocity [m/s]
};

/// run_summary.json, written by the solver when a run ends.
struct RunSummaryRecord {
  long steps = 0;
  double final_time_s = 0, wall_s = 0, setup_s = 0;
  int threads = 0;
  double peak_rss_bytes = 0;
  long cells = 0, structure_nodes = 0, structure_elements = 0;
  double structure_forces_s = 0, coupling_s = 0, fluid_s = 0, output_s = 0;  ///< "seconds" {...}
};

/// The columns of a run folder the report uses; every vector has one entry per row (step).
struct PeristalsisRun {
  std::string dir;
  std::vector<double> step, t_s, wall_s;
  std::vector<double> kinetic_energy_J;  ///< fluid kinetic energy [J]
  std::vector<double> cavity_volume_m3;  ///< volume inside the deformed inner wall [m^3]
  std::vector<double> outflow_m3;        ///< cumulative volume out through the cap [m^3]
  std::vector<double> structure_kinetic_energy_J, elastic_energy_J;
  std::vector<double> min_J;                ///< smallest det F over the elements
  std::vector<double> inverted_elements;    ///< count of elements with det F <= 0
  std::vector<SectionSeries> sections;      ///< by increasing plane index
  std::optional<RunSummaryRecord> summary;  ///< absent while the run is unfinished
};

/// Reads a run folder.
///
/// Inputs:
///   dir  folder holding diagnostics.csv and sections.csv (and optionally run_summary.json)
/// Outputs:
///   returns the columns above, read by header name (other columns are ignored); the section
///   planes are the i of the area_<i>_m2 headers, each of which needs its axial_mean_<i>_m_s,
///   axial_min_<i>_m_s and axial_max_<i>_m_s. When one file has more rows than the other (a
///   running solver appends to both in turn) only the rows both have are kept.
/// Throws std::runtime_error, one line naming the file, on a missing file or column, a row
///   with the wrong number of fields, a non-numeric or non-finite value (with its line, column
///   and text), sections.csv and diagnostics.csv disagreeing on a row's step, or a
///   run_summary.json field that is missing or not a non-negative number.
PeristalsisRun read_peristalsis_run(const std::string& dir);

/// Thresholds of the pass flags.
struct ReportTolerances {
  // Largest |t_min_area - t_avg| for a plane to count as "in step with the schedule" [s].
  // Table 2 centres neighbouring planes 0.25 s apart. The wall lags its rest length (the
  // elastic wall has to push the viscous fluid aside), so the area minimum comes somewhat after
  // t_avg; 0.2 s allows that delay while staying below the 0.25 s spacing, so a plane whose
  // minimum came when its neighbour was activated still fails.
  double lag_s = 0.2;
  // Smallest lumen-area reduction 1 - min A/A0 for a plane's minimum to be timed [-]. A plane
  // whose lumen barely narrows has a flat area curve whose minimum falls anywhere in the
  // noise (in the closed, fluid-filled stomach the first, weakest ring, plane 4 at r_max 0.2,
  // narrows only ~2% at the demo grid); such planes are reported but not timed.
  double min_contraction = 0.05;
  // The "cavity volume change plus outflow balance within 2%" criterion [-].
  double volume_balance = 0.02;
};

/// Observation 1, one Gaussian-activated plane.
struct PlaneWave {
  int plane = 0;
  double t_avg_s = 0;            ///< (t_a + t_b)/2 of the schedule [s]
  double t_min_area_s = 0;       ///< time of the row with the smallest A(t)/A(0) [s]
  double lag_s = 0;              ///< t_min_area_s - t_avg_s [s]
  double min_relative_area = 0;  ///< that smallest A(t)/A(0) [-]
  bool timed = false;            ///< narrowed by at least min_contraction: judged
};

/// Consecutive rows in which the same plane has the smallest relative area.
struct RingInterval {
  int plane = 0;
  double t_start_s = 0, t_end_s = 0;  ///< times of its first and last row [s]
};

struct TravelObservation {
  std::vector<PlaneWave> planes;   ///< Gaussian planes present in sections.csv, by index
  std::vector<RingInterval> ring;  ///< the contracting ring (among Gaussian planes) over time
  bool times_increasing = false;   ///< t_min_area strictly increasing with the plane index (timed planes)
  double max_abs_lag_s = 0;        ///< over the timed planes
  double lag_tolerance_s = 0;
  double min_contraction = 0;
  int timed_planes = 0;
  bool pass = false;  ///< at least two timed planes, increasing, every |lag| < tolerance
};

struct JetObservation {
  double peak_retrograde_speed_m_s = 0;  ///< max over rows of -axial_mean at the ring [m/s]
  double peak_retrograde_time_s = 0;
  int peak_retrograde_plane = 0;
  double peak_retrograde_min_speed_m_s = 0;  ///< max over rows and Gaussian planes of -axial_min
  double peak_retrograde_min_time_s = 0;
  int peak_retrograde_min_plane = 0;
  double wave_start_s = 0, wave_end_s = 0;  ///< first Gaussian t_a, last Gaussian t_b [s]
  long wave_rows = 0;                       ///< rows with wave_start_s <= t <= wave_end_s
  double retrograde_row_fraction = 0;       ///< of those, the share with ring axial_mean < 0
  bool pass = false;                        ///< peak_retrograde_speed_m_s > 0
};

struct OutflowObservation {
  double initial_volume_m3 = 0, final_volume_m3 = 0, volume_change_m3 = 0;
  double outflow_m3 = 0;              ///< cumulative outflow of the last row [m^3]
  double outflow_fraction = 0;        ///< outflow_m3 / initial_volume_m3
  double balance_error_m3 = 0;        ///< |volume_change + outflow|
  double balance_error_relative = 0;  ///< ... / max(|volume_change|, |outflow|) (0 if both 0)
  double balance_error_relative_to_initial_volume = 0;
  double balance_tolerance = 0;
  bool pass = false;  ///< outflow > 0 and balance_error_relative <= tolerance
};

struct PhysicalObservation {
  bool all_finite = false;  ///< every value of the run's columns
  long rows_with_inverted_elements = 0;
  double max_inverted_elements = 0;
  double min_det_F = 0, min_det_F_time_s = 0;
  double max_total_energy_J = 0, max_total_energy_time_s = 0;  ///< elastic + structure KE + fluid KE
  double final_total_energy_J = 0;
  bool pass = false;  ///< finite, no inverted element, min det F > 0, energy finite
};

struct CostReport {
  bool from_run_summary = false;            ///< else from diagnostics.csv's wall_s
  long steps = 0;                           ///< time steps taken
  double wall_s = 0;                        ///< wall time of the run (so far) [s]
  double wall_per_step_s = 0;               ///< stepping wall time per step (setup excluded) [s]
  std::optional<RunSummaryRecord> summary;  ///< the rest of run_summary.json, when present
};

struct PeristalsisReport {
  std::string dir;
  long rows = 0;
  double final_time_s = 0;
  TravelObservation travel;
  JetObservation jet;
  OutflowObservation outflow;
  PhysicalObservation physical;
  CostReport cost;
  bool pass() const { return travel.pass && jet.pass && outflow.pass && physical.pass; }
};

/// Computes the four observations and the cost.
///
/// Inputs:
///   run       the run's columns (read_peristalsis_run, or built by hand), at least one row
///   schedule  the activation schedule the run used; its Gaussian planes are "the wave"
///   tol       pass thresholds
/// Outputs:
///   returns the report; relative areas are A(t)/A(row 0) per plane.
/// Throws std::invalid_argument if the columns differ in length or are empty, and
///   std::runtime_error if sections.csv has none of the schedule's Gaussian planes or a
///   Gaussian plane's area in row 0 is not positive (its relative area would be undefined).
PeristalsisReport compute_peristalsis_report(const PeristalsisRun& run, const ActivationSchedule& schedule,
                                             const ReportTolerances& tol = {});

/// Writes out_dir/summary.md (tables per observation, pass/fail, cost) and out_dir/summary.json
/// (the same numbers; keys snake_case with the unit in the name), each written to
/// "<path>.tmp" and renamed so a reader never sees half a file.
///
/// Inputs:
///   report   from compute_peristalsis_report
///   out_dir  existing folder
/// Throws std::runtime_error naming the file when it cannot be written or renamed.
void write_peristalsis_summary(const PeristalsisReport& report, const std::string& out_dir);

}  // namespace gisim::solver
