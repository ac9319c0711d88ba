#pragma once
// Which model a run builds (the stomach alone, the esophagus alone, or both joined at the
// cardia) and where the esophagus meets the stomach: plain geometry, no CAD, so the readers of
// the model's files (planes.json) need no Gmsh or OpenCASCADE.

#include <Eigen/Core>
#include <string>

#include "libgeom/stomach/geometry_params.hpp"
#include "libgeom/stomach/stomach_layout.hpp"

namespace gisim::geom {

enum class ModelKind { stomach, esophagus, combined };
ModelKind model_kind_from_string(const std::string& name);  // "stomach" | "esophagus" | "combined"
std::string to_string(ModelKind kind);

/// The esophagus tube's frame: it starts on the cavity wall at the cardia and runs upward.
struct EsophagusFrame {
  Eigen::Vector3d origin;     // junction point on the cavity wall (the cardia) [m]
  Eigen::Vector3d direction;  // unit axis, away from the stomach
  double outer_radius = 0;    // [m]
};
EsophagusFrame esophagus_frame(const StomachLayout& layout, const EsophagusParams& params);

}  // namespace gisim::geom
