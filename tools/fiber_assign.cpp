// fiber-assign: gives the muscle layers of a stomach / esophagus mesh their fibers (circular by
// plane projection, longitudinal from spline guide curves), finds each element's activation
// plane, and writes one .vtu for the solver and ParaView plus a JSON quality report.

#include <CLI/CLI.hpp>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "libfiber/assign/fiber_assign.hpp"
#include "libfiber/io/fiber_mesh_file.hpp"
#include "libfiber/io/fiber_output.hpp"
#include "libfiber/io/fiber_params.hpp"
#include "libfiber/io/guide_curves_file.hpp"
#include "libgeom/core/atomic_file.hpp"
#include "libgeom/core/progress.hpp"
#include "libgeom/io/planes_file.hpp"
#include "libgeom/io/staging_dir.hpp"
#include "libgeom/io/vtu_io.hpp"
#include "libgeom/mesh/msh_io.hpp"

namespace {

// --name becomes a file name inside --out: anything else would write outside that folder.
void check_plain_name(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos)
    throw std::runtime_error("--name '" + name + "': must be a plain file name (not empty, no '/', not '.' or '..')");
}

struct Options {
  std::string mesh, planes, params, guide_curves, out, name = "stomach_fibers";
  bool glyphs = false, quiet = false;
  double glyph_length = 0.002;
  int threads = 0;
};

}  // namespace

