#pragma once
// One picture of one frame of a run, offscreen with VTK: the wall as a surface coloured by a
// field (whole, or clipped so the lumen shows), the fluid interface coloured by the speed
// there, a slice of a fluid field with the wall's section on it, a colour bar per coloured
// layer with its unit, the time, and a scale bar. Orthographic, so the scale bar holds
// everywhere in the picture. VTK types stay inside the .cpp.
#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "libsolver/io/wall_view.hpp"
#include "libsolver/render/run_frames.hpp"
#include "libsolver/render/view_spec.hpp"

namespace gisim::solver::render {

/// What fixes a view over a whole series: the scene's box [m] (the bodies' points, else the
/// interface's, else the fluid box), the fluid box, and the data's ranges seen in the sampled
/// frames, keyed "wall:<field>", "interface:speed", "slice:<field>".
struct SceneExtent {
  Eigen::AlignedBox3d scene, fluid_box;
  std::map<std::string, ColourRange> data_ranges;
};

/// `view` with everything automatic made explicit: the fitted camera (the scene in the band
/// between the title and the colour bars, and the fluid box too when a slice is shown), each
/// automatic colour range from `extent` widened to round numbers (from a multiple of a step of
/// 1, 2, 2.5 or 5 x 10^k, at most six steps, so the bar's labels are round; a range of zero
/// width widened by 1e-12 relative), the clip origin and slice position at the centre
/// of the scene / fluid box. The result has camera.fit == false.
ViewSpec resolve_view(const ViewSpec& view, const SceneExtent& extent);

/// The pixel (column from the left, row from the top, as in the PNG) where point p [m]
/// appears in a picture of the resolved view.
Eigen::Vector2d pixel_of(const ViewSpec& resolved, const Eigen::Vector3d& p);

/// One frame's data: each body's wall with the view's field, the interface, the fluid fields
/// (any may be absent).
struct FrameData {
  double time = 0;  ///< [s]
  std::vector<const WallView*> walls;
  const SurfaceMesh* interface = nullptr;
  const FluidFrame* fluid = nullptr;
};

/// Draws frames of one resolved view into PNGs; keeps its offscreen window between frames.
/// Needs an X display (see HeadlessDisplay).
class FrameRenderer {
 public:
  explicit FrameRenderer(const ViewSpec& resolved);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  /// Renders `data` and writes `png_path` (temporary name, then rename), view.width x
  /// view.height RGB pixels. Throws std::runtime_error when the file cannot be written.
  void render(const FrameData& data, const std::string& png_path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gisim::solver::render
