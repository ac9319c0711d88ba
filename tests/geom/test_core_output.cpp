// gisim_core's write path and output-folder lock: a failed write never appears under the
// final name (the old file survives whole), a full disk is detected, and a second process
// cannot write into a folder another run holds.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "libgeom/core/atomic_file.hpp"
#include "libgeom/core/json_reader.hpp"
#include "libgeom/core/output_lock.hpp"

namespace fs = std::filesystem;
using namespace gisim::core;

namespace {

fs::path fresh_folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gisim_core_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool only_file_is(const fs::path& dir, const std::string& name) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(dir)) count += 1, (void)e;
  return count == 1 && fs::exists(dir / name);
}

}  // namespace

TEST(CoreAtomicWrite, ReplacesTheFileWholeAndLeavesNoTemporary) {
  const fs::path dir = fresh_folder("replace");
  const std::string path = (dir / "a.txt").string();
  write_atomically(path, [](std::ostream& out) { out << "first\n"; });
  write_atomically(
      path, [](std::ostream& out) { out << "second\n"; }, Durability::Fsync);
  EXPECT_EQ(contents(path), "second\n");
  EXPECT_TRUE(only_file_is(dir, "a.txt"));
  fs::remove_all(dir);
}

TEST(CoreAtomicWrite, AFailingWriterKeepsTheOldFile) {
  const fs::path dir = fresh_folder("failing");
  const std::string path = (dir / "a.txt").string();
  write_atomically(path, [](std::ostream& out) { out << "good\n"; });
  // A writer that throws half-way, and one whose stream fails without throwing.
  EXPECT_THROW(write_atomically(path,
                                [](std::ostream& out) {
                                  out << "half";
                                  throw std::runtime_error("stop");
                                }),
               std::runtime_error);
  EXPECT_THROW(write_atomically(path,
                                [](std::ostream& out) {
                                  out << "half";
                                  out.setstate(std::ios::badbit);
                                }),
               std::runtime_error);
  EXPECT_THROW(write_file_atomically(path, [](const std::string&) {}), std::runtime_error);  // wrote nothing
  EXPECT_EQ(contents(path), "good\n");
  EXPECT_TRUE(only_file_is(dir, "a.txt"));
  fs::remove_all(dir);
}

TEST(CoreAtomicWrite, AFullDiskIsAnErrorNotATruncatedFile) {
  const fs::path dir = fresh_folder("full");
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): " << std::strerror(errno);
  const std::string path = (dir / "big.bin").string();
  const std::string block(4096, 'x');
  try {
    write_atomically(path, [&](std::ostream& out) {
      for (int i = 0; i < 64; ++i) out << block;  // 256 KiB into 64 KiB
    });
    ADD_FAILURE() << "a write of 256 KiB into a 64 KiB file system succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(dir));
  ::umount(dir.c_str());
  fs::remove_all(dir);
}

TEST(CoreOutputLock, ASecondProcessIsRefusedWithTheHoldersPid) {
  const fs::path dir = fresh_folder("lock");
  int ready[2], release[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(release), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    OutputFolderLock lock(dir.string(), "test holder");
    char c = 1;
    if (::write(ready[1], &c, 1) != 1) ::_exit(2);
    if (::read(release[0], &c, 1) != 1) ::_exit(3);
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  try {
    OutputFolderLock second(dir.string(), "test second");
    ADD_FAILURE() << "the second lock was granted while the first process held it";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("test holder, PID " + std::to_string(child)), std::string::npos) << message;
    EXPECT_EQ(message.rfind(dir.string() + ": another run", 0), 0u) << message;
  }
  ASSERT_EQ(::write(release[1], &c, 1), 1);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // The holder is gone: the folder is free again.
  EXPECT_NO_THROW(OutputFolderLock again(dir.string(), "test again"));
  fs::remove_all(dir);
}
