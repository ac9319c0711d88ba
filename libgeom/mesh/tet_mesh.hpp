#pragma once
// A linear tetrahedral mesh with named regions (layers) and named boundary/interface surfaces,
// as plain Eigen arrays: the form every gisim library speaks.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace gisim::geom {

using Points3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Tets = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct TetMesh {
  Points3 nodes;                           // N x 3 coordinates [m]
  Tets tets;                               // M x 4 node indices, 0-based, positively oriented
  Eigen::VectorXi tet_region;              // M, index into region_names
  std::vector<std::string> region_names;   // layer names, e.g. "CM", "LM", "esophagus_CM"
  Triangles tris;                          // K x 3 node indices of named surface triangles
  Eigen::VectorXi tri_surface;             // K, index into surface_names
  std::vector<std::string> surface_names;  // e.g. "cavity", "CM_LM_interface", "outer"

  /// Index of a region by name, or -1 when the mesh has no such region.
  int region_index(const std::string& name) const;
  /// Index of a surface by name, or -1 when the mesh has no such surface.
  int surface_index(const std::string& name) const;
};

/// Signed volume of tetrahedron (a, b, c, d) [m^3]; positive when (b-a, c-a, d-a) is right-handed.
double tet_signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         const Eigen::Vector3d& d);

/// Where the plane through `origin` with unit `normal` cuts triangle (a, b, c) [m]: the two
/// points on its edges whose ends lie on opposite sides (a vertex on the plane counts as the
/// positive side). Returns false, leaving `segment` untouched, when no edge crosses.
/// The segment runs from the crossing on the earlier edge (ab, bc, ca) to the later one.
bool triangle_plane_cut(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
                        std::array<Eigen::Vector3d, 2>& segment);

/// Checks an untrusted mesh: finite coordinates, indices in range, region/surface ids in range,
/// no degenerate tets. Throws std::runtime_error naming `source` and the first offending item.
void validate_tet_mesh(const TetMesh& mesh, const std::string& source);

/// Orients every tet positively (swapping its last two nodes where its volume is negative), so
/// a mesh written with the opposite orientation or with some tets' vertex order swapped is
/// accepted, then refuses a tangled mesh: one where two tets sharing a face have their
/// opposite nodes on the same side of it (they overlap), or a face is shared by more than two.
/// Needs a mesh that passes validate_tet_mesh. Throws std::runtime_error
/// "SOURCE: N tangled elements (first: element E ...)".
void orient_tets(TetMesh& mesh, const std::string& source);

/// The faces used by one tet only (the mesh's boundary), each as a triangle of its tet's nodes.
Triangles boundary_faces(const TetMesh& mesh);

/// Total volume of the tets of one region [m^3] (all regions when region < 0).
double region_volume(const TetMesh& mesh, int region);

}  // namespace gisim::geom
