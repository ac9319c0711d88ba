// Fuzz target: the structure checkpoint (gisim::solver::read_structure_checkpoint) for a
// structure of 4 nodes (one tetrahedron), with its accumulators; the input is written to a
// scratch file first.
//   run: fuzz_structure_checkpoint -runs=20000 -max_len=4096 tests/fuzz/corpus/structure_checkpoint
#include <cstddef>
#include <cstdint>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"
#include "libsolver/structure/structure_checkpoint.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = gisim::fuzz::scratch_path("structure.chk");
  gisim::fuzz::write_input(path, data, size);
  gisim::geom::Points3 x, u;
  std::vector<double> accumulators;
  return gisim::fuzz::expect_clean_rejection(
      [&] { gisim::solver::read_structure_checkpoint(path, 4, x, u, &accumulators); });
}
