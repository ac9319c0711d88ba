#pragma once
// The fiber mesh file: the .vtu that fiber-assign writes and the gisim solver reads. This file
// owns its schema (the cell-field names and values below), its writer and its only reader.
//   "layer"             int,  M    region of each cell (written by geom::write_vtu, with the
//                                  field-data names "layer_names")
//   "fiber_kind"        int,  M    FiberKind: 0 none, 1 circular, 2 longitudinal
//   "activation_plane"  int,  M    0 none, else the activation plane 1..kMaxActivationPlane
//   "fiber"             real, M x 3  unit fiber direction; zero rows where fiber_kind is 0
//   "plane_distance"    real, M    signed distance to the activation plane [m], 0 if none
//   "arc_length"        real, M    centerline arc length of the centroid's projection [m]

#include <Eigen/Core>
#include <string>

#include "libfiber/assign/fiber_assign.hpp"
#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::fiber {

namespace fiber_mesh_fields {
inline constexpr const char* kFiberKind = "fiber_kind";
inline constexpr const char* kActivationPlane = "activation_plane";
inline constexpr const char* kFiber = "fiber";
inline constexpr const char* kPlaneDistance = "plane_distance";
inline constexpr const char* kArcLength = "arc_length";
}  // namespace fiber_mesh_fields

/// Largest activation plane id a fiber mesh may carry (the paper's stomach has 14 planes).
constexpr int kMaxActivationPlane = 64;

struct FiberMesh {
  geom::TetMesh mesh;                ///< nodes N x 3 [m], tets M x 4, tet_region, region_names
  geom::Points3 fiber;               ///< M x 3
  Eigen::VectorXi fiber_kind;        ///< M, FiberKind values
  Eigen::VectorXi activation_plane;  ///< M, 0..kMaxActivationPlane
  Eigen::VectorXd plane_distance;    ///< M [m]
  Eigen::VectorXd arc_length;        ///< M [m]
};

/// The file's content for a mesh and its fiber field.
FiberMesh make_fiber_mesh(const geom::TetMesh& mesh, const FiberField& field);

/// Checks everything read_fiber_mesh checks (below); throws core::InputError naming `source`.
void check_fiber_mesh(const FiberMesh& f, const std::string& source);

/// Checks `f` and writes it (binary-appended VTK XML, atomically).
void write_fiber_mesh(const std::string& path, const FiberMesh& f);

/// Reads and checks a fiber mesh file: a valid tet mesh (geom::read_vtu), every field present
/// with M values of the right width, fiber_kind in {0, 1, 2}, activation_plane in
/// 0..kMaxActivationPlane, finite values, fibers of unit length (within 1e-6) where
/// fiber_kind > 0 and zero elsewhere. Throws core::InputError
/// "PATH: field 'NAME[cell]' = VALUE: what is allowed" on the first problem.
FiberMesh read_fiber_mesh(const std::string& path);

}  // namespace gisim::fiber
