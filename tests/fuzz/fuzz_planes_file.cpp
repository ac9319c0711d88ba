// Fuzz target: the planes file (gisim::geom::read_planes_file), which fiber-assign and the
// solver's section monitor read. The input is written to a scratch file first.
//   run: fuzz_planes_file -runs=20000 -max_len=16384 tests/fuzz/corpus/planes_file
#include <cstddef>
#include <cstdint>

#include "libgeom/io/planes_file.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = gisim::fuzz::scratch_path("planes.json");
  gisim::fuzz::write_input(path, data, size);
  return gisim::fuzz::expect_clean_rejection([&] { gisim::geom::read_planes_file(path); });
}
