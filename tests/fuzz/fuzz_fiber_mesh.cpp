// Fuzz target: the fiber .vtu that the solver reads (gisim::fiber::read_fiber_mesh, through
// gisim::geom::read_vtu and VTK's XML reader). VTK is not instrumented, so coverage counts
// gisim's code only. The input is written to a scratch file first.
//   run: fuzz_fiber_mesh -runs=20000 -max_len=16384 tests/fuzz/corpus/fiber_mesh
#include <cstddef>
#include <cstdint>

#include "libfiber/io/fiber_mesh_file.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = gisim::fuzz::scratch_path("fibers.vtu");
  gisim::fuzz::write_input(path, data, size);
  return gisim::fuzz::expect_clean_rejection([&] { gisim::fiber::read_fiber_mesh(path); });
}
