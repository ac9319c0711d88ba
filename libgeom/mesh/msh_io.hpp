#pragma once
// Reading Gmsh .msh files (ASCII MSH 4.1, as gisim writes, or 2.2) into a TetMesh.

#include <string>

#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::geom {

/// Reads the linear tetrahedra of every named 3D physical group (the regions) and the
/// triangles of every named 2D physical group (the surfaces) of a .msh file.
/// Nodes are renumbered 0..N-1 in the file's node order; tets are reoriented to positive volume.
/// The result passes validate_tet_mesh. Throws std::runtime_error naming the file on failure
/// (missing file, a file precheck_msh refuses, no named 3D groups, non-tetrahedral volume
/// elements, bad indices).
/// Must not be called while another GmshSession is alive.
TetMesh read_msh(const std::string& path);

/// The same extraction from the mesh of the current Gmsh model (a GmshSession must be alive);
/// `source` names the model in error messages.
TetMesh tet_mesh_of_current_model(const std::string& source);

}  // namespace gisim::geom
