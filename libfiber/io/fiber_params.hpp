#pragma once
// The fiber-assign parameter file (format "gisim-fiber-params", version 1; default
// data/fibers.json): which method gives each layer its fibers, which layers each model must
// have, the activation bands and the guide-curve settings. Lengths in metres.

#include <map>
#include <string>
#include <vector>

namespace gisim::fiber {

/// 0 = matrix only, 1 = circular, 2 = longitudinal: the values of the "fiber_kind" cell field.
enum class FiberKind : int { none = 0, circular = 1, longitudinal = 2 };

/// How a layer gets its fibers.
enum class FiberMethod {
  none,              // matrix only
  plane_projection,  // circular: surface tangent of the nearest boundary face, in the section plane
  guide_curves,      // longitudinal: distance-weighted tangents of the two nearest guide curves
  esophagus_axis     // circular or longitudinal about the straight esophagus axis
};

struct LayerRule {
  FiberKind kind = FiberKind::none;
  FiberMethod method = FiberMethod::none;
  /// Mesh surfaces whose faces are the layer's boundary faces (plane_projection: the faces
  /// searched for the nearest one; guide_curves: the faces giving the local wall normal).
  std::vector<std::string> surfaces;
};

struct ActivationParams {
  double band_half_width = 0.0;     // an element belongs to a plane when |distance| <= this [m]
  double section_margin = 0.0;      // ... and it lies within the plane's ellipse grown by this [m]
  std::vector<std::string> layers;  // layers the planes activate
};

/// The distance limits are factors of the model's size (guide_curve_limits), so that they hold a small and a
/// distended stomach alike.
struct GuideCurveParams {
  std::string surface;          // mesh surface the control points are projected onto
  double sample_spacing = 0.0;  // arc-length spacing of the tangent samples [m]
  /// explicit control points: farthest allowed from the surface, over the widest section's outer half-width
  double max_control_point_offset_factor = 0.0;
  /// farthest allowed LM element centroid from its nearest curve, over the widest section's outer half-width
  double max_element_distance_factor = 0.0;
};

struct FiberParams {
  std::map<std::string, LayerRule> layers;                          // by mesh region name
  std::map<std::string, std::vector<std::string>> required_layers;  // by planes-file model
  ActivationParams activation;
  GuideCurveParams guide_curves;
};

/// Reads and validates a parameter file; unknown keys, unknown methods, a method that does not
/// give the stated kind, or missing surfaces for a method that needs them are errors.
/// Throws core::InputError "PATH: field 'a.b' = VALUE: what is allowed".
FiberParams read_fiber_params(const std::string& path);

/// "none", "circular", "longitudinal".
std::string to_string(FiberKind kind);

}  // namespace gisim::fiber
