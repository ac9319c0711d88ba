#include "libsolver/structure/structure_mesh.hpp"

#include "libfiber/io/fiber_mesh_file.hpp"

namespace gisim::solver {

StructureMesh read_structure_vtu(const std::string& path) {
  fiber::FiberMesh f = fiber::read_fiber_mesh(path);
  return StructureMesh{std::move(f.mesh), std::move(f.fiber), std::move(f.fiber_kind), std::move(f.activation_plane)};
}

}  // namespace gisim::solver
