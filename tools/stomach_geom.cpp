// stomach-geom: builds the stomach (and esophagus) solid model from a parameter file, or the
// stomach from a segmented cavity surface (--cavity-surface), meshes it
// with linear tetrahedra, checks it, measures it against the paper's Table 1 and writes the mesh,
// planes, report and surfaces into one output folder. The work is libgeom's (build_model,
// write_model_outputs); this file parses, validates, echoes and reports.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "libgeom/core/json_reader.hpp"
#include "libgeom/core/progress.hpp"
#include "libgeom/io/staging_dir.hpp"
#include "libgeom/model/stomach_model.hpp"

#ifndef GISIM_DEFAULT_PARAMS
#define GISIM_DEFAULT_PARAMS "data/stomach.json"
#endif

using namespace gisim::geom;

namespace {

// --name becomes a file name inside --out: anything else would write outside that folder.
void check_plain_name(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos)
    throw std::runtime_error("--name '" + name + "': must be a plain file name (not empty, no '/', not '.' or '..')");
}

struct Options {
  std::string params = GISIM_DEFAULT_PARAMS, out, model = "stomach", surface_format = "stl", name;
  std::vector<std::string> set_files, overrides;
  double mesh_size = 0, fill = 0;
  ImportOptions import;
  std::vector<double> fundus_hint;
  int threads = 0;
  bool quiet = false, design_only = false;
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

// The fill state as resolved, so that a run's log says which stomach it built.
void print_fill(const GeometryParams& params) {
  const FillState& f = params.fill;
  if (f.requested_volume == 0) {
    std::printf("fill: none (stomach.fill_volume 0: the sections as given)\n");
    return;
  }
  std::printf(
      "fill: %.4g m^3 = %.4g L requested, design volume %.6g L reached (sections as given %.4g L); lateral factor "
      "%.4f, axial %.4f (exponent %.2g), centerline %.4f; wall %s x%.4f\n",
      f.requested_volume, 1e3 * f.requested_volume, 1e3 * f.design_volume, 1e3 * f.given_volume, f.lateral_factor,
      f.axial_factor, params.stomach.fill_axial_exponent, f.centerline_factor,
      to_string(params.stomach.fill_wall).c_str(), f.wall_factor);
}

// The KEY=VALUE assignments of an overrides file {"mesh.size": 0.006, ...}, read strictly
// (a repeated key is an error, not last-wins).
std::vector<std::string> overrides_from_file(const std::string& path) {
  const nlohmann::json j = gisim::core::load_json(path);
  if (!j.is_object())
    throw gisim::core::InputError(
        gisim::core::field_message(path, "(root)", j, "a JSON object of \"KEY\": VALUE overrides"));
  std::vector<std::string> out;
  for (const auto& [key, value] : j.items()) out.push_back(key + "=" + value.dump());
  return out;
}

std::string set_files_echo(const std::vector<std::string>& files) {
  std::string echo;
  for (const auto& f : files) echo += ", set-file " + f;
  return echo;
}

}  // namespace

