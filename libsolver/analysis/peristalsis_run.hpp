#pragma once
// The columns of a gastric-peristalsis run folder that the report judges: diagnostics.csv,
// sections.csv and, once the run has finished, run_summary.json. Read by header name, so
// columns the report does not use (and new ones) are no error. SI units throughout.
#include <optional>
#include <string>
#include <vector>

namespace gisim::solver {

/// One section plane's columns of sections.csv, one entry per row.
struct SectionSeries {
  int plane = 0;                         ///< plane index 1..14
  std::vector<double> area_m2;           ///< lumen cross-section area [m^2]
  std::vector<double> axial_mean_m_s;    ///< mean velocity along the fundus->pylorus normal [m/s]
  std::vector<double> axial_min_m_s;     ///< smallest (most retrograde) axial velocity [m/s]
  std::vector<double> axial_max_m_s;     ///< largest axial velocity [m/s]
  std::vector<double> distal_volume_m3;  ///< cavity volume beyond the plane [m^3]; empty in older runs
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
  std::vector<double> kinetic_energy_J;  ///< fluid kinetic energy of the whole box (wall included) [J]
  std::vector<double> viscous_power_W;   ///< power of the discrete viscous term, <= 0 [W]
  /// The convective term's power (< 0: the scheme's numerical dissipation) [W] and the kinetic
  /// energy each step's projection removed [J]; empty in runs from before they were written.
  std::vector<double> advection_power_W, projection_energy_loss_J;
  std::vector<double> cavity_volume_m3;            ///< volume inside the deformed inner wall [m^3]
  std::vector<double> outflow_rate_m3_s;           ///< flux out through the open duodenal end [m^3/s]
  std::vector<double> outflow_m3;                  ///< cumulative volume out through that end [m^3]
  std::vector<double> structure_kinetic_energy_J;  ///< the wall's share of kinetic_energy_J [J]
  std::vector<double> elastic_energy_J;
  std::vector<double> activation_power_W;                                 ///< sum_e V_e dpsi/dlambda dlambda/dt [W]
  std::vector<double> min_J;                                              ///< smallest det F over the elements
  std::vector<double> J_deviation_p01, J_deviation_p50, J_deviation_p99;  ///< percentiles of |det F - 1|
  std::vector<double> inverted_elements;                                  ///< count of elements with det F <= 0
  std::vector<SectionSeries> sections;                                    ///< by increasing plane index
  std::optional<RunSummaryRecord> summary;                                ///< absent while the run is unfinished
};

/// Reads a run folder.
///
/// Inputs:
///   dir  folder holding diagnostics.csv and sections.csv (and optionally run_summary.json)
/// Outputs:
///   returns the columns above, read by header name (other columns are ignored); the section
///   planes are the i of the area_<i>_m2 headers, each of which needs its axial_mean_<i>_m_s,
///   axial_min_<i>_m_s and axial_max_<i>_m_s (distal_volume_<i>_m3, advection_power_W and
///   projection_energy_loss_J are read when present). When one file has more rows
///   than the other (a running solver appends to both in turn) only the rows both have are kept,
///   and a last line without its newline and with too few fields (being written) is left out.
/// Throws std::runtime_error, one line naming the file, on a missing file or column, a row
///   with the wrong number of fields, a non-numeric or non-finite value (with its line, column
///   and text), sections.csv and diagnostics.csv disagreeing on a row's step, or a
///   run_summary.json field that is missing or not a non-negative number.
PeristalsisRun read_peristalsis_run(const std::string& dir);

}  // namespace gisim::solver
