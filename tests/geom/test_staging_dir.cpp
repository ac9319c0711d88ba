// The staging folder's clean-up: after a process that died without removing it, and on SIGTERM.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include "libgeom/io/staging_dir.hpp"

using gisim::geom::StagingDir;
namespace fs = std::filesystem;

namespace {

fs::path fresh_folder(const std::string& name) {
  const fs::path out = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  return out;
}

/// The PID of a child that has exited and been reaped: no process has it (until reused).
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

}  // namespace

TEST(StagingDir, RemovesTheStagingFolderOfADeadProcessButNotOfALiveOne) {
  const fs::path out = fresh_folder("gisim_staging_dead");
  const fs::path dead = out / (".staging-" + std::to_string(dead_pid()));
  const fs::path live = out / (".staging-" + std::to_string(::getppid()));
  const fs::path other = out / ".staging-notapid";
  for (const auto& folder : {dead, live, other}) {
    fs::create_directories(folder);
    std::ofstream(folder / "half.msh") << "partial";
  }
  {
    StagingDir staging(out);
    std::ofstream(staging.path("a.txt")) << "done";
    staging.commit();
  }
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live / "half.msh"));
  EXPECT_TRUE(fs::exists(other / "half.msh"));
  EXPECT_TRUE(fs::exists(out / "a.txt"));
  fs::remove_all(out);
}

TEST(StagingDir, SigtermRemovesTheStagingFolderAndEndsTheProcessByTheSignal) {
  const fs::path out = fresh_folder("gisim_staging_signal");
  const pid_t child = ::fork();
  if (child == 0) {
    gisim::geom::remove_staging_folders_on_signal();
    StagingDir staging(out);
    std::ofstream(staging.path("a.vtu")) << "partial";
    std::ofstream(fs::path(staging.path("a.vtu")).parent_path() / "ready").flush();
    for (;;) ::pause();
  }
  const fs::path staging = out / (".staging-" + std::to_string(child));
  for (int i = 0; i < 500 && !fs::exists(staging / "ready"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(staging / "a.vtu"));
  ::kill(child, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_TRUE(fs::is_empty(out));
  fs::remove_all(out);
}
