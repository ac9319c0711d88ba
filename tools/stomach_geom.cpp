// stomach-geom: builds the stomach (and esophagus) solid model from a parameter file, meshes it
// with linear tetrahedra, checks it, measures it against the paper's Table 1 and writes the mesh,
// planes, report and surfaces into one output folder.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "libgeom/cad/gmsh_session.hpp"
#include "libgeom/cad/model_cad.hpp"
#include "libgeom/checks/surface_checks.hpp"
#include "libgeom/io/model_files.hpp"
#include "libgeom/io/planes_file.hpp"
#include "libgeom/io/staging_dir.hpp"
#include "libgeom/io/surface_io.hpp"
#include "libgeom/io/vtu_io.hpp"
#include "libgeom/mesh/mesher.hpp"
#include "libgeom/mesh/quality.hpp"
#include "libgeom/stomach/measure_mesh.hpp"

#ifndef GISIM_DEFAULT_PARAMS
#define GISIM_DEFAULT_PARAMS "data/stomach.json"
#endif

using namespace gisim::geom;

namespace {

struct Progress {
  bool quiet = false;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), phase_start = start;
  std::vector<std::pair<std::string, double>> timings;
  std::string phase;
  int step = 0, steps = 0;

  void begin(const std::string& name) {
    phase = name;
    phase_start = std::chrono::steady_clock::now();
    ++step;
    if (!quiet) std::fprintf(stderr, "stomach-geom [%d/%d] %s ...\n", step, steps, name.c_str());
  }
  void end() {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - phase_start).count();
    timings.emplace_back(phase, s);
    if (!quiet) std::fprintf(stderr, "stomach-geom [%d/%d] %s done in %.2f s\n", step, steps, phase.c_str(), s);
  }
  double total() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
};

void print_table1(const char* title, const Table1Figures& t) {
  std::printf("%s\n", title);
  std::printf("  lesser curvature   %8.2f cm   (paper 22.16)\n", 100 * t.lesser_curvature);
  std::printf("  greater curvature  %8.2f cm   (paper 33.25)\n", 100 * t.greater_curvature);
  std::printf("  centerline         %8.2f cm   (paper 24.80)\n", 100 * t.centerline);
  std::printf("  cavity volume      %8.3f L    (paper 0.85)\n", 1e3 * t.cavity_volume);
  std::printf("  widest diameter    %8.2f cm   (paper 9.5)\n", 100 * t.widest_diameter);
  std::printf("  pyloric diameter   %8.2f cm   (paper 1.6)\n", 100 * t.pyloric_diameter);
  std::printf("  CM / LM thickness  %6.3f / %.3f mm (paper 2.75 / 2.75)\n", 1e3 * t.cm_thickness, 1e3 * t.lm_thickness);
}

