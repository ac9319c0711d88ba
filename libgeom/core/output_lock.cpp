#include "libgeom/core/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "libgeom/core/json_reader.hpp"

namespace gisim::core {

namespace {

std::string read_holder(int fd) {
  char buffer[256] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  std::string text = n > 0 ? std::string(buffer, std::size_t(n)) : std::string("unknown");
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// Replaces the lock file's note (the holder, or nothing); false if the note could not be written.
bool write_note(int fd, const std::string& note) {
  return ::ftruncate(fd, 0) == 0 && ::pwrite(fd, note.data(), note.size(), 0) == ssize_t(note.size());
}

}  // namespace

OutputFolderLock::OutputFolderLock(const std::string& folder, const std::string& tool) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError(folder + ": cannot create the output folder: " + ec.message());
  path_ = (std::filesystem::path(folder) / ".gisim.lock").string();
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(folder + ": cannot create the lock file " + path_ + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string holder = read_holder(fd_);
    ::close(fd_);
    fd_ = -1;
    throw InputError(folder + ": another run (" + holder +
                     ") is writing into this folder: wait for it or choose another output folder");
  }
  // The lock holds without the note too; only another run's message would lack the PID.
  [[maybe_unused]] const bool noted = write_note(fd_, tool + ", PID " + std::to_string(::getpid()) + "\n");
}

OutputFolderLock::~OutputFolderLock() {
  if (fd_ < 0) return;
  // Empty the note before unlocking so a reader never names a finished run; the file stays
  // (removing it would race with a process that has it open and is about to lock it).
  [[maybe_unused]] const bool cleared = write_note(fd_, "");
  ::flock(fd_, LOCK_UN);
  ::close(fd_);
}

}  // namespace gisim::core