int main(int argc, char** argv) {
  // 1. Parse the command line.
  Options opt;
  CLI::App app{"fiber-assign: muscle fibers, activation planes and a fiber-quality report for a gisim mesh"};
  app.add_option("--mesh", opt.mesh, "Gmsh .msh from stomach-geom (named layers and surfaces)")->required();
  app.add_option("--planes", opt.planes, "planes.json written beside the mesh")->required();
  app.add_option("--params", opt.params, "fiber parameter file (data/fibers.json)")->required();
  app.add_option("--guide-curves", opt.guide_curves, "LM guide-curve file (data/lm_guide_curves.json)");
  app.add_option("--out", opt.out, "output folder")->required();
  app.add_option("--name", opt.name, "base name of the output files")->capture_default_str();
  app.add_flag("--glyphs", opt.glyphs, "also write <name>_lines.vtp (fiber glyphs) and <name>_guide_curves.vtp");
  app.add_option("--glyph-length", opt.glyph_length, "length of a fiber glyph [m]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", opt.threads, "OpenMP threads (0: OpenMP's default)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet", opt.quiet, "no progress messages on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "fiber-assign: error: %s (fiber-assign --help lists the options)\n", e.what());
    return 1;
  }
  gisim::geom::remove_staging_folders_on_signal();
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
  gisim::core::Progress progress("fiber-assign", 3, opt.quiet);
  if (!opt.quiet)
    std::cerr << "fiber-assign: mesh=" << opt.mesh << " planes=" << opt.planes << " params=" << opt.params
              << " guide-curves=" << (opt.guide_curves.empty() ? "(none)" : opt.guide_curves) << " out=" << opt.out
              << " name=" << opt.name << " glyphs=" << (opt.glyphs ? "yes" : "no")
              << " glyph-length=" << opt.glyph_length << " threads=" << threads << std::endl;

  try {
    // 2. Read and validate every input before anything is written.
    check_plain_name(opt.name);
    progress.begin("reading " + opt.mesh + ", " + opt.planes + ", " + opt.params);
    const gisim::geom::TetMesh mesh = gisim::geom::read_msh(opt.mesh);
    // Initialising Gmsh sets OpenMP's thread count to Gmsh's General.NumThreads (1): restore it.
    omp_set_num_threads(threads);
    const gisim::geom::PlanesFile planes = gisim::geom::read_planes_file(opt.planes);
    gisim::geom::check_planes_match_mesh(planes, mesh, opt.planes, opt.mesh);
    const gisim::fiber::FiberParams params = gisim::fiber::read_fiber_params(opt.params);
    std::unique_ptr<gisim::fiber::GuideCurvesFile> guide_curves;
    if (!opt.guide_curves.empty())
      guide_curves =
          std::make_unique<gisim::fiber::GuideCurvesFile>(gisim::fiber::read_guide_curves_file(opt.guide_curves));
    gisim::geom::prepare_output_folder(opt.out);

    // 3. Assign fibers and activation planes, and measure them.
    gisim::fiber::FiberInputs inputs;
    inputs.mesh = &mesh;
    inputs.planes = &planes;
    inputs.params = &params;
    inputs.guide_curves = guide_curves.get();
    inputs.mesh_path = opt.mesh;
    inputs.planes_path = opt.planes;
    inputs.params_path = opt.params;
    progress.begin("fibers and activation planes of " + std::to_string(mesh.tets.rows()) + " elements");
    const gisim::fiber::FiberField field =
        gisim::fiber::assign_fibers(inputs, [&](const std::string& step) { progress.message(step); });

    // 4. Write everything into a staging folder and move it into place only when all succeeded.
    progress.begin("writing " + opt.out);
    const double read_seconds = progress.timings()[0].second, assign_seconds = progress.timings()[1].second;
    const int files = 2 + (opt.glyphs ? 1 + !field.guide_curves.empty() : 0);
    int written = 0;
    auto next = [&](const std::string& file) { progress.update(written++, files, "writing " + file); };
    gisim::geom::StagingDir staging(opt.out);
    next(opt.name + ".vtu");
    gisim::fiber::write_fiber_mesh(staging.path(opt.name + ".vtu"), gisim::fiber::make_fiber_mesh(mesh, field));
    nlohmann::json report = gisim::fiber::fiber_report(field, planes, params);
    report["inputs"] = {
        {"mesh", opt.mesh}, {"planes", opt.planes}, {"params", opt.params}, {"guide_curves", opt.guide_curves}};
    report["threads"] = omp_get_max_threads();  // what the assignment ran with
    report["seconds"] = {{"read", read_seconds}, {"assign", assign_seconds}};
    next(opt.name + "_report.json");
    gisim::core::write_atomically(staging.path(opt.name + "_report.json"),
                                  [&](std::ostream& out) { out << report.dump(2) << "\n"; });
    if (opt.glyphs) {
      next(opt.name + "_lines.vtp");
      gisim::fiber::write_fiber_lines(staging.path(opt.name + "_lines.vtp"), field, mesh, opt.glyph_length);
      if (!field.guide_curves.empty()) {
        next(opt.name + "_guide_curves.vtp");
        gisim::fiber::write_guide_curves(staging.path(opt.name + "_guide_curves.vtp"), field.guide_curves);
      }
    }
    staging.commit();
    progress.end();

    // 5. Report the figures that say whether the fibers are usable.
    if (!opt.quiet) {
      for (const auto& q : field.quality) {
        if (q.kind == gisim::fiber::FiberKind::none) continue;
        std::cerr << "fiber-assign: " << q.name << ": " << q.with_fiber << "/" << q.elements
                  << " with fiber, axis deviation P95 " << q.axis_deviation.p95 << " deg, neighbour angle P95 "
                  << q.neighbour_angle.p95 << " deg" << std::endl;
      }
      const double total = progress.elapsed(), elements = static_cast<double>(mesh.tets.rows());
      char line[256];
      std::snprintf(line, sizeof line,
                    "done: %ld elements; read %.3f s, assign %.3f s (%.0f elements/s), total %.3f s (%.0f elements/s), "
                    "peak memory %.0f MB",
                    static_cast<long>(mesh.tets.rows()), read_seconds, assign_seconds,
                    elements / std::max(assign_seconds, 1e-9), total, elements / std::max(total, 1e-9),
                    gisim::core::peak_rss_bytes() / 1e6);
      progress.message(line);
    }
  } catch (const std::exception& e) {
    std::cerr << "fiber-assign: error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
