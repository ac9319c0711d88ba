#pragma once
// A run folder's pictures and movies: every view of a views file (or the defaults for what the
// run holds) drawn at chosen times and/or at every frame, the frames encoded into MP4 and GIF,
// a ParaView state per view, and render.json with what was made and what it cost.
#include <string>
#include <vector>

#include "libgeom/core/progress.hpp"
#include "libsolver/render/view_spec.hpp"

namespace gisim::solver::render {

struct RenderOptions {
  std::string run_dir, out_dir;
  std::vector<ViewSpec> views;  ///< empty: default_views() for what the run holds
  std::vector<double> times;    ///< stills at the frames nearest these times [s]
  bool movie = false;           ///< every frame, encoded into <view>.mp4 and <view>.gif
  double fps = 10;              ///< movie frames per second
  int gif_width = 480;          ///< [pixels]
};

struct RenderedView {
  std::string name;
  std::vector<std::string> stills;  ///< <out>/<view>_t<T>.png, one per requested time
  std::string frames_pattern;       ///< <out>/frames/<view>_%06d.png, when every frame was drawn
  int frames = 0;
  std::string mp4, gif, paraview_state;
};

struct RenderResult {
  std::vector<RenderedView> views;
  int pictures = 0;                ///< PNGs written, all views
  double read_seconds = 0;         ///< reading and checking the run's files
  double draw_seconds = 0;         ///< rendering and writing PNGs
  double movie_seconds = 0;        ///< ffmpeg
  double seconds_per_picture = 0;  ///< (read + draw) / pictures
  std::string summary_path;        ///< <out>/render.json
};

/// Renders `options.run_dir` into `options.out_dir` (created): stills at `times`; with `movie`,
/// or when no time is given, every frame into <out>/frames/; the movie when asked; a ParaView
/// state <view>.pvsm per view; render.json. A layer whose data the run lacks (a wall in a
/// fluid-only run) is left out and said so in `progress`. The automatic colour ranges and the
/// fitted camera come from up to 9 frames spread over the series, so every picture of a view
/// shares one scale. Needs an X display (a HeadlessDisplay). Throws core::InputError for a bad
/// run folder or frame, std::runtime_error for files it cannot write.
RenderResult render_run(const RenderOptions& options, core::Progress& progress);

}  // namespace gisim::solver::render
