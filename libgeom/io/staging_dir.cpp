#include "libgeom/io/staging_dir.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <csignal>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace gisim::geom {

namespace fs = std::filesystem;

namespace {

constexpr const char* kPrefix = ".staging-";

// The staging folders of the live StagingDirs. Process-wide because signals are: the watcher
// thread must find every folder whichever object made it.
struct LiveFolders {
  std::mutex mutex;
  std::set<fs::path> folders;
};

LiveFolders& live_folders() {
  static LiveFolders live;
  return live;
}

// A writer may still be creating a file in the folder while it is removed; retry until empty.
void remove_folder(const fs::path& folder) {
  std::error_code ec;
  for (int attempt = 0; attempt < 10 && fs::exists(folder, ec); ++attempt) fs::remove_all(folder, ec);
}

// Staging folders of other processes that no longer exist. A PID reused by an unrelated process
// keeps its folder until a later run.
void remove_dead_staging_folders(const fs::path& out_dir) {
  std::vector<fs::path> dead;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(out_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kPrefix, 0) != 0) continue;
    const std::string digits = name.substr(std::char_traits<char>::length(kPrefix));
    if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) dead.push_back(entry.path());
  }
  for (const auto& folder : dead) remove_folder(folder);
}

}  // namespace

void prepare_output_folder(const fs::path& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir))
    throw std::runtime_error(out_dir.string() + ": cannot create output folder" + (ec ? ": " + ec.message() : ""));
  if (::access(out_dir.c_str(), W_OK | X_OK) != 0)
    throw std::runtime_error(out_dir.string() + ": output folder is not writable: " + std::strerror(errno));
}

StagingDir::StagingDir(const fs::path& out_dir) : out_dir_(out_dir) {
  std::error_code ec;
  prepare_output_folder(out_dir_);
  remove_dead_staging_folders(out_dir_);
  staging_ = out_dir_ / (kPrefix + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  std::lock_guard<std::mutex> lock(live_folders().mutex);
  if (!fs::create_directory(staging_, ec))
    throw std::runtime_error(staging_.string() + ": cannot create staging folder: " + ec.message());
  live_folders().folders.insert(staging_);
}

StagingDir::~StagingDir() {
  std::lock_guard<std::mutex> lock(live_folders().mutex);
  remove_folder(staging_);
  live_folders().folders.erase(staging_);
}

std::string StagingDir::path(const std::string& name) {
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
  return (staging_ / name).string();
}

void StagingDir::commit() {
  // A signal during the moves waits for them: the folder ends up complete, never half moved.
  std::lock_guard<std::mutex> lock(live_folders().mutex);
  for (const auto& name : names_) {
    const auto from = staging_ / name;
    if (!fs::exists(from)) throw std::runtime_error(from.string() + ": staged output was never written");
  }
  for (const auto& name : names_) {
    std::error_code ec;
    fs::rename(staging_ / name, out_dir_ / name, ec);
    if (ec)
      throw std::runtime_error((out_dir_ / name).string() +
                               ": cannot move the staged file into place: " + ec.message());
  }
}

void remove_staging_folders_on_signal() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  if (pthread_sigmask(SIG_BLOCK, &signals, nullptr) != 0) throw std::runtime_error("cannot block SIGINT/SIGTERM");
  std::thread([signals] {
    int signal = 0;
    if (sigwait(&signals, &signal) != 0) return;
    // Held until the process ends, so no new staging folder appears after the removal.
    live_folders().mutex.lock();
    for (const auto& folder : live_folders().folders) remove_folder(folder);
    std::signal(signal, SIG_DFL);
    pthread_sigmask(SIG_UNBLOCK, &signals, nullptr);
    std::raise(signal);
  }).detach();
}

}  // namespace gisim::geom
