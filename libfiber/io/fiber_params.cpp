#include "libfiber/io/fiber_params.hpp"

#include "libgeom/core/json_reader.hpp"

namespace gisim::fiber {

namespace {

using core::JsonReader;

std::vector<std::string> names(JsonReader& r, const std::string& key) {
  std::vector<std::string> out = r.texts(key);
  if (out.empty()) r.fail(key, "must be a non-empty array of non-empty strings");
  return out;
}

LayerRule read_layer_rule(JsonReader r) {
  LayerRule rule;
  const std::string kind = r.choice("fiber", {"none", "circular", "longitudinal"});
  rule.kind = kind == "none" ? FiberKind::none : kind == "circular" ? FiberKind::circular : FiberKind::longitudinal;
  if (rule.kind == FiberKind::none) {
    r.finish();
    return rule;
  }
  const std::string method = r.choice("method", {"plane_projection", "guide_curves", "esophagus_axis"});
  if (method == "plane_projection") {
    rule.method = FiberMethod::plane_projection;
    if (rule.kind != FiberKind::circular) r.fail("method", "\"plane_projection\" gives circular fibers only");
  } else if (method == "guide_curves") {
    rule.method = FiberMethod::guide_curves;
    if (rule.kind != FiberKind::longitudinal) r.fail("method", "\"guide_curves\" gives longitudinal fibers only");
  } else {
    rule.method = FiberMethod::esophagus_axis;
  }
  if (rule.method != FiberMethod::esophagus_axis) rule.surfaces = names(r, "surfaces");
  r.finish();
  return rule;
}

}  // namespace

std::string to_string(FiberKind kind) {
  switch (kind) {
    case FiberKind::circular:
      return "circular";
    case FiberKind::longitudinal:
      return "longitudinal";
    case FiberKind::none:
      break;
  }
  return "none";
}

FiberParams read_fiber_params(const std::string& path) {
  const nlohmann::json j = core::load_json(path);
  JsonReader r(j, path);
  r.choice("format", {"gisim-fiber-params"});
  r.integer("version", 1, 1);
  r.text("description", "");
  FiberParams p;

  JsonReader layers = r.object("layers");
  for (auto it = layers.source().begin(); it != layers.source().end(); ++it)
    p.layers[it.key()] = read_layer_rule(layers.object(it.key()));
  if (p.layers.empty()) r.fail("layers", "must name at least one layer");

  JsonReader required = r.object("required_layers");
  for (const std::string model : {"stomach", "esophagus", "combined"}) {
    p.required_layers[model] = names(required, model);
    for (const auto& name : p.required_layers[model])
      if (!p.layers.count(name)) required.fail(model, "layer '" + name + "' has no entry in 'layers'");
  }
  required.finish();

  JsonReader act = r.object("activation");
  p.activation.band_half_width = act.number("band_half_width", core::positive("m", 1));
  p.activation.section_margin = act.number("section_margin", core::between(0, 1, "m"));
  p.activation.layers = names(act, "layers");
  for (const auto& name : p.activation.layers)
    if (!p.layers.count(name)) act.fail("layers", "layer '" + name + "' has no entry in 'layers'");
  act.finish();

  JsonReader gc = r.object("guide_curves");
  p.guide_curves.surface = gc.text("surface");
  p.guide_curves.sample_spacing = gc.number("sample_spacing", core::positive("m", 1));
  p.guide_curves.max_control_point_offset_factor =
      gc.number("max_control_point_offset_factor", core::positive("(x the widest section's outer half-width)", 10));
  p.guide_curves.max_element_distance_factor =
      gc.number("max_element_distance_factor", core::positive("(x the widest section's outer half-width)", 10));
  gc.finish();

  r.finish();
  return p;
}

}  // namespace gisim::fiber