// The KEY=VALUE assignments of an overrides file {"mesh.size": 0.006, ...}.
std::vector<std::string> overrides_from_file(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": invalid JSON: " + e.what());
  }
  if (!j.is_object()) throw std::runtime_error(path + ": must be a JSON object of \"KEY\": VALUE overrides");
  std::vector<std::string> out;
  for (const auto& [key, value] : j.items()) out.push_back(key + "=" + value.dump());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  // 1. Parse the command line.
  CLI::App app{"stomach-geom: parametric stomach/esophagus model -> checked, measured tetrahedral mesh (SI units)"};
  std::string params_path = GISIM_DEFAULT_PARAMS, out_dir, model_name = "stomach", surface_format = "stl", name;
  std::vector<std::string> overrides;
  double mesh_size = 0;
  int threads = 0;
  bool quiet = false, design_only = false;
  app.add_option("--params", params_path, "Parameter file (JSON, metres and radians)")->capture_default_str();
  app.add_option("--out", out_dir, "Output folder (created; files appear only when the whole run succeeds)");
  app.add_option("--model", model_name, "Which model: stomach (Example 1), esophagus, or combined (joined at the cardia)")
      ->check(CLI::IsMember({"stomach", "esophagus", "combined"}))
      ->capture_default_str();
  app.add_option("--mesh-size", mesh_size, "Target tetrahedron edge length [m]; overrides mesh.size")->check(CLI::PositiveNumber);
  std::string set_file;
  app.add_option("--set-file", set_file, "JSON object of overrides {\"KEY\": VALUE, ...}, applied before --set (e.g. a pipeline preset)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "Override any parameter, KEY=VALUE with a dotted path, e.g. stomach.cm_thickness=0.003 (repeatable)");
  app.add_option("--surface-format", surface_format, "Format of the exported surfaces")
      ->check(CLI::IsMember({"stl", "stl-ascii", "obj", "ply"}))
      ->capture_default_str();
  app.add_option("--name", name, "Base name of the output files (default: the model name)");
  app.add_option("--threads", threads, "Threads for meshing and measuring (0: all cores)")->check(CLI::NonNegativeNumber);
  app.add_flag("--design-only", design_only, "Validate the parameters and print the design Table 1 figures; build and write nothing");
  app.add_flag("--quiet", quiet, "No progress on stderr");
  CLI11_PARSE(app, argc, argv);

  try {
    // 2. Read and validate the parameters; echo what was resolved.
    if (!set_file.empty()) {
      const std::vector<std::string> preset = overrides_from_file(set_file);
      overrides.insert(overrides.begin(), preset.begin(), preset.end());
    }
    if (mesh_size > 0) overrides.push_back("mesh.size=" + std::to_string(mesh_size));
    const GeometryParams params = read_geometry_params(params_path, overrides);
    const ModelKind kind = model_kind_from_string(model_name);
    if (name.empty()) name = model_name;
    const StomachLayout layout(params.stomach, params.source);
    const Table1Figures design = design_table1(layout, params.stomach, params.esophagus.junction_angle);
    std::printf("stomach-geom: params %s, model %s, mesh size %.4g m (pylorus x%.2f within %.3g m), %s, surfaces %s\n",
                params.source.c_str(), model_name.c_str(), params.mesh.size, params.mesh.pylorus_size_factor,
                params.mesh.pylorus_refinement_radius, params.mesh.algorithm.c_str(), surface_format.c_str());
    if (design_only) {
      print_table1("design figures (construction curves, no mesh):", design);
      return 0;
    }
    if (out_dir.empty()) throw std::runtime_error("--out is required (the folder for the mesh, planes, report and surfaces)");

    Progress progress;
    progress.quiet = quiet;
    progress.steps = 6;
    StagingDir staging(out_dir);
    GmshSession session(quiet ? 0 : 1, threads);

    // 3. Solid model.
    progress.begin("solid model (OpenCASCADE loft, dome, conforming layers)");
    const CadModel cad = build_cad(params, layout, kind);
    progress.end();

    // 4. Mesh.
    progress.begin("tetrahedral mesh");
    const TetMesh mesh = generate_mesh(cad, params, layout, kind, threads);
    write_current_msh(staging.path(name + ".msh"));
    progress.end();

    // 5. Checks: every layer's boundary and the fluid space's boundary must be closed, free of
    //    self-intersections, outward oriented.
    progress.begin("surface checks (CGAL)");
    std::vector<NamedCheck> checks;
    std::vector<std::pair<std::string, TriSurface>> surfaces;
    for (int r = 0; r < static_cast<int>(mesh.region_names.size()); ++r)
      surfaces.emplace_back(mesh.region_names[r], region_boundary(mesh, r));
    std::vector<CapPlane> caps;
    if (kind != ModelKind::esophagus) caps.push_back({layout.planes().back().origin, layout.planes().back().normal});
    if (kind != ModelKind::stomach) {
      const EsophagusFrame f = esophagus_frame(layout, params.esophagus);
      caps.push_back({f.origin + params.esophagus.length * f.direction, f.direction});
      if (kind == ModelKind::esophagus) caps.push_back({f.origin, -f.direction});
    }
    const std::string wall = kind == ModelKind::esophagus ? "esophagus_lumen" : "cavity";
    std::vector<std::string> walls{wall};
    if (kind == ModelKind::combined) walls.push_back("esophagus_lumen");
    surfaces.emplace_back(kind == ModelKind::esophagus ? "lumen" : "cavity", fluid_boundary(mesh, walls, {"cavity_end"}, caps));
    for (const auto& [n, s] : surfaces) {
      require_closed_outward(s, n + " surface of the " + model_name + " mesh");
      checks.push_back({n, check_surface(s)});
    }
    progress.end();

    // 6. Measure Table 1 on the mesh, and the element quality.
    progress.begin("measurements and element quality");
    MeshMeasurements measured;
    const bool measure = kind == ModelKind::stomach;
    if (measure) measured = measure_stomach_mesh(mesh, layout, params.esophagus.junction_angle, 3, 10);
    const auto quality = mesh_quality(mesh);
    progress.end();

    // 7. Write everything, then move it into place.
    progress.begin("writing outputs");
    CellFields fields;
    Eigen::MatrixXd gamma(mesh.tets.rows(), 1);
    for (long e = 0; e < mesh.tets.rows(); ++e) gamma(e, 0) = tet_gamma(mesh, e);
    fields.reals.emplace_back("quality_gamma", gamma);
    write_vtu(staging.path(name + ".vtu"), mesh, fields);
    const std::string ext = surface_format == "stl-ascii" ? "stl" : surface_format;
    for (const auto& [n, s] : surfaces) write_surface(staging.path(name + "_" + n + "." + ext), s, surface_format);
    write_planes_file(staging.path("planes.json"), make_planes_file(layout, params, kind));
    write_midplane_csv(staging.path(name + "_midplane.csv"), mesh);
    progress.end();
    progress.begin("report");
    auto timings = progress.timings;
    timings.emplace_back("total", progress.total());
    write_json_file(staging.path("report.json"),
                    report_json(params, kind, design, measure ? &measured : nullptr, cad, mesh, quality, checks, timings));
    staging.commit();
    progress.end();

    // 8. Report.
    std::printf("mesh: %ld nodes, %ld tets", static_cast<long>(mesh.nodes.rows()), static_cast<long>(mesh.tets.rows()));
    for (const auto& q : quality) std::printf(", %s %ld (gamma min %.3f mean %.3f)", q.region.c_str(), q.tets, q.gamma_min, q.gamma_mean);
    std::printf("\n");
    if (measure) print_table1("Table 1 measured on the mesh:", measured.table1);
    std::printf("wrote %s/{%s.msh, %s.vtu, planes.json, report.json, %s_midplane.csv, %s_*.%s} in %.1f s\n", out_dir.c_str(),
                name.c_str(), name.c_str(), name.c_str(), name.c_str(), ext.c_str(), progress.total());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stomach-geom: error: %s\n", e.what());
    return 1;
  }
}
