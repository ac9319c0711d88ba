#pragma once
// The immersed structure as fiber-assign writes it: linear tets (reference coordinates [m]),
// per-cell layer, fiber direction and activation plane (libfiber/io/fiber_mesh_file.hpp owns
// the file).
#include <Eigen/Core>
#include <string>

#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::solver {

/// Below this many elements (or points) the structure loops run on one thread: on a shared
/// machine a parallel region costs more than the work of a small mesh.
constexpr Eigen::Index kThreadedMinElements = 2048;

struct StructureMesh {
  geom::TetMesh mesh;                ///< nodes N x 3 [m], tets M x 4, tet_region, region_names
  geom::Points3 fiber;               ///< M x 3 unit fiber direction; zero rows for matrix-only cells
  Eigen::VectorXi fiber_kind;        ///< M: 0 none, 1 circular, 2 longitudinal
  Eigen::VectorXi activation_plane;  ///< M: 1..fiber::kMaxActivationPlane, 0 none
};

/// Reads the fiber mesh file of fiber-assign with its one reader, fiber::read_fiber_mesh,
/// which checks every field; throws core::InputError "PATH: field 'NAME[cell]' = ..." on the
/// first problem.
StructureMesh read_structure_vtu(const std::string& path);

}  // namespace gisim::solver
