#pragma once
// Running a case to completion: initial state, time loop, progress, ParaView output,
// CSV diagnostics, checkpoints, restart, and clean stops on a signal or a blow-up.
#include <csignal>
#include <string>

#include "libsolver/case/case.hpp"
#include "libsolver/coupling/ibfe_coupling.hpp"

namespace gisim::solver {

struct RunOptions {
  std::string output_directory;        ///< created if missing
  std::string restart_file;            ///< empty: start from the initial condition
  bool quiet = false;                  ///< no progress on stderr
  bool write_fields = true;            ///< .vti/.vtp/.pvd output (the benchmark turns it off)
  const volatile std::sig_atomic_t* stop_request = nullptr;  ///< non-zero: checkpoint and stop
};

struct RunSummary {
  long steps = 0;                  ///< steps taken in this run
  long final_step = 0;
  double final_time = 0;           ///< [s]
  double wall_seconds = 0;
  double setup_seconds = 0;        ///< before the first step: initial state or restart, first output
  PhaseTimes times;                ///< advection, level set, pressure [s]
  IBFETimes structure_times;       ///< structure forces, coupling, fluid step [s] (structure runs)
  long structure_nodes = 0, structure_elements = 0;
  double peak_rss_bytes = 0;       ///< the process's peak resident memory
  double output_seconds = 0;       ///< fields, surfaces, CSV, checkpoints [s]
  long poisson_iterations = 0;     ///< summed over the steps of this run
  int stopped_by_signal = 0;       ///< the signal number, or 0
  std::string last_checkpoint;     ///< path of the newest checkpoint ("" if none)
};

/// Sets the initial state of `solver` from the case: level set sampled from the
/// shape (reinitialised when reinitialisation is on), uniform initial velocity,
/// pressure in balance with gravity.
void set_initial_state(const Case& c, FlowSolver& solver);

/// Runs the case to time.end (or time.max_steps). Throws CaseError when the structure's files
/// (mesh, layers, planes) are unusable, std::runtime_error on a
/// blow-up (or inverted structure elements) with the step, the quantity and the last
/// checkpoint in the message. Writes into the output directory: diagnostics.csv (row 0 is
/// the initial state), fields_*.vti + fields.pvd, surface_*.vtp + surface.pvd (two-phase
/// cases), structure_*.vtu + structure.pvd, run.pvd (all series as parts of one time index),
/// sections.csv, midplane_*.dat + midplane_frames.csv when asked, checkpoint.bin (+
/// checkpoint_structure.bin) and run_summary.json at the end.
RunSummary run_case(const Case& c, const RunOptions& options);

/// The structure checkpoint that belongs to a fluid checkpoint: "<stem>_structure<ext>" beside it.
std::string structure_checkpoint_path(const std::string& fluid_checkpoint);

}  // namespace gisim::solver
