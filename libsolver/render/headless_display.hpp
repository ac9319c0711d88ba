#pragma once
// VTK as Debian 12 builds it renders through X11 only (no EGL, no OSMesa), so pictures made
// without a screen need a virtual X server. A HeadlessDisplay uses $DISPLAY when it is set and
// otherwise starts Xvfb (Debian package xvfb) on a free display number for as long as it lives.
#include <string>
#include <sys/types.h>

namespace gisim::solver::render {

class HeadlessDisplay {
 public:
  /// Uses $DISPLAY if set; else starts `Xvfb -displayfd` (a 4096 x 4096 x 24 screen, no TCP,
  /// ended by the kernel if this process dies first) and sets DISPLAY for this process. Throws std::runtime_error with
  /// the fix (install xvfb) when Xvfb cannot be started or does not answer within 20 s.
  HeadlessDisplay();
  ~HeadlessDisplay();  ///< stops the Xvfb it started and restores DISPLAY
  HeadlessDisplay(const HeadlessDisplay&) = delete;
  HeadlessDisplay& operator=(const HeadlessDisplay&) = delete;

  const std::string& display() const { return display_; }  ///< ":N"
  bool started_xvfb() const { return pid_ > 0; }

 private:
  std::string display_;
  pid_t pid_ = -1;
};

}  // namespace gisim::solver::render
