#include "libgeom/stomach/model_kind.hpp"

#include <cmath>
#include <stdexcept>

namespace gisim::geom {

ModelKind model_kind_from_string(const std::string& name) {
  if (name == "stomach") return ModelKind::stomach;
  if (name == "esophagus") return ModelKind::esophagus;
  if (name == "combined") return ModelKind::combined;
  throw std::invalid_argument("model '" + name + "' is not one of: stomach, esophagus, combined");
}

std::string to_string(ModelKind kind) {
  switch (kind) {
    case ModelKind::stomach:
      return "stomach";
    case ModelKind::esophagus:
      return "esophagus";
    case ModelKind::combined:
      return "combined";
  }
  return "?";
}

EsophagusFrame esophagus_frame(const StomachLayout& layout, const EsophagusParams& params) {
  EsophagusFrame f;
  f.origin = layout.dome_point(params.junction_angle);
  const Eigen::Vector3d lesser = -layout.plane(1).major_axis;
  const Eigen::Vector3d horizontal = Eigen::Vector3d(lesser.x() >= 0 ? 1.0 : -1.0, 0, 0);
  f.direction =
      std::cos(params.axis_elevation) * horizontal + std::sin(params.axis_elevation) * Eigen::Vector3d::UnitZ();
  f.outer_radius = params.lumen_radius;
  for (const auto& l : params.layers) f.outer_radius += l.thickness;
  return f;
}

}  // namespace gisim::geom
