// Fuzz target: fiber-assign's two JSON inputs, the LM guide-curve file
// (gisim::fiber::read_guide_curves_file) and the fiber parameter file
// (gisim::fiber::read_fiber_params). Each input is fed to both readers: their formats share
// the JsonReader, and one corpus seeds both.
//   run: fuzz_fiber_json -runs=20000 -max_len=8192 tests/fuzz/corpus/fiber_json
#include <cstddef>
#include <cstdint>

#include "libfiber/io/fiber_params.hpp"
#include "libfiber/io/guide_curves_file.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = gisim::fuzz::scratch_path("fiber_input.json");
  gisim::fuzz::write_input(path, data, size);
  gisim::fuzz::expect_clean_rejection([&] { gisim::fiber::read_guide_curves_file(path); });
  return gisim::fuzz::expect_clean_rejection([&] { gisim::fiber::read_fiber_params(path); });
}
