#pragma once
// Progress on stderr for the three tools: numbered phases with their durations, and within a
// long phase a step counter with an ETA. On a terminal the step line is rewritten in place;
// to a file or a pipe it comes as whole lines at most every `line_interval` seconds, so a log
// stays readable. `quiet` silences everything. Phase timings are kept for reports.

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace gisim::core {

/// The process's peak resident memory [bytes].
double peak_rss_bytes();

class Progress {
 public:
  /// `tool` prefixes every line ("stomach-geom"); `phases` is the planned number (0: unnumbered).
  Progress(std::string tool, int phases, bool quiet);

  /// Starts a phase (ends the previous one).
  void begin(const std::string& phase);
  /// Ends the current phase and records its duration.
  void end();
  /// A free-form message line ("reading mesh.msh").
  void message(const std::string& text);
  /// Within a phase: `done` of `total` units, with `detail` appended; rate-limited. The ETA is
  /// extrapolated from the phase's elapsed wall time; `final` forces the update out.
  void update(double done, double total, const std::string& detail, bool final = false);

  /// (phase, seconds) in order, and the total since construction [s].
  const std::vector<std::pair<std::string, double>>& timings() const { return timings_; }
  double elapsed() const;
  bool quiet() const { return quiet_; }

  /// "01:02:03", or "--:--:--" for a negative or non-finite time.
  static std::string clock_text(double seconds);

 private:
  using clock = std::chrono::steady_clock;
  std::string tool_, phase_;
  int phases_ = 0, phase_index_ = 0;
  bool quiet_ = false, terminal_ = false, open_line_ = false;
  double line_interval_ = 10.0;  ///< seconds between lines when stderr is not a terminal
  clock::time_point start_, phase_start_, last_update_;
  std::vector<std::pair<std::string, double>> timings_;
};

}  // namespace gisim::core
