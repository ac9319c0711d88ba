#pragma once
// What every gisim fuzz target shares: the contract that decides a finding, and a scratch file
// for the readers that take a path.
//
// The contract: a reader of untrusted input may reject it only with the exceptions the tools
// turn into their one-line error, std::runtime_error (core::InputError is one) and
// std::invalid_argument. Anything else escaping a reader (std::logic_error such as
// std::out_of_range or std::length_error, nlohmann::json's own exceptions, std::bad_alloc from
// an absurd size) is a bug and is left to reach libFuzzer, which reports it as a crash, as it
// does every ASan/UBSan report.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace gisim::fuzz {

/// A path `name` in this process's own scratch folder (under $TMPDIR), which is created on the
/// first call; parallel fuzzing jobs each get their own.
inline std::string scratch_path(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gisim-fuzz-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

/// Writes the fuzz input to `path` byte for byte.
inline void write_input(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw std::logic_error("fuzz harness: cannot write " + path);
}

/// Runs `read`; a clean rejection returns normally, everything else propagates to libFuzzer.
template <class F>
int expect_clean_rejection(F&& read) {
  try {
    read();
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

}  // namespace gisim::fuzz
