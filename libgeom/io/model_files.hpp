#pragma once
// The JSON report stomach-geom writes beside the mesh (Table 1 as measured, mesh statistics,
// checks) and its mid-plane section view. The planes file is libgeom/io/planes_file.hpp.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "libgeom/cad/model_cad.hpp"
#include "libgeom/checks/surface_checks.hpp"
#include "libgeom/mesh/quality.hpp"
#include "libgeom/stomach/measure_mesh.hpp"

namespace gisim::geom {

struct NamedCheck {
  std::string surface;
  SurfaceReport report;
};

/// The report: resolved parameters' key figures, Table 1 (paper, design, measured, relative
/// error), per-plane measurements, per-region mesh statistics and quality, surface checks,
/// timings [s]; for models with a stomach the "fill" block: the fill state (requested and design
/// volume [m^3], lateral, axial, centerline and wall factors) and the figures that bound its
/// quality (mesh cavity volume against the requested one, gamma min/mean per region, CM/LM
/// thickness measured against design on the thickness planes).
nlohmann::json report_json(const GeometryParams& params, ModelKind kind, const Table1Figures& design,
                           const MeshMeasurements* measured, const CadModel& cad, const TetMesh& mesh,
                           const std::vector<RegionQuality>& quality, const std::vector<NamedCheck>& checks,
                           const std::vector<std::pair<std::string, double>>& timings);

/// Table 1 of Acharya et al. in SI units.
Table1Figures paper_table1();

/// The mesh's named surfaces cut by the symmetry plane y = 0, as CSV rows
/// "surface,x0,z0,x1,z1" [m]: a section view that gnuplot (pipelines/geom.mk) draws without
/// ParaView. With `bend` (a model without a symmetry plane, e.g. imported), cut by that plane
/// instead, rows "surface,u0,v0,u1,v1" in its (along, across) axes from its origin [m].
/// Written atomically (core::write_atomically).
void write_midplane_csv(const std::string& path, const TetMesh& mesh, const BendPlane* bend = nullptr);

/// Writes `j` (pretty-printed) to `path` atomically (core::write_atomically).
void write_json_file(const std::string& path, const nlohmann::json& j);

}  // namespace gisim::geom
