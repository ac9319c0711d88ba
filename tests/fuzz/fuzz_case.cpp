// Fuzz target: the solver's case file (gisim::core::parse_json, then gisim::solver::parse_case).
// The input is the case file's text. The case's source is a path in a folder that does not
// exist, so relative file names inside the case (structure mesh, materials, activation) name
// nothing and only absolute ones reach the disk.
//   build: cmake -DGISIM_BUILD_FUZZERS=ON -DCMAKE_CXX_COMPILER=clang++-14 (see tests/fuzz/CMakeLists.txt)
//   run:   fuzz_case -runs=20000 -max_len=4096 tests/fuzz/corpus/case
#include <cstddef>
#include <cstdint>
#include <string>

#include "libgeom/core/json_reader.hpp"
#include "libsolver/case/case.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source = "/nonexistent-gisim-fuzz/case.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  return gisim::fuzz::expect_clean_rejection(
      [&] { gisim::solver::parse_case(gisim::core::parse_json(text, source), source); });
}
