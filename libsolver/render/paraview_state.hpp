#pragma once
// A ParaView 5.11 state file (.pvsm) of a run: the picture our own renderer draws for a view,
// reopened in ParaView (File > Load State) on the run's .pvd series, to be explored further.
// Only the properties that differ from ParaView's defaults are written; ParaView fills the rest.
#include <string>

#include "libsolver/render/view_spec.hpp"

namespace gisim::solver::render {

/// The series of one run a state file opens; absolute paths, empty when the run has none.
struct RunSeriesFiles {
  std::string structure_pvd;  ///< <run>/structure.pvd: .vtu frames of the wall (tets)
  std::string surface_pvd;    ///< <run>/surface.pvd: .vtp frames of the zero level set
  std::string fields_pvd;     ///< <run>/fields.pvd: .vti frames of the fluid's cell fields
};

/// Writes a ParaView 5.11 state (.pvsm) to `path` (temporary name, then rename) that opens
/// `files` with `view` at time `time` [s]. `view` must be resolved: camera.fit == false with
/// position, focal_point, view_up, parallel_scale set; every ColourRange set (lo < hi); the clip
/// origin set. Throws std::runtime_error naming the path when it cannot write, and
/// std::invalid_argument when a layer it draws is not resolved (camera fit, automatic range, slice
/// axis outside 0..2); nothing is written then.
///
/// The state holds one PVDReader per present series and, for each enabled layer whose series is
/// present:
/// - wall: the structure (through a plane Clip at clip.origin keeping the side -clip.normal when
///   clip.enabled) as a surface coloured by the cell array wall.field, or by the point array
///   "velocity" by magnitude for "speed", over wall.range, at wall.opacity;
/// - interface: the zero level set with the fields' "velocity" resampled onto its points
///   (ResampleWithDataset), coloured by magnitude over interface.speed_range, at
///   interface.opacity (a run without fields: the surface in a plain light blue);
/// - slice: a Slice of the fields normal to axis slice.axis at slice.position [m], coloured by the
///   cell array of slice.field ("speed": |velocity|) over slice.range; with slice.wall_section,
///   the outline of the structure's Slice on the same plane in black.
/// Every coloured layer has its own colour map, that of our own pictures (colour_maps.hpp),
/// fixed to its range (never rescaled by ParaView), and a colour bar titled field_label(field). The render view is
/// view.width x view.height pixels (its layout previews that size), white, orthographic, with the
/// camera of `view` in metres, view.title as text at the top, no orientation axes; the animation
/// scene, time keeper and view are at `time`, snapping to the series' time steps.
/// view.scale_bar is not drawn.
void write_paraview_state(const std::string& path, const RunSeriesFiles& files, const ViewSpec& view, double time);

}  // namespace gisim::solver::render
