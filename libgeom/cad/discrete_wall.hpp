#pragma once
// The wall of an imported cavity surface as a Gmsh model of discrete entities: its shells'
// triangles are the boundary mesh as they are (no CAD, no surface remeshing), and each layer is
// the prisms between two shells, split into tetrahedra: one element through each layer's
// thickness, like the parametric model's at its usual sizes.

#include <string>
#include <vector>

#include "libgeom/cad/model_cad.hpp"
#include "libgeom/import/wall_shells.hpp"
#include "libgeom/mesh/tet_mesh.hpp"
#include "libgeom/stomach/geometry_params.hpp"

namespace gisim::geom {

/// Adds the Gmsh model gmsh_model_name(ModelKind::stomach) (a GmshSession must be alive) and
/// makes it current: regions "CM" (between cavity and interface) and "LM" (interface to outer),
/// surfaces "cavity", "CM_LM_interface", "outer", one per end of `shells` named by `end_names`
/// (the layers' end rings, e.g. "duodenal_end") and "cavity_end" (the discs that close the fluid
/// space at the ends, triangulated about every `disc_edge` metres). Shared loops are discrete
/// curves, so the layers meet node to node. region_volumes and cavity_volume are those the
/// triangles enclose [m^3]. The layers' tets are in the model too (three per prism, split so
/// that neighbouring prisms share their faces' diagonals).
CadModel build_discrete_wall(const WallShells& shells, const std::vector<std::string>& end_names, double disc_edge);

/// Names the current model's regions and surfaces (one physical group each, as generate_mesh
/// does) and returns its mesh (validated, tets positively oriented).
TetMesh mesh_discrete_wall(const CadModel& cad);

}  // namespace gisim::geom
