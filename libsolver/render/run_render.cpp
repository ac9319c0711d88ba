#include "libsolver/render/run_render.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "libgeom/core/atomic_file.hpp"
#include "libgeom/core/json_reader.hpp"
#include "libsolver/render/frame_renderer.hpp"
#include "libsolver/render/movie.hpp"
#include "libsolver/render/paraview_state.hpp"

namespace gisim::solver::render {
namespace {

namespace fs = std::filesystem;

// One frame's files read once for every view: each body's wall per wall field the views use,
// the interface, the fluid fields with the slice fields the views use.
struct LoadedFrame {
  double time = 0;
  std::map<std::string, std::vector<WallView>> walls;  ///< field -> per body
  std::unique_ptr<SurfaceMesh> interface;
  std::map<std::string, FluidFrame> fluid;  ///< slice field ("speed" for none) -> frame
};

struct Needs {
  std::set<std::string> wall_fields, slice_fields;
  bool interface = false;
};

LoadedFrame load_frame(const RunFrames& frames, double time, const Needs& needs) {
  LoadedFrame f;
  f.time = time;
  for (const std::string& field : needs.wall_fields)
    for (const auto& body : frames.bodies) f.walls[field].push_back(read_wall_view(nearest_file(body, time), field));
  if (needs.interface && !frames.surfaces.empty())
    f.interface = std::make_unique<SurfaceMesh>(read_surface_vtp(nearest_file(frames.surfaces, time)));
  if (!frames.fields.empty())
    for (const std::string& field : needs.slice_fields)
      f.fluid.emplace(field, read_fluid_frame(nearest_file(frames.fields, time), field));
  return f;
}

void widen(std::map<std::string, ColourRange>& ranges, const std::string& key, double lo, double hi) {
  auto it = ranges.find(key);
  if (it == ranges.end())
    ranges[key] = {lo, hi};
  else
    it->second = {std::min(it->second.lo, lo), std::max(it->second.hi, hi)};
}

void extend(SceneExtent& e, const LoadedFrame& f) {
  for (const auto& [field, walls] : f.walls)
    for (const WallView& w : walls) {
      for (Eigen::Index i = 0; i < w.points.rows(); ++i) e.scene.extend(Eigen::Vector3d(w.points.row(i).transpose()));
      if (w.value.size() > 0) widen(e.data_ranges, "wall:" + field, w.value.minCoeff(), w.value.maxCoeff());
    }
  const FluidFrame* any_fluid = f.fluid.empty() ? nullptr : &f.fluid.begin()->second;
  if (any_fluid) {
    e.fluid_box.extend(any_fluid->lower);
    e.fluid_box.extend(any_fluid->upper());
  }
  for (const auto& [field, fluid] : f.fluid) {
    const std::vector<double>& v = field == "speed" ? fluid.speed : fluid.field;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    widen(e.data_ranges, "slice:" + field, *lo, *hi);
  }
  if (f.interface && f.interface->points.rows() > 0) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (Eigen::Index i = 0; i < f.interface->points.rows(); ++i) {
      const Eigen::Vector3d p = f.interface->points.row(i).transpose();
      if (f.walls.empty()) e.scene.extend(p);
      if (any_fluid) {
        const double s = interpolate_cells(*any_fluid, any_fluid->speed, p);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
    }
    if (any_fluid) widen(e.data_ranges, "interface:speed", lo, hi);
  }
}

FrameData frame_data(const LoadedFrame& f, const ViewSpec& v) {
  FrameData d;
  d.time = f.time;
  if (auto it = f.walls.find(v.wall.field); it != f.walls.end())
    for (const WallView& w : it->second) d.walls.push_back(&w);
  // The wall's section on a slice needs the wall even when its surface is not drawn.
  if (d.walls.empty())
    if (auto it = f.walls.begin(); it != f.walls.end())
      for (const WallView& w : it->second) d.walls.push_back(&w);
  d.interface = f.interface.get();
  const std::string fluid_key = v.slice.enabled ? v.slice.field : "speed";
  if (auto it = f.fluid.find(fluid_key); it != f.fluid.end())
    d.fluid = &it->second;
  else if (!f.fluid.empty())
    d.fluid = &f.fluid.begin()->second;
  return d;
}

std::string still_name(const std::string& dir, const std::string& view, double t) {
  char b[64];
  std::snprintf(b, sizeof b, "_t%.3f.png", t);
  return (fs::path(dir) / (view + b)).string();
}

}  // namespace

RenderResult render_run(const RenderOptions& options, core::Progress& progress) {
  RenderResult result;
  progress.begin("find the run's frames");
  const RunFrames frames = find_run_frames(options.run_dir);
  std::vector<ViewSpec> views =
      options.views.empty() ? default_views(!frames.bodies.empty(), !frames.surfaces.empty(), !frames.fields.empty())
                            : options.views;
  if (views.empty())
    throw core::InputError(options.run_dir + ": nothing to draw (no body, interface or fields series)");
  for (ViewSpec& v : views) {
    auto drop = [&](bool& enabled, const std::string& layer, const std::string& series) {
      if (!enabled) return;
      enabled = false;
      progress.message("view " + v.name + ": no " + layer + " (the run has no " + series + "); left out");
    };
    if (frames.bodies.empty()) drop(v.wall.enabled, "wall", "body series");
    if (frames.bodies.empty()) v.slice.wall_section = false;
    if (frames.surfaces.empty()) drop(v.interface.enabled, "interface", "surface.pvd");
    if (frames.fields.empty()) drop(v.slice.enabled, "slice", "fields.pvd");
  }
  Needs needs;
  for (const ViewSpec& v : views) {
    if (v.wall.enabled || (v.slice.enabled && v.slice.wall_section)) needs.wall_fields.insert(v.wall.field);
    if (v.slice.enabled) needs.slice_fields.insert(v.slice.field);
    if (v.interface.enabled) {
      needs.interface = true;
      needs.slice_fields.insert("speed");
    }
  }
  const std::vector<double> stills = options.times.empty() ? std::vector<double>{} : frame_times(frames, options.times);
  const bool every_frame = options.movie || options.times.empty();
  const std::vector<double> series = every_frame ? frame_times(frames, {}) : std::vector<double>{};
  std::vector<double> all = stills;
  all.insert(all.end(), series.begin(), series.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  progress.message(std::to_string(views.size()) + " view(s), " + std::to_string(stills.size()) + " still time(s), " +
                   (every_frame ? std::to_string(series.size()) + " frames in the series" : "no series"));

  progress.begin("fix the scale (camera and colour ranges from sampled frames)");
  const double t_read0 = omp_get_wtime();
  SceneExtent extent;
  const std::size_t samples = std::min<std::size_t>(9, all.size());
  for (std::size_t s = 0; s < samples; ++s) {
    const std::size_t at = samples == 1 ? 0 : s * (all.size() - 1) / (samples - 1);
    extend(extent, load_frame(frames, all[at], needs));
  }
  result.read_seconds += omp_get_wtime() - t_read0;
  std::vector<ViewSpec> resolved;
  for (const ViewSpec& v : views) resolved.push_back(resolve_view(v, extent));

  fs::create_directories(options.out_dir);
  const std::string frames_dir = (fs::path(options.out_dir) / "frames").string();
  if (every_frame) fs::create_directories(frames_dir);
  std::vector<std::unique_ptr<FrameRenderer>> renderers;
  for (const ViewSpec& v : resolved) renderers.push_back(std::make_unique<FrameRenderer>(v));
  result.views.resize(resolved.size());
  for (std::size_t i = 0; i < resolved.size(); ++i) {
    result.views[i].name = resolved[i].name;
    if (every_frame)
      result.views[i].frames_pattern = (fs::path(frames_dir) / (resolved[i].name + "_%06d.png")).string();
  }

  progress.begin("draw");
  const std::set<double> still_set(stills.begin(), stills.end());
  std::map<double, int> series_index;
  for (std::size_t k = 0; k < series.size(); ++k) series_index[series[k]] = int(k);
  for (std::size_t n = 0; n < all.size(); ++n) {
    const double t = all[n];
    const double r0 = omp_get_wtime();
    const LoadedFrame loaded = load_frame(frames, t, needs);
    const double r1 = omp_get_wtime();
    result.read_seconds += r1 - r0;
    for (std::size_t i = 0; i < resolved.size(); ++i) {
      const FrameData data = frame_data(loaded, resolved[i]);
      RenderedView& out = result.views[i];
      if (still_set.count(t)) {
        out.stills.push_back(still_name(options.out_dir, out.name, t));
        renderers[i]->render(data, out.stills.back());
        ++result.pictures;
      }
      if (auto it = series_index.find(t); it != series_index.end()) {
        char name[32];
        std::snprintf(name, sizeof name, "_%06d.png", it->second);
        renderers[i]->render(data, (fs::path(frames_dir) / (out.name + name)).string());
        ++out.frames;
        ++result.pictures;
      }
    }
    result.draw_seconds += omp_get_wtime() - r1;
    char detail[64];
    std::snprintf(detail, sizeof detail, "frame at t = %.3f s", t);
    progress.update(double(n + 1), double(all.size()), detail, n + 1 == all.size());
  }

  if (options.movie) {
    progress.begin("encode the movies (ffmpeg)");
    const double m0 = omp_get_wtime();
    for (RenderedView& v : result.views) {
      v.mp4 = (fs::path(options.out_dir) / (v.name + ".mp4")).string();
      v.gif = (fs::path(options.out_dir) / (v.name + ".gif")).string();
      encode_movie(v.frames_pattern, v.frames, options.fps, v.mp4, v.gif, options.gif_width);
    }
    result.movie_seconds = omp_get_wtime() - m0;
  }

  progress.begin("ParaView states");
  RunSeriesFiles files;
  if (!frames.bodies.empty()) files.structure_pvd = fs::absolute(frames.body_pvd(0)).string();
  if (!frames.surfaces.empty()) files.surface_pvd = fs::absolute(fs::path(options.run_dir) / "surface.pvd").string();
  if (!frames.fields.empty()) files.fields_pvd = fs::absolute(fs::path(options.run_dir) / "fields.pvd").string();
  const double state_time = !stills.empty() ? stills.front() : all.front();
  for (std::size_t i = 0; i < resolved.size(); ++i) {
    result.views[i].paraview_state = (fs::path(options.out_dir) / (resolved[i].name + ".pvsm")).string();
    write_paraview_state(result.views[i].paraview_state, files, resolved[i], state_time);
  }

  result.seconds_per_picture = result.pictures ? (result.read_seconds + result.draw_seconds) / result.pictures : 0;
  nlohmann::json j = {{"run_dir", options.run_dir},      {"pictures", result.pictures},
                      {"read_s", result.read_seconds},   {"draw_s", result.draw_seconds},
                      {"movie_s", result.movie_seconds}, {"seconds_per_picture", result.seconds_per_picture},
                      {"views", nlohmann::json::array()}};
  for (std::size_t i = 0; i < resolved.size(); ++i) {
    const RenderedView& v = result.views[i];
    const ViewSpec& s = resolved[i];
    j["views"].push_back(
        {{"name", v.name},
         {"size", {s.width, s.height}},
         {"stills", v.stills},
         {"frames", v.frames},
         {"frames_pattern", v.frames_pattern},
         {"mp4", v.mp4},
         {"gif", v.gif},
         {"paraview_state", v.paraview_state},
         {"camera",
          {{"position", {s.camera.position[0], s.camera.position[1], s.camera.position[2]}},
           {"focal_point", {s.camera.focal_point[0], s.camera.focal_point[1], s.camera.focal_point[2]}},
           {"view_up", {s.camera.view_up[0], s.camera.view_up[1], s.camera.view_up[2]}},
           {"parallel_scale", s.camera.parallel_scale}}},
         {"wall_range", {s.wall.range.lo, s.wall.range.hi}},
         {"interface_speed_range", {s.interface.speed_range.lo, s.interface.speed_range.hi}},
         {"slice_range", {s.slice.range.lo, s.slice.range.hi}}});
  }
  result.summary_path = (fs::path(options.out_dir) / "render.json").string();
  core::write_atomically(result.summary_path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
  progress.end();
  return result;
}

}  // namespace gisim::solver::render
