// Fuzz target: stomach-geom's parameter file (gisim::geom::read_geometry_params). The reader
// takes a path, so the input is written to a scratch file first.
//   run: fuzz_geometry_params -runs=20000 -max_len=8192 tests/fuzz/corpus/geometry_params
#include <cstddef>
#include <cstdint>

#include "libgeom/stomach/geometry_params.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = gisim::fuzz::scratch_path("stomach.json");
  gisim::fuzz::write_input(path, data, size);
  return gisim::fuzz::expect_clean_rejection([&] { gisim::geom::read_geometry_params(path); });
}
