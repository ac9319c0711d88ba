#pragma once
// What a rendered picture of a run shows and from where: a view as data (a JSON file, or a
// default per example), independent of VTK. Lengths in metres, speeds in m/s, densities in
// kg/m^3, image sizes in pixels.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace gisim::solver::render {

/// A colour range; `lo == hi` (the default) means "the data's own range over all frames".
struct ColourRange {
  double lo = 0, hi = 0;
  bool automatic() const { return !(hi > lo); }
};

/// Orthographic camera. `fit` (the default): look along -`direction` at the centre of the
/// scene's bounds, the view sized to hold them (divided by `zoom`). Otherwise `position`,
/// `focal_point` and `parallel_scale` (half the view's height [m]) as given.
struct CameraSpec {
  bool fit = true;
  Eigen::Vector3d direction{0, -1, 0};  ///< unit, from the focal point towards the camera
  Eigen::Vector3d position{0, -1, 0}, focal_point{0, 0, 0};
  Eigen::Vector3d view_up{0, 0, 1};  ///< unit
  double parallel_scale = 0;         ///< [m], used when !fit
  double zoom = 1;                   ///< > 0, used when fit
};

/// Cuts the wall with a plane and keeps the half on the side -`normal` (so a normal pointing
/// to the camera opens the lumen towards it). The origin is the scene's centre unless given.
struct ClipSpec {
  bool enabled = false;
  Eigen::Vector3d normal{0, -1, 0};  ///< unit
  bool origin_at_centre = true;
  Eigen::Vector3d origin{0, 0, 0};  ///< [m]
};

/// The immersed wall (every body of the run) as a surface coloured by one field.
struct WallLayer {
  bool enabled = true;
  std::string field = "lambda";  ///< one of wall_fields()
  ColourRange range;
  double opacity = 1;  ///< (0, 1]
  /// Colours blended across the surface from each node's mean over its faces (as ParaView's
  /// Cell Data to Point Data), instead of one flat colour per tet face.
  bool smooth = true;
};

/// The fluid interface (zero level set) coloured by the fluid speed there.
struct InterfaceLayer {
  bool enabled = false;
  ColourRange speed_range;  ///< [m/s]
  double opacity = 1;       ///< (0, 1]
};

/// A plane of the fluid grid normal to `axis`, coloured by one cell field, with the wall's
/// section on it drawn as lines.
struct SliceLayer {
  bool enabled = false;
  int axis = 1;  ///< 0 x, 1 y, 2 z
  bool at_centre = true;
  double position = 0;          ///< [m] along the axis, when !at_centre
  std::string field = "speed";  ///< one of slice_fields()
  ColourRange range;
  bool wall_section = true;
};

struct ViewSpec {
  std::string name = "view";  ///< file-name safe: [A-Za-z0-9_-]+
  int width = 1200, height = 900;
  std::string title;  ///< drawn at the top; empty: none
  CameraSpec camera;
  ClipSpec clip;
  WallLayer wall;
  InterfaceLayer interface;
  SliceLayer slice;
  double scale_bar = 0;  ///< [m]; 0: a round length near a fifth of the view's width
};

/// The wall fields a view can colour by: lambda, J, fiber_stretch (cell values of the
/// structure frame) and speed (|velocity| of the nodes, m/s).
const std::vector<std::string>& wall_fields();
/// The slice fields: speed [m/s], density [kg/m^3], pressure [Pa], level_set [m].
const std::vector<std::string>& slice_fields();
/// The label of a field for a colour bar, with its unit ("fiber rest length lambda [-]").
std::string field_label(const std::string& field);

/// Reads a views file: {"views": [ {view}, ... ]} (1 to 32 views, unique names), each view
/// {"name", "size": [w, h], "title", "camera": {...}, "clip": {...}, "wall": {...},
/// "interface": {...}, "slice": {...}, "scale_bar"}; absent keys keep ViewSpec's defaults,
/// unknown keys are errors. Throws core::InputError "FILE: field 'views[i].x' = V: allowed".
std::vector<ViewSpec> read_view_file(const std::string& path);

/// The default views of a run, by what it holds: with a structure, the wall from the front
/// coloured by lambda, whole and clipped on the mid-plane (with the interface when there is
/// one); without a structure, the interface coloured by speed from an oblique view, and the
/// density on the mid-plane (y) face on.
std::vector<ViewSpec> default_views(bool has_structure, bool has_interface, bool has_fields);

}  // namespace gisim::solver::render