int main(int argc, char** argv) {
  // 1. Parse the command line.
  Options opt;
  CLI::App app{"stomach-geom: parametric stomach/esophagus model -> checked, measured tetrahedral mesh (SI units)"};
  app.add_option("--params", opt.params, "Parameter file (JSON, metres and radians)")->capture_default_str();
  app.add_option("--out", opt.out, "Output folder (created; files appear only when the whole run succeeds)");
  app.add_option("--model", opt.model,
                 "Which model: stomach (Example 1), esophagus, or combined (joined at the cardia)")
      ->check(CLI::IsMember({"stomach", "esophagus", "combined"}))
      ->capture_default_str();
  // Range-checked with mesh.size's own range and message, as an override.
  CLI::Option* mesh_size =
      app.add_option("--mesh-size", opt.mesh_size, "Target tetrahedron edge length [m]; overrides mesh.size");
  CLI::Option* fill = app.add_option(
      "--fill", opt.fill,
      "Fill state: design cavity volume [m^3] (0.0015 = 1.5 L) the default anatomy is mapped to; overrides "
      "stomach.fill_volume (0: the sections as given)");
  app.add_option("--set-file", opt.set_files,
                 "JSON object of overrides {\"KEY\": VALUE, ...}, applied before --set (e.g. a pipeline preset; "
                 "repeatable, applied in order)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", opt.overrides,
                 "Override any parameter, KEY=VALUE with a dotted path, e.g. stomach.cm_thickness=0.003 (repeatable)");
  app.add_option("--cavity-surface", opt.import.cavity_surface,
                 "Grow the stomach from this segmented cavity surface (STL, OBJ or PLY; closed, or open at its two "
                 "ends) instead of the parametric sections")
      ->check(CLI::ExistingFile);
  app.add_option("--surface-scale", opt.import.scale,
                 "Factor from the cavity surface's units to metres (0.001 for millimetres)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-hole-diameter", opt.import.max_hole_diameter,
                 "Openings of the cavity surface narrower than this are holes and are filled; wider ones are its "
                 "ends [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--fundus-end", opt.fundus_hint,
                 "X,Y,Z [m]: the cavity surface's end nearest this point is the fundus (default: the higher end)")
      ->expected(3)
      ->delimiter(',');
  app.add_option("--surface-format", opt.surface_format, "Format of the exported surfaces")
      ->check(CLI::IsMember({"stl", "stl-ascii", "obj", "ply"}))
      ->capture_default_str();
  app.add_option("--name", opt.name, "Base name of the output files (default: the model name)");
  app.add_option("--threads", opt.threads, "Threads for meshing and measuring (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--design-only", opt.design_only,
               "Validate the parameters and print the design Table 1 figures; build and write nothing");
  app.add_flag("--quiet", opt.quiet, "Print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "stomach-geom: error: %s (stomach-geom --help lists the options)\n", e.what());
    return 1;
  }
  remove_staging_folders_on_signal();

  try {
    // 2. Read and validate the parameters.
    std::vector<std::string> overrides;
    for (const auto& file : opt.set_files) {
      const auto from_file = overrides_from_file(file);
      overrides.insert(overrides.end(), from_file.begin(), from_file.end());
    }
    overrides.insert(overrides.end(), opt.overrides.begin(), opt.overrides.end());
    if (mesh_size->count() > 0) overrides.push_back("mesh.size=" + nlohmann::json(opt.mesh_size).dump());
    if (fill->count() > 0) overrides.push_back("stomach.fill_volume=" + nlohmann::json(opt.fill).dump());
    const GeometryParams params = read_geometry_params(opt.params, overrides);
    const ModelKind kind = model_kind_from_string(opt.model);
    const bool imported = !opt.import.cavity_surface.empty();
    if (imported && kind != ModelKind::stomach)
      throw std::runtime_error("--cavity-surface grows the stomach alone: --model must be stomach, not " + opt.model);
    if (imported && params.stomach.fill_volume > 0)
      throw std::runtime_error(
          "--fill (stomach.fill_volume) maps the parametric anatomy; a --cavity-surface is taken "
          "as segmented, at its own fill");
    if (imported && opt.design_only)
      throw std::runtime_error("--design-only checks the parametric sections; a --cavity-surface has none to check");
    if (!opt.fundus_hint.empty()) opt.import.fundus_hint = {opt.fundus_hint[0], opt.fundus_hint[1], opt.fundus_hint[2]};
    if (app.count("--name") > 0) check_plain_name(opt.name);
    if (opt.name.empty()) opt.name = opt.model;
    const StomachLayout layout(params.stomach, params.source);
    if (!opt.design_only && opt.out.empty())
      throw std::runtime_error("--out is required (the folder for the mesh, planes, report and surfaces)");
    if (!opt.design_only) prepare_output_folder(opt.out);

    // 3. Echo every resolved option.
    if (!opt.quiet)
      std::printf(
          "stomach-geom: params %s, model %s, mesh size %.4g m (pylorus x%.2f within %.3g m, esophagus %.4g m), "
          "%s, surfaces %s, out %s, name %s, threads %d%s\n",
          params.source.c_str(), opt.model.c_str(), params.mesh.size, params.mesh.pylorus_size_factor,
          params.mesh.pylorus_refinement_radius, params.mesh.esophagus_size, params.mesh.algorithm.c_str(),
          opt.surface_format.c_str(), opt.out.empty() ? "(none)" : opt.out.c_str(), opt.name.c_str(), opt.threads,
          set_files_echo(opt.set_files).c_str());
    if (!opt.quiet && !imported) print_fill(params);
    if (!opt.quiet && imported)
      std::printf("stomach-geom: cavity surface %s, scale %.6g to m, holes below %.4g m filled, fundus end %s\n",
                  opt.import.cavity_surface.c_str(), opt.import.scale, opt.import.max_hole_diameter,
                  opt.fundus_hint.empty() ? "the higher one" : "nearest --fundus-end");
    if (opt.design_only) {
      if (!opt.quiet)
        print_table1("design figures (construction curves, no mesh):",
                     design_table1(layout, params.stomach, params.esophagus.junction_angle));
      return 0;
    }

    // 4. Build, check and measure the model, then write it all or nothing.
    gisim::core::Progress progress("stomach-geom", kModelPhases, opt.quiet);
    const GmshSession session(opt.quiet ? 0 : 1, opt.threads);
    const StomachModel model = imported
                                   ? build_imported_model(session, params, opt.import, {kind, opt.threads}, progress)
                                   : build_model(session, params, {kind, opt.threads}, progress);
    const OutputOptions outputs{opt.name, opt.surface_format};
    write_model_outputs(session, model, opt.out, outputs, progress);

    // 5. Report.
    if (opt.quiet) return 0;
    const TetMesh& mesh = model.mesh;
    std::printf("mesh: %ld nodes, %ld tets", static_cast<long>(mesh.nodes.rows()), static_cast<long>(mesh.tets.rows()));
    for (const auto& q : model.quality)
      std::printf(", %s %ld (gamma min %.3f mean %.3f)", q.region.c_str(), q.tets, q.gamma_min, q.gamma_mean);
    std::printf("\n");
    if (model.imported) {
      const ImportSummary& im = *model.imported;
      std::printf(
          "import: %ld vertices welded, %ld degenerate and %ld duplicate faces removed, %ld components dropped, %ld "
          "faces flipped, %ld holes filled; ends cut: %zu; remeshed to %ld faces; centerline %.2f cm (leaves its "
          "bend plane by %.2f mm)\n",
          im.repair.merged_vertices, im.repair.removed_degenerate_faces, im.repair.removed_duplicate_faces,
          im.repair.removed_components, im.repair.flipped_faces, im.repair.filled_holes, im.clipped_ends.size(),
          im.faces, 100 * im.centerline_length, 1e3 * im.bend_plane_offset);
      print_table1("Table 1 of the imported surface (fitted planes):", model.design);
    }
    if (model.measured) print_table1("Table 1 measured on the mesh:", model.measurements.table1);
    std::printf("wrote %s/{", opt.out.c_str());
    const std::vector<std::string> names = model_output_names(model, outputs);
    for (std::size_t i = 0; i < names.size(); ++i) std::printf("%s%s", i ? ", " : "", names[i].c_str());
    std::printf("} in %.1f s, peak memory %.0f MB\n", progress.elapsed(), gisim::core::peak_rss_bytes() / 1e6);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stomach-geom: error: %s\n", e.what());
    return 1;
  }
}
