#pragma once
// The immersed structure as fiber-assign writes it: linear tets (reference coordinates [m]),
// per-cell layer, fiber direction and activation plane, read from the fiber .vtu and checked
// as untrusted input.
#include <Eigen/Core>
#include <string>

#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::solver {

/// Below this many elements (or points) the structure loops run on one thread: on a shared
/// machine a parallel region costs more than the work of a small mesh.
constexpr Eigen::Index kThreadedMinElements = 2048;

/// Largest activation plane id accepted (the paper's stomach has 14 planes).
constexpr int kMaxActivationPlane = 64;

struct StructureMesh {
  geom::TetMesh mesh;               ///< nodes N x 3 [m], tets M x 4, tet_region, region_names
  geom::Points3 fiber;              ///< M x 3 unit fiber direction; zero rows for matrix-only cells
  Eigen::VectorXi fiber_kind;       ///< M: 0 none, 1 circular, 2 longitudinal
  Eigen::VectorXi activation_plane; ///< M: 1..kMaxActivationPlane, 0 none
};

/// Reads `path` (.vtu of fiber-assign: int fields "layer", "fiber_kind", "activation_plane";
/// real field "fiber" M x 3) and validates it with validate_structure. Throws
/// std::runtime_error "PATH: field 'NAME' ..." on the first problem.
StructureMesh read_structure_vtu(const std::string& path);

/// Checks sizes, fiber_kind in {0, 1, 2}, activation_plane in 0..kMaxActivationPlane, finite
/// fibers of unit length (|a| within 1e-6 of 1) where fiber_kind > 0 and zero elsewhere.
/// Throws std::runtime_error "SOURCE: field 'NAME' cell I ..." naming the first bad cell.
void validate_structure(const StructureMesh& s, const std::string& source);

}  // namespace gisim::solver
