#pragma once
// All-or-nothing output: files are written into a hidden staging folder inside the output
// folder and moved into place only when the whole job succeeded, so a failed run leaves
// nothing half-written behind. A staging folder ".staging-PID" whose process has died (killed
// hard, power lost) is removed by the next StagingDir in the same output folder.

#include <filesystem>
#include <string>
#include <vector>

namespace gisim::geom {

class StagingDir {
 public:
  /// Creates `out_dir` if needed and a fresh staging folder inside it; removes the staging
  /// folders of processes that no longer exist.
  explicit StagingDir(const std::filesystem::path& out_dir);
  /// Removes the staging folder and everything in it unless commit() succeeded.
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  /// Path at which to write the file that will become out_dir/name.
  std::string path(const std::string& name);
  /// Renames every staged file into out_dir (same file system, so each rename is atomic).
  void commit();

 private:
  std::filesystem::path out_dir_;
  std::filesystem::path staging_;
  std::vector<std::string> names_;
};

/// Creates `out_dir` if needed and checks that files can be created in it, so that a tool fails
/// before its long work rather than after it. Throws std::runtime_error naming the folder.
void prepare_output_folder(const std::filesystem::path& out_dir);

/// Makes SIGINT and SIGTERM remove the staging folder of every live StagingDir and then end the
/// process by that signal as usual. Call at the start of main, before any other thread starts:
/// the two signals are blocked in every thread created afterwards and taken by one watcher
/// thread, so the removal runs as ordinary code rather than inside a signal handler.
void remove_staging_folders_on_signal();

}  // namespace gisim::geom
