#pragma once
// VTK XML unstructured-grid (.vtu) files of a TetMesh with per-cell fields: the exchange format
// between stomach-geom, fiber-assign and the gisim solver, and what ParaView opens.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::geom {

struct CellFields {
  /// Integer per-cell fields (name, M values).
  std::vector<std::pair<std::string, Eigen::VectorXi>> ints;
  /// Real per-cell fields (name, M x k values, k = 1 for scalars or 3 for vectors).
  std::vector<std::pair<std::string, Eigen::MatrixXd>> reals;

  const Eigen::VectorXi* find_int(const std::string& name) const;
  const Eigen::MatrixXd* find_real(const std::string& name) const;
};

/// Writes mesh (tets only, and of its nodes those the tets use, renumbered in order) and fields
/// to `path` (binary-appended VTK XML). The region of each
/// cell is written as the int field "layer" and the region names as the field-data string
/// array "layer_names". Writes to a temporary name and renames, so `path` is never half-written.
void write_vtu(const std::string& path, const TetMesh& mesh, const CellFields& fields);

/// Reads a .vtu written by write_vtu (or any .vtu of linear tets with an int "layer" field).
/// Every other cell array comes back in `fields` (int arrays as ints, the rest as reals).
/// Throws std::runtime_error naming the file on missing/invalid content; validates the mesh.
TetMesh read_vtu(const std::string& path, CellFields& fields);

}  // namespace gisim::geom
