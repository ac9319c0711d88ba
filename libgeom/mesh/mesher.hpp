#pragma once
// Tetrahedral meshing of a CadModel with Gmsh: named physical groups, a target size with local
// refinement at the pylorus, quality optimisation, and Gmsh .msh 4.1 output.

#include <string>

#include "libgeom/cad/model_cad.hpp"
#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::geom {

/// Adds one physical volume group per region and one physical surface group per named surface of
/// `cad` to the current Gmsh model, numbered from 1 in that order: what the .msh calls them.
void add_physical_groups(const CadModel& cad);

/// Meshes the current Gmsh model built by build_cad: one physical volume group per region and
/// one physical surface group per named surface, linear tetrahedra of edge length about
/// params.mesh.size, refined to pylorus_size_factor * size within pylorus_refinement_radius of
/// the pylorus plane's centre (stomach models). threads = 0 lets Gmsh choose.
/// Returns the mesh as a TetMesh (validated, tets positively oriented).
TetMesh generate_mesh(const CadModel& cad, const GeometryParams& params, const StomachLayout& layout, ModelKind kind,
                      int threads);

/// Writes the current Gmsh model's mesh as .msh 4.1 (ASCII, physical groups only), atomically
/// (core::write_file_atomically).
void write_current_msh(const std::string& path);

}  // namespace gisim::geom
