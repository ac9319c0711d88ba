#include "libgeom/core/progress.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace gisim::core {

double peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) * 1024.0;
}

Progress::Progress(std::string tool, int phases, bool quiet)
    : tool_(std::move(tool)),
      phases_(phases),
      quiet_(quiet),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(clock::now()),
      phase_start_(start_),
      last_update_(start_ - std::chrono::hours(1)) {}

double Progress::elapsed() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

std::string Progress::clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0 || seconds > 1e8) return "--:--:--";
  const long s = long(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

void Progress::begin(const std::string& phase) {
  if (!phase_.empty()) end();
  phase_ = phase;
  phase_start_ = clock::now();
  ++phase_index_;
  if (quiet_) return;
  if (phases_ > 0)
    std::fprintf(stderr, "%s [%d/%d] %s ...\n", tool_.c_str(), phase_index_, phases_, phase.c_str());
  else
    std::fprintf(stderr, "%s [%s] ...\n", tool_.c_str(), phase.c_str());
}

void Progress::end() {
  if (phase_.empty()) return;
  const double s = std::chrono::duration<double>(clock::now() - phase_start_).count();
  timings_.emplace_back(phase_, s);
  if (!quiet_) {
    if (open_line_) std::fputc('\n', stderr), open_line_ = false;
    if (phases_ > 0)
      std::fprintf(stderr, "%s [%d/%d] %s done in %.2f s\n", tool_.c_str(), phase_index_, phases_, phase_.c_str(), s);
    else
      std::fprintf(stderr, "%s [%s] done in %.2f s\n", tool_.c_str(), phase_.c_str(), s);
  }
  phase_.clear();
}

void Progress::message(const std::string& text) {
  if (quiet_) return;
  if (open_line_) std::fputc('\n', stderr), open_line_ = false;
  std::fprintf(stderr, "%s: [%.1f s] %s\n", tool_.c_str(), elapsed(), text.c_str());
}

void Progress::update(double done, double total, const std::string& detail, bool final) {
  if (quiet_) return;
  const clock::time_point now = clock::now();
  const double since = std::chrono::duration<double>(now - last_update_).count();
  if (!final && since < (terminal_ ? 1.0 : line_interval_)) return;
  last_update_ = now;
  const double fraction = total > 0 ? done / total : 0;
  const double phase_seconds = std::chrono::duration<double>(now - phase_start_).count();
  const double eta = fraction > 0 ? phase_seconds * (1 - fraction) / fraction : NAN;
  const std::string line = tool_ + " [" + phase_ + "] " + detail;
  if (terminal_) {
    std::fprintf(stderr, "\r%s  %5.1f%%  ETA %s   ", line.c_str(), 100 * fraction, clock_text(eta).c_str());
    open_line_ = true;
    if (final) std::fputc('\n', stderr), open_line_ = false;
  } else {
    std::fprintf(stderr, "%s  %5.1f%%  ETA %s\n", line.c_str(), 100 * fraction, clock_text(eta).c_str());
  }
}

}  // namespace gisim::core
