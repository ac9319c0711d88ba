#include "libsolver/run/simulation.hpp"

#include <omp.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <vector>

#include "libsolver/io/checkpoint.hpp"
#include "libsolver/io/midplane_frame.hpp"
#include "libsolver/io/vtk_output.hpp"
#include "libsolver/levelset/shapes.hpp"
#include "libsolver/run/immersed_structure.hpp"

namespace gisim::solver {

namespace fs = std::filesystem;

void set_initial_state(const Case& c, FlowSolver& solver) {
  FlowState& s = solver.state();
  sample_level_set(solver.grid(), c.shape, s.level_set);
  for (int d = 0; d < 3; ++d) {
    s.velocity.c[d].assign(solver.grid().size(), c.initial_velocity[d]);
    s.previous_velocity.c[d] = s.velocity.c[d];
  }
  s.pressure.assign(solver.grid().size(), 0.0);
  s.pressure_increment.assign(solver.grid().size(), 0.0);
  s.time = 0;
  s.step = 0;
  s.has_previous_velocity = false;
  s.previous_dt = 0;
  solver.apply_boundary_conditions();
  if (c.flow.reinit_interval > 0) solver.reinitialise_level_set();
  solver.initialise_pressure();
}

namespace {

const char* kCsvHeader =
    "step,t_s,dt_s,dt_limit,kinetic_energy_J,max_speed_m_s,max_div_1_s,inside_volume_m3,inside_centroid_x_m,"
    "inside_centroid_y_m,inside_centroid_z_m,outside_volume_m3,outside_centroid_x_m,outside_centroid_y_m,outside_centroid_z_m,"
    "poisson_iterations,poisson_relative_residual,wall_s";

// Keeps the header and the rows up to `step` of an existing CSV (used on restart).
void truncate_csv(const std::string& path, long step) {
  std::ifstream in(path);
  std::vector<std::string> keep;
  std::string line;
  while (std::getline(in, line)) {
    if (keep.empty()) { keep.push_back(line); continue; }
    if (std::stol(line.substr(0, line.find(','))) <= step) keep.push_back(line);
  }
  in.close();
  std::ofstream out(path + ".tmp");
  for (const auto& l : keep) out << l << "\n";
  out.close();
  commit_file(path + ".tmp", path);
}

// Entries of an existing .pvd with time <= t (used on restart).
std::vector<PvdEntry> read_pvd(const std::string& path, double t) {
  std::vector<PvdEntry> out;
  std::ifstream in(path);
  std::string line;
  const std::regex entry("timestep=\"([^\"]+)\".*file=\"([^\"]+)\"");
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_search(line, m, entry) && std::stod(m[1]) <= t) out.push_back({std::stod(m[1]), m[2]});
  return out;
}

// Machine-readable cost of the run, for reports and benchmarks.
void write_run_summary(const std::string& path, const RunSummary& s, const Grid& grid) {
  const double loop = std::max(s.wall_seconds - s.setup_seconds, 1e-12);
  nlohmann::json j = {{"steps", s.steps},
                      {"final_step", s.final_step},
                      {"final_time_s", s.final_time},
                      {"wall_s", s.wall_seconds},
                      {"setup_s", s.setup_seconds},
                      {"threads", omp_get_max_threads()},
                      {"peak_rss_bytes", s.peak_rss_bytes},
                      {"cells", grid.cell_count()},
                      {"cell_steps_per_s", double(grid.cell_count()) * double(s.steps) / loop},
                      {"structure_nodes", s.structure_nodes},
                      {"structure_elements", s.structure_elements},
                      {"poisson_iterations", s.poisson_iterations},
                      {"stopped_by_signal", s.stopped_by_signal},
                      {"seconds",
                       {{"advection", s.times.advection},
                        {"level_set", s.times.level_set},
                        {"pressure", s.times.pressure},
                        {"structure_forces", s.structure_times.structure_forces},
                        {"coupling", s.structure_times.coupling},
                        {"fluid", s.structure_nodes ? s.structure_times.fluid : s.times.advection + s.times.level_set + s.times.pressure},
                        {"output", s.output_seconds}}}};
  std::ofstream(path + ".tmp") << j.dump(2) << "\n";
  commit_file(path + ".tmp", path);
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const long s = long(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace

std::string structure_checkpoint_path(const std::string& fluid_checkpoint) {
  const fs::path p(fluid_checkpoint);
  return (p.parent_path() / (p.stem().string() + "_structure" + p.extension().string())).string();
}

RunSummary run_case(const Case& c, const RunOptions& options) {
  RunSummary summary;
  const double wall_start = omp_get_wtime();
  fs::create_directories(options.output_directory);
  const fs::path dir(options.output_directory);
  const std::string checkpoint_path = (dir / "checkpoint.bin").string();
  const std::string csv_path = (dir / "diagnostics.csv").string();
  const std::string sections_path = (dir / "sections.csv").string();
  const std::string frames_path = (dir / "midplane_frames.csv").string();
  const bool restart = !options.restart_file.empty();

  if (!options.quiet)
    std::fprintf(stderr, "[init] %s\n", !restart ? "level set from the initial shape, hydrostatic pressure"
                                                 : ("state from " + options.restart_file).c_str());
  FlowSolver solver(c.flow);
  const Grid& grid = solver.grid();
  const bool two_phase = solver.two_phase();  // a homogeneous fluid has no interface to draw
  if (!restart) set_initial_state(c, solver);
  else {
    read_checkpoint(options.restart_file, grid, solver.state());
    solver.apply_boundary_conditions();
  }
  std::unique_ptr<ImmersedStructure> structure;
  if (c.structure) {
    if (!options.quiet) std::fprintf(stderr, "[init] structure from %s\n", c.structure->mesh.c_str());
    try {
      structure = std::make_unique<ImmersedStructure>(*c.structure, solver);
    } catch (const std::runtime_error& e) {
      throw CaseError(e.what());  // a bad mesh, layer or planes file is bad input, not a failed run
    }
    if (restart) structure->read_checkpoint(structure_checkpoint_path(options.restart_file));
    summary.structure_nodes = long(structure->node_count());
    summary.structure_elements = long(structure->element_count());
  }

  // CSV files: fresh with a row for the initial state, or cut back to the restart step.
  const std::string csv_header = std::string(kCsvHeader) + (structure ? ImmersedStructure::csv_header() : "");
  auto start_csv = [&](const std::string& path, const std::string& header) {
    if (restart && fs::exists(path)) truncate_csv(path, solver.state().step);
    else { std::ofstream(path + ".tmp") << header << "\n"; commit_file(path + ".tmp", path); }
  };
  const bool sections = structure && structure->has_sections();
  start_csv(csv_path, csv_header);
  if (sections) start_csv(sections_path, structure->sections_header());
  if (c.output.midplane) start_csv(frames_path, "step,t_s,file");
  std::vector<PvdEntry> field_entries, surface_entries, structure_entries;
  if (restart) {
    field_entries = read_pvd((dir / "fields.pvd").string(), solver.state().time);
    surface_entries = read_pvd((dir / "surface.pvd").string(), solver.state().time);
    structure_entries = read_pvd((dir / "structure.pvd").string(), solver.state().time);
  }
  std::ofstream csv(csv_path, std::ios::app), sections_csv, frames_csv;
  csv.precision(10);
  if (sections) sections_csv.open(sections_path, std::ios::app), sections_csv.precision(10);
  if (c.output.midplane) frames_csv.open(frames_path, std::ios::app), frames_csv.precision(10);

  auto write_rows = [&](double dt, const std::string& limit, const StepReport& report, Eigen::Index points) {
    const FlowState& s = solver.state();
    const Diagnostics d = solver.diagnostics();
    csv << s.step << ',' << s.time << ',' << dt << ',' << limit << ',' << d.kinetic_energy << ',' << d.max_speed << ','
        << (s.step == 0 ? d.max_divergence : report.max_divergence) << ',' << d.phases[0].volume << ','
        << d.phases[0].centroid[0] << ',' << d.phases[0].centroid[1] << ',' << d.phases[0].centroid[2] << ','
        << d.phases[1].volume << ',' << d.phases[1].centroid[0] << ',' << d.phases[1].centroid[1] << ','
        << d.phases[1].centroid[2] << ',' << report.poisson.iterations << ',' << report.poisson.relative_residual << ','
        << omp_get_wtime() - wall_start;
    if (structure) structure->write_csv_values(csv, points);
    csv << '\n';
    if (sections) structure->write_sections_row(sections_csv);
  };
  auto write_output = [&]() {
    if (!options.write_fields) return;
    const double t0 = omp_get_wtime();
    const long step = solver.state().step;
    const double time = solver.state().time;
    char name[64];
    std::snprintf(name, sizeof name, "fields_%06ld.vti", step);
    write_fields_vti((dir / name).string(), solver);
    field_entries.push_back({time, name});
    write_pvd((dir / "fields.pvd").string(), field_entries);
    if (two_phase) {
      std::snprintf(name, sizeof name, "surface_%06ld.vtp", step);
      write_zero_level_set_vtp((dir / name).string(), grid, solver.state().level_set);
      surface_entries.push_back({time, name});
      write_pvd((dir / "surface.pvd").string(), surface_entries);
    }
    if (structure) {
      std::snprintf(name, sizeof name, "structure_%06ld.vtu", step);
      structure->write_frame((dir / name).string());
      structure_entries.push_back({time, name});
      write_pvd((dir / "structure.pvd").string(), structure_entries);
    }
    std::vector<const std::vector<PvdEntry>*> parts{&field_entries};
    if (two_phase) parts.push_back(&surface_entries);
    if (structure) parts.push_back(&structure_entries);
    write_pvd_parts((dir / "run.pvd").string(), parts);
    if (c.output.png_slice) {
      std::snprintf(name, sizeof name, "slice_%06ld.png", step);
      write_slice_png((dir / name).string(), solver, c.output.png_axis, c.output.png_position, c.output.png_field);
    }
    if (c.output.midplane) {
      std::snprintf(name, sizeof name, "midplane_%06ld.dat", step);
      static const geom::Points3 no_positions;
      static const std::vector<StructureFace> no_faces;
      write_midplane_frame((dir / name).string(), solver, c.output.midplane_axis, c.output.midplane_position,
                           structure ? structure->positions() : no_positions, structure ? structure->boundary() : no_faces);
      frames_csv << step << ',' << time << ',' << name << '\n' << std::flush;
    }
    summary.output_seconds += omp_get_wtime() - t0;
  };
  auto write_checkpoint_now = [&]() {
    const double t0 = omp_get_wtime();
    csv.flush();
    if (sections) sections_csv.flush();
    // Structure first: a fluid checkpoint on disk always has its structure partner.
    if (structure) structure->write_checkpoint(structure_checkpoint_path(checkpoint_path));
    write_checkpoint(checkpoint_path, grid, solver.state());
    summary.last_checkpoint = checkpoint_path;
    summary.output_seconds += omp_get_wtime() - t0;
  };
  if (!restart) {
    write_rows(0, "initial", StepReport{}, 0);
    write_output();
  }
  summary.setup_seconds = omp_get_wtime() - wall_start;
  summary.output_seconds = 0;  // output inside the time loop only; the first one is setup

  const double interval = c.output.interval;
  long next_output = interval > 0 ? long(std::floor(solver.state().time / interval + 1e-9)) + 1 : -1;
  double last_checkpoint_wall = omp_get_wtime(), last_progress_wall = 0;
  const double t_start = solver.state().time;

  while (solver.state().time < c.end_time * (1 - 1e-12) && (c.max_steps == 0 || solver.state().step < c.max_steps)) {
    if (options.stop_request && *options.stop_request) {
      summary.stopped_by_signal = int(*options.stop_request);
      write_checkpoint_now();
      if (!options.quiet)
        std::fprintf(stderr, "\nstopped by signal %d at step %ld, t = %.6g s; checkpoint %s\n", summary.stopped_by_signal,
                     solver.state().step, solver.state().time, checkpoint_path.c_str());
      break;
    }
    auto [dt, limit] = solver.compute_dt(c.end_time);
    if (structure) {
      const double structure_dt = structure->stable_dt();
      if (structure_dt < dt) dt = structure_dt, limit = DtLimit::Structure;
    }
    StepReport report;
    IBFEStepReport structure_report;
    try {
      if (structure) {
        structure_report = structure->step(dt);
        report = structure_report.fluid;
      } else {
        report = solver.step(dt);
      }
    } catch (const std::exception& e) {
      csv.flush();
      throw std::runtime_error(std::string(e.what()) + "; last checkpoint: " +
                               (summary.last_checkpoint.empty() ? std::string("none") : summary.last_checkpoint));
    }
    ++summary.steps;
    summary.poisson_iterations += report.poisson.iterations;
    const FlowState& s = solver.state();
    const double io0 = omp_get_wtime();
    write_rows(dt, to_string(limit), report, structure_report.interaction_points);
    summary.output_seconds += omp_get_wtime() - io0;
    if (report.poisson.iterations >= c.flow.poisson_max_iterations && !options.quiet)
      std::fprintf(stderr, "\nwarning: step %ld: pressure solve stopped at pressure.max_iterations = %d (relative residual %.2e)\n",
                   s.step, c.flow.poisson_max_iterations, report.poisson.relative_residual);
    const bool last = s.time >= c.end_time * (1 - 1e-12) || (c.max_steps > 0 && s.step >= c.max_steps);
    if ((interval > 0 && s.time >= next_output * interval * (1 - 1e-12)) || last) {
      write_output();
      if (interval > 0) next_output = long(std::floor(s.time / interval + 1e-9)) + 1;
    }
    const double now = omp_get_wtime();
    if ((c.output.checkpoint_steps > 0 && s.step % c.output.checkpoint_steps == 0) ||
        (c.output.checkpoint_seconds > 0 && now - last_checkpoint_wall >= c.output.checkpoint_seconds)) {
      write_checkpoint_now();
      last_checkpoint_wall = now;
    }
    if (!options.quiet && (now - last_progress_wall > 1.0 || last)) {
      const double done = (s.time - t_start) / (c.end_time - t_start);
      const double eta = done > 0 ? (now - wall_start) * (1 - done) / done : NAN;
      std::fprintf(stderr, "\r[run] step %ld  t %.5g s  dt %.3g s (%s)  poisson %d it (%.1e)", s.step, s.time, dt,
                   to_string(limit).c_str(), report.poisson.iterations, report.poisson.relative_residual);
      if (structure) std::fprintf(stderr, "  min J %.3f", structure_report.min_J);
      std::fprintf(stderr, "  %5.1f%%  ETA %s   ", 100 * (s.time / c.end_time), clock_text(eta).c_str());
      last_progress_wall = now;
    }
  }
  if (!summary.stopped_by_signal) write_checkpoint_now();
  if (!options.quiet) std::fprintf(stderr, "\n");
  summary.final_step = solver.state().step;
  summary.final_time = solver.state().time;
  summary.times = solver.times();
  if (structure) summary.structure_times = structure->coupling().times();
  summary.wall_seconds = omp_get_wtime() - wall_start;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  summary.peak_rss_bytes = double(usage.ru_maxrss) * 1024.0;
  // Only a finished run gets a summary: its presence tells a pipeline the run is complete.
  if (!summary.stopped_by_signal) write_run_summary((dir / "run_summary.json").string(), summary, grid);
  return summary;
}

}  // namespace gisim::solver
