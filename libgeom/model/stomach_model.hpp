#pragma once
// The whole stomach-geom job as library calls: build_model turns resolved parameters into a
// checked, measured tetrahedral model, and write_model_outputs writes every file of it into an
// output folder all or nothing. The tool only parses, echoes and reports.

#include <string>
#include <utility>
#include <vector>

#include "libgeom/cad/gmsh_session.hpp"
#include "libgeom/cad/model_cad.hpp"
#include "libgeom/core/progress.hpp"
#include "libgeom/io/model_files.hpp"
#include "libgeom/mesh/quality.hpp"
#include "libgeom/mesh/tet_mesh.hpp"
#include "libgeom/stomach/measure_mesh.hpp"

namespace gisim::geom {

struct ModelOptions {
  ModelKind kind = ModelKind::stomach;
  int threads = 0;  ///< for meshing and measuring (0: Gmsh's and OpenMP's default)
};

/// One built model: what stomach-geom writes, as data.
struct StomachModel {
  StomachModel(const GeometryParams& params, ModelKind kind)
      : params(params), kind(kind), layout(params.stomach, params.source) {}

  GeometryParams params;
  ModelKind kind;
  StomachLayout layout;
  Table1Figures design;  ///< from the construction curves
  CadModel cad;
  TetMesh mesh;
  /// The checked boundaries: one per region ("CM", "LM", ...), then the fluid space's
  /// ("cavity", or "lumen" for the esophagus alone), in that order.
  std::vector<std::pair<std::string, TriSurface>> surfaces;
  std::vector<NamedCheck> checks;  ///< one per surface, same order
  bool measured = false;           ///< Table 1 is measured on stomach models only
  MeshMeasurements measurements;
  std::vector<RegionQuality> quality;
};

/// The planes that close the fluid space of a model: the duodenal end of the stomach, the top
/// of the esophagus and, for the esophagus alone, its bottom; normals point out of the fluid.
std::vector<CapPlane> fluid_cap_planes(const GeometryParams& params, const StomachLayout& layout, ModelKind kind);

/// Number of progress phases build_model and write_model_outputs run together.
constexpr int kModelPhases = 6;

/// Builds the solid model, meshes it, checks every region's boundary and the fluid space's
/// boundary (closed, no self-intersections, outward; throws std::runtime_error naming the
/// surface otherwise), measures Table 1 (stomach models) and the element quality. The current
/// Gmsh model of `session` holds the mesh afterwards, for write_model_outputs' .msh.
/// Phases 1-4 of kModelPhases on `progress`.
StomachModel build_model(const GmshSession& session, const GeometryParams& params, const ModelOptions& options,
                         core::Progress& progress);

struct OutputOptions {
  std::string name;                    ///< base name of the files (stomach.msh, ...)
  std::string surface_format = "stl";  ///< stl, stl-ascii, obj or ply
};

/// The file names write_model_outputs writes into the output folder, in order.
std::vector<std::string> model_output_names(const StomachModel& model, const OutputOptions& options);

/// Writes NAME.msh (Gmsh 4.1 ASCII, from the session's current model, which must be the one
/// build_model left), NAME.vtu (regions and per-tet quality gamma), NAME_SURFACE.EXT for every
/// checked surface, planes.json, NAME_midplane.csv and report.json (with progress' phase
/// timings and the total [s]) into a staging folder inside `out_dir`, then moves them into
/// `out_dir` together. Phases 5-6 of kModelPhases on `progress`.
void write_model_outputs(const GmshSession& session, const StomachModel& model, const std::string& out_dir,
                         const OutputOptions& options, core::Progress& progress);

}  // namespace gisim::geom
