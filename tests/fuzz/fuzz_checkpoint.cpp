// Fuzz target: the fluid checkpoint (gisim::solver::read_checkpoint) against a fixed 1x2x1
// grid, whose checkpoint is 50,792 bytes (11 fields of 8x9x8 stored values, ghosts included);
// the input is written to a scratch file first.
//   run: fuzz_checkpoint -runs=20000 -max_len=65536 tests/fuzz/corpus/checkpoint
#include <cstddef>
#include <cstdint>

#include "libsolver/fluid/flow_solver.hpp"
#include "libsolver/grid/grid.hpp"
#include "libsolver/io/checkpoint.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = gisim::fuzz::scratch_path("state.chk");
  gisim::fuzz::write_input(path, data, size);
  gisim::solver::Grid grid;
  grid.n = {1, 2, 1};
  grid.lower = {0.0, -0.5, 0.25};
  grid.h = 0.5;
  gisim::solver::FlowState state;
  return gisim::fuzz::expect_clean_rejection([&] { gisim::solver::read_checkpoint(path, grid, state); });
}
