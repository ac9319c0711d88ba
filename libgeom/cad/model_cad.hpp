#pragma once
// Builds the solid model (OpenCASCADE through Gmsh) of the stomach wall, the esophagus, or
// both joined at the cardia, as conforming volumes that share their interface faces.

#include <string>
#include <vector>

#include "libgeom/stomach/geometry_params.hpp"
#include "libgeom/stomach/model_kind.hpp"
#include "libgeom/stomach/stomach_layout.hpp"

namespace gisim::geom {

/// The name of the Gmsh model build_cad adds ("gisim_stomach", ...).
std::string gmsh_model_name(ModelKind kind);

struct NamedEntities {
  std::string name;
  std::vector<int> tags;
};

/// What build_cad leaves in the current Gmsh model.
struct CadModel {
  std::vector<NamedEntities> regions;   // solid layers, in anatomical order (volume tags)
  std::vector<NamedEntities> surfaces;  // named boundary and interface faces (surface tags)
  std::vector<double> region_volumes;   // CAD volume of each region [m^3]
  double cavity_volume = 0;             // CAD volume of the fluid space inside the stomach (and lumen) [m^3]
};

/// Builds the model in the current Gmsh model (a GmshSession must be alive). Volumes that are
/// fluid (the cavity, the esophageal lumen) are removed but their end faces are kept and named
/// "cavity_end" so the fluid space's boundary can be closed. Throws std::runtime_error when
/// OpenCASCADE fails (the message names the step).
CadModel build_cad(const GeometryParams& params, const StomachLayout& layout, ModelKind kind);

}  // namespace gisim::geom
