#include "libsolver/render/headless_display.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <stdexcept>

extern char** environ;

namespace gisim::solver::render {
namespace {

constexpr const char* kInstallHint = "install it with pipelines/install-deps.sh (Debian package xvfb)";

}  // namespace

HeadlessDisplay::HeadlessDisplay() {
  if (const char* d = std::getenv("DISPLAY"); d != nullptr && *d != '\0') {
    display_ = d;
    return;
  }
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("render: cannot create a pipe for Xvfb");
  fcntl(fds[0], F_SETFD, FD_CLOEXEC);
  const std::string fd_text = std::to_string(fds[1]);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // Xvfb's own chatter (font paths, extensions) is not the user's business.
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const char* argv[] = {"Xvfb",         "-displayfd", fd_text.c_str(), "-screen",  "0",
                        "4096x4096x24", "-nolisten",  "tcp",           "-noreset", nullptr};
  const int rc = posix_spawnp(&pid_, "Xvfb", &actions, nullptr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    pid_ = -1;
    throw std::runtime_error(std::string("render: no display ($DISPLAY is not set) and Xvfb cannot be started; ") +
                             kInstallHint);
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
