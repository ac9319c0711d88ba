#pragma once
// One writer per output folder. Two runs into one folder would clobber each other's files and
// could leave a folder that mixes both; the second one must stop before writing anything.
// The lock is an flock(2) on "<folder>/.gisim.lock", which also records the holder's PID and
// tool for the message. The kernel drops it when the process ends, however it ends, so a
// killed run leaves no stale lock.

#include <string>

namespace gisim::core {

class OutputFolderLock {
 public:
  /// Creates `folder` if needed and locks it for `tool` (e.g. "gisim run"). Throws
  /// InputError "FOLDER: another run (gisim run, PID 1234) is writing into this folder: wait
  /// for it or choose another output folder" when another process holds it.
  OutputFolderLock(const std::string& folder, const std::string& tool);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace gisim::core
