#include "libgeom/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace gisim::core {

namespace fs = std::filesystem;

std::string temporary_path(const std::string& path) { return path + ".tmp-" + std::to_string(::getpid()); }

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int error, const std::string& temporary) {
  std::error_code ignored;
  fs::remove(temporary, ignored);
  throw std::runtime_error(path + ": " + what + (error ? std::string(": ") + std::strerror(error) : std::string()));
}

void fsync_path(const std::string& path, const std::string& final_path, const std::string& temporary) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    fail(final_path, "cannot sync " + path + " to disk", error, temporary);
  }
  ::close(fd);
}

void commit(const std::string& path, const std::string& temporary, Durability durability) {
  if (durability == Durability::Fsync) fsync_path(temporary, path, temporary);
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    fail(path, "cannot rename " + temporary + " into place", errno, temporary);
  if (durability == Durability::Fsync) {
    const fs::path folder = fs::path(path).parent_path();
    fsync_path(folder.empty() ? "." : folder.string(), path, "");
  }
}

}  // namespace

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write, Durability durability) {
  const std::string temporary = temporary_path(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) fail(path, "cannot create " + temporary, errno, temporary);
    try {
      write(out);
    } catch (...) {
      out.close();
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw;
    }
    out.flush();
    if (!out) fail(path, "write failed (disk full?)", errno, temporary);
    out.close();
    if (out.fail()) fail(path, "write failed on close (disk full?)", errno, temporary);
  }
  commit(path, temporary, durability);
}

void write_file_atomically(const std::string& path, const std::function<void(const std::string&)>& write,
                           Durability durability) {
  const std::string temporary = temporary_path(path);
  try {
    write(temporary);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
  std::error_code ec;
  const auto size = fs::file_size(temporary, ec);
  if (ec || size == 0) fail(path, "the writer left no data (disk full?)", ec.value(), temporary);
  commit(path, temporary, durability);
}

}  // namespace gisim::core
