#include "libsolver/render/headless_display.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace gisim::solver::render {
namespace {

constexpr const char* kInstallHint = "install it with pipelines/install-deps.sh (Debian package xvfb)";

}  // namespace

HeadlessDisplay::HeadlessDisplay() {
  if (const char* d = std::getenv("DISPLAY"); d != nullptr && *d != '\0') {
    display_ = d;
    return;
  }
  // The binary is found on PATH before forking: between fork and exec only async-signal-safe
  // calls are allowed in a process that may have threads.
  std::string xvfb;
  for (const char* dirs = std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin"; *dirs != '\0';) {
    const char* end = std::strchr(dirs, ':');
    const std::string dir(dirs, end ? std::size_t(end - dirs) : std::strlen(dirs));
    const std::string candidate = (dir.empty() ? "." : dir) + "/Xvfb";
    if (access(candidate.c_str(), X_OK) == 0) {
      xvfb = candidate;
      break;
    }
    if (!end) break;
    dirs = end + 1;
  }
  if (xvfb.empty())
    throw std::runtime_error(std::string("render: no display ($DISPLAY is not set) and no Xvfb on PATH; ") +
                             kInstallHint);
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("render: cannot create a pipe for Xvfb");
  fcntl(fds[0], F_SETFD, FD_CLOEXEC);
  const std::string fd_text = std::to_string(fds[1]);
  const char* argv[] = {"Xvfb",         "-displayfd", fd_text.c_str(), "-screen",  "0",
                        "4096x4096x24", "-nolisten",  "tcp",           "-noreset", nullptr};
  const int quiet = open("/dev/null", O_WRONLY | O_CLOEXEC);
  pid_ = fork();
  if (pid_ == 0) {
    // Xvfb goes when this process goes, even when it is killed and no destructor runs.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    // Its own chatter (font paths, extensions) is not the user's business.
    if (quiet >= 0) {
      dup2(quiet, 1);
      dup2(quiet, 2);
    }
    execv(xvfb.c_str(), const_cast<char* const*>(argv));
    _exit(127);
  }
  if (quiet >= 0) close(quiet);
  close(fds[1]);
  if (pid_ < 0) {
    close(fds[0]);
    throw std::runtime_error(std::string("render: cannot start Xvfb (fork failed); ") + kInstallHint);
  }
  // Xvfb writes the display number and a newline once it accepts connections.
  std::string number;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (number.empty() || number.back() != '\n') {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd p{fds[0], POLLIN, 0};
    if (left.count() <= 0 || poll(&p, 1, int(left.count())) <= 0) break;
    char c = 0;
    if (read(fds[0], &c, 1) != 1) break;
    number += c;
  }
  close(fds[0]);
  if (number.empty() || number.back() != '\n') {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
    throw std::runtime_error(std::string("render: Xvfb started but gave no display within 20 s; ") + kInstallHint);
  }
  number.pop_back();
  display_ = ":" + number;
  setenv("DISPLAY", display_.c_str(), 1);
}

HeadlessDisplay::~HeadlessDisplay() {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  waitpid(pid_, nullptr, 0);
  unsetenv("DISPLAY");
}

}  // namespace gisim::solver::render
