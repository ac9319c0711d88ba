#include "libgeom/io/model_files.hpp"

#include <algorithm>
#include <cmath>

#include "libgeom/core/atomic_file.hpp"

namespace gisim::geom {

namespace {

nlohmann::json table1_json(const Table1Figures& t) {
  return {{"lesser_curvature_m", t.lesser_curvature},
          {"greater_curvature_m", t.greater_curvature},
          {"centerline_m", t.centerline},
          {"cavity_volume_m3", t.cavity_volume},
          {"widest_diameter_m", t.widest_diameter},
          {"pyloric_diameter_m", t.pyloric_diameter},
          {"cm_thickness_m", t.cm_thickness},
          {"lm_thickness_m", t.lm_thickness}};
}

/// The fill state and the figures that bound its quality: the cavity volume on the mesh against the one asked
/// for, each region's element quality, and the CM/LM thickness on the mesh against the design's, plane by plane.
nlohmann::json fill_json(const GeometryParams& params, const Table1Figures& design, const MeshMeasurements* measured,
                         const std::vector<RegionQuality>& quality) {
  const FillState& fill = params.fill;
  nlohmann::json j = {{"requested_volume_m3", fill.requested_volume},
                      {"requested_volume_L", 1e3 * fill.requested_volume},
                      {"design_volume_m3", design.cavity_volume},
                      {"lateral_factor", fill.lateral_factor},
                      {"axial_factor", fill.axial_factor},
                      {"axial_exponent", params.stomach.fill_axial_exponent},
                      {"centerline_factor", fill.centerline_factor},
                      {"wall", to_string(params.stomach.fill_wall)},
                      {"wall_factor", fill.wall_factor}};
  if (fill.requested_volume > 0) {
    j["given_design_volume_m3"] = fill.given_volume;
    j["design_wall_volume_m3"] = {{"given", fill.given_wall_volume}, {"filled", fill.wall_volume}};
  }
  nlohmann::json q;
  nlohmann::json regions = nlohmann::json::array();
  for (const auto& r : quality)
    regions.push_back({{"name", r.region}, {"gamma_min", r.gamma_min}, {"gamma_mean", r.gamma_mean}});
  q["regions"] = regions;
  if (measured != nullptr) {
    const double wanted = fill.requested_volume > 0 ? fill.requested_volume : design.cavity_volume;
    q["mesh_cavity_volume_m3"] = measured->table1.cavity_volume;
    q["mesh_cavity_volume_relative_error"] = measured->table1.cavity_volume / wanted - 1.0;
    nlohmann::json planes = nlohmann::json::array();
    double worst = 0, cm_design = 0, cm_measured = 0, lm_design = 0, lm_measured = 0;
    for (const auto& pm : measured->planes) {
      if (pm.samples == 0) continue;
      const SectionParams& sec = params.stomach.sections.at(static_cast<std::size_t>(pm.index - 1));
      const double cm_error = pm.cm_mean / sec.cm_thickness - 1.0, lm_error = pm.lm_mean / sec.lm_thickness - 1.0;
      worst = std::max({worst, std::abs(cm_error), std::abs(lm_error)});
      cm_design += sec.cm_thickness;
      cm_measured += pm.cm_mean;
      lm_design += sec.lm_thickness;
      lm_measured += pm.lm_mean;
      planes.push_back({{"index", pm.index},
                        {"cm_design_m", sec.cm_thickness},
                        {"cm_measured_mean_m", pm.cm_mean},
                        {"lm_design_m", sec.lm_thickness},
                        {"lm_measured_mean_m", pm.lm_mean}});
    }
    q["thickness_planes"] = planes;
    q["cm_mean_thickness_relative_error"] = cm_design > 0 ? cm_measured / cm_design - 1.0 : 0.0;
    q["lm_mean_thickness_relative_error"] = lm_design > 0 ? lm_measured / lm_design - 1.0 : 0.0;
    q["thickness_worst_plane_relative_error"] = worst;
  }
  j["quality"] = q;
  return j;
}

}  // namespace

Table1Figures paper_table1() {
  Table1Figures t;
  t.lesser_curvature = 0.2216;
  t.greater_curvature = 0.3325;
  t.centerline = 0.248;
  t.cavity_volume = 0.85e-3;
  t.widest_diameter = 0.095;
  t.pyloric_diameter = 0.016;
  t.cm_thickness = 0.00275;
  t.lm_thickness = 0.00275;
  return t;
}

nlohmann::json report_json(const GeometryParams& params, ModelKind kind, const Table1Figures& design,
                           const MeshMeasurements* measured, const CadModel& cad, const TetMesh& mesh,
                           const std::vector<RegionQuality>& quality, const std::vector<NamedCheck>& checks,
                           const std::vector<std::pair<std::string, double>>& timings) {
  nlohmann::json j;
  j["format"] = "gisim-geometry-report";
  j["units"] = "SI (m, m^3, rad)";
  j["parameters"] = params.source;
  j["model"] = to_string(kind);
  j["mesh_size_m"] = params.mesh.size;

  const Table1Figures paper = paper_table1();
  nlohmann::json t1;
  t1["paper"] = table1_json(paper);
  t1["design"] = table1_json(design);
  if (measured != nullptr) {
    t1["measured_on_mesh"] = table1_json(measured->table1);
    const auto p = table1_json(paper), m = table1_json(measured->table1);
    nlohmann::json err;
    for (auto it = p.begin(); it != p.end(); ++it)
      err[it.key()] = m[it.key()].get<double>() / it.value().get<double>() - 1.0;
    t1["measured_relative_error"] = err;
    nlohmann::json planes = nlohmann::json::array();
    for (const auto& pm : measured->planes) {
      nlohmann::json e = {
          {"index", pm.index}, {"major_diameter_m", pm.major_diameter}, {"minor_diameter_m", pm.minor_diameter}};
      if (pm.samples > 0) {
        e["cm_thickness_m"] = {{"mean", pm.cm_mean}, {"min", pm.cm_min}, {"max", pm.cm_max}};
        e["lm_thickness_m"] = {{"mean", pm.lm_mean}, {"min", pm.lm_min}, {"max", pm.lm_max}};
        e["thickness_samples"] = pm.samples;
      }
      planes.push_back(e);
    }
    j["planes_measured"] = planes;
  }
  t1["definitions"] =
      "lesser: cardia to pylorus plane along the inside of the bend; greater: cardia over the fundus to the pylorus "
      "plane; both on the cavity wall in the symmetry plane y = 0. centerline: fundus apex to pylorus plane. "
      "thicknesses: mean point-to-surface distance over planes 3-10.";
  j["table1"] = t1;
  if (kind != ModelKind::esophagus) j["fill"] = fill_json(params, design, measured, quality);

  nlohmann::json regions = nlohmann::json::array();
  for (std::size_t r = 0; r < quality.size(); ++r) {
    const auto& q = quality[r];
    double cad_volume = 0;
    for (std::size_t c = 0; c < cad.regions.size(); ++c)
      if (cad.regions[c].name == q.region) cad_volume = cad.region_volumes[c];
    regions.push_back({{"name", q.region},
                       {"tets", q.tets},
                       {"mesh_volume_m3", q.volume},
                       {"cad_volume_m3", cad_volume},
                       {"volume_relative_error", cad_volume > 0 ? q.volume / cad_volume - 1.0 : 0.0},
                       {"quality_metric", "gamma = 3 * inradius / circumradius (1 = regular tetrahedron)"},
                       {"gamma_min", q.gamma_min},
                       {"gamma_mean", q.gamma_mean},
                       {"tets_gamma_below_0_1", q.gamma_below_0_1},
                       {"min_dihedral_angle_rad", q.min_dihedral},
                       {"mean_edge_length_m", q.edge_mean}});
  }
  j["mesh"] = {{"nodes", mesh.nodes.rows()},
               {"tets", mesh.tets.rows()},
               {"surface_triangles", mesh.tris.rows()},
               {"regions", regions},
               {"surfaces", mesh.surface_names}};
  j["cad_cavity_volume_m3"] = cad.cavity_volume;

  nlohmann::json cj = nlohmann::json::array();
  for (const auto& c : checks)
    cj.push_back({{"surface", c.surface},
                  {"closed", c.report.closed},
                  {"self_intersecting_pairs", c.report.self_intersecting_pairs},
                  {"outward", c.report.outward},
                  {"bounds_volume", c.report.bounds_volume},
                  {"enclosed_volume_m3", c.report.enclosed_volume},
                  {"area_m2", c.report.area},
                  {"faces", c.report.faces}});
  j["surface_checks"] = cj;
  nlohmann::json tj;
  for (const auto& [phase, seconds] : timings) tj[phase] = seconds;
  j["timings_s"] = tj;
  return j;
}

void write_midplane_csv(const std::string& path, const TetMesh& mesh, const BendPlane* bend) {
  const Eigen::Vector3d origin = bend ? bend->origin : Eigen::Vector3d::Zero();
  const Eigen::Vector3d normal = bend ? bend->normal : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = bend ? bend->along : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d v = bend ? bend->across : Eigen::Vector3d::UnitZ();
  core::write_atomically(path, [&](std::ostream& out) {
    out.precision(9);
    out << (bend ? "surface,u0,v0,u1,v1\n" : "surface,x0,z0,x1,z1\n");
    for (const auto& surface : mesh.surface_names)
      for (const auto& seg : cut_surface(mesh, surface, origin, normal))
        out << surface << "," << (seg[0] - origin).dot(u) << "," << (seg[0] - origin).dot(v) << ","
            << (seg[1] - origin).dot(u) << "," << (seg[1] - origin).dot(v) << "\n";
  });
}

void write_json_file(const std::string& path, const nlohmann::json& j) {
  core::write_atomically(path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace gisim::geom
