// Fuzz target: Gmsh .msh files (gisim::geom::read_msh, which ends in validate_tet_mesh).
// Gmsh itself is not instrumented, so coverage counts gisim's code only; a crash or a
// sanitizer report inside Gmsh's parser still surfaces. The input is written to a scratch
// file named *.msh (Gmsh picks the format by extension).
//   run: fuzz_msh -runs=20000 -max_len=16384 tests/fuzz/corpus/msh
#include <cstddef>
#include <cstdint>

#include "libgeom/mesh/msh_io.hpp"
#include "libgeom/mesh/tet_mesh.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = gisim::fuzz::scratch_path("mesh.msh");
  gisim::fuzz::write_input(path, data, size);
  return gisim::fuzz::expect_clean_rejection([&] {
    const gisim::geom::TetMesh mesh = gisim::geom::read_msh(path);
    gisim::geom::validate_tet_mesh(mesh, path);
  });
}
