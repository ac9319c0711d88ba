#include "libsolver/render/view_spec.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <set>

#include "libgeom/core/json_reader.hpp"

namespace gisim::solver::render {
namespace {

using core::JsonReader;

ColourRange read_range(JsonReader& r, const std::string& key, const std::string& unit) {
  if (!r.has(key)) return {};
  const auto v = r.numbers(key, 2, core::Range{-1e30, 1e30, unit});
  if (!(v[1] > v[0])) r.fail(key, "[low, high] with low < high (" + unit + "), or leave it out for the data's range");
  return {v[0], v[1]};
}

double read_opacity(JsonReader& r, double fallback) {
  return r.number("opacity", fallback, core::Range{0, 1, "", true});
}

int read_axis(JsonReader& r, const std::string& key, int fallback) {
  static const std::vector<std::string> axes = {"x", "y", "z"};
  const std::string a = r.choice(key, axes[std::size_t(fallback)], axes);
  return int(std::find(axes.begin(), axes.end(), a) - axes.begin());
}

void read_camera(JsonReader r, CameraSpec& c) {
  const bool explicit_pose = r.has("position") || r.has("focal_point") || r.has("parallel_scale");
  if (explicit_pose) {
    if (r.has("direction") || r.has("zoom"))
      r.fail("direction",
             "either direction (and zoom), fitted to the scene, or position, focal_point and "
             "parallel_scale, not both");
    c.fit = false;
    c.position = r.vector3("position", core::between(-1e3, 1e3, "m"));
    c.focal_point = r.vector3("focal_point", core::between(-1e3, 1e3, "m"));
    c.parallel_scale = r.number("parallel_scale", core::positive("m", 1e3));
    if ((c.position - c.focal_point).norm() < 1e-9) r.fail("position", "a point away from focal_point");
  } else {
    if (r.has("direction")) c.direction = r.direction("direction");
    c.zoom = r.number("zoom", 1.0, core::Range{0.01, 100, ""});
  }
  if (r.has("view_up")) c.view_up = r.direction("view_up");
  const Eigen::Vector3d look = c.fit ? c.direction : Eigen::Vector3d((c.position - c.focal_point).normalized());
  if (look.cross(c.view_up).norm() < 1e-3) r.fail("view_up", "a direction not parallel to the viewing direction");
  r.finish();
}

// A place given as "centre" or as coordinates: true when `key` is absent or "centre" (marked
// read), false when the caller is to read the coordinates; any other string is refused.
bool is_centre(JsonReader& r, const std::string& key, const std::string& allowed) {
  if (!r.has(key)) return true;
  const auto& v = r.source().at(key);
  if (!v.is_string()) return false;
  if (v.get<std::string>() != "centre") r.fail(key, allowed);
  r.value(key);
  return true;
}

void read_clip(JsonReader r, ClipSpec& c) {
  c.enabled = r.boolean("enabled", true);
  if (r.has("normal")) c.normal = r.direction("normal");
  if (!is_centre(r, "origin", "\"centre\" (of the scene) or [x, y, z] in m")) {
    c.origin_at_centre = false;
    c.origin = r.vector3("origin", core::between(-1e3, 1e3, "m"));
  }
  r.finish();
}

void read_slice(JsonReader r, SliceLayer& s) {
  s.enabled = r.boolean("enabled", true);
  s.axis = read_axis(r, "axis", s.axis);
  if (!is_centre(r, "position", "\"centre\" (of the fluid box) or a coordinate in m")) {
    s.at_centre = false;
    s.position = r.number("position", core::between(-1e3, 1e3, "m"));
  }
  s.field = r.choice("field", s.field, slice_fields());
  s.range = read_range(r, "range", s.field == "speed" ? "m/s" : s.field == "density" ? "kg/m^3" : "SI");
  s.wall_section = r.boolean("wall_section", s.wall_section);
  r.finish();
}

ViewSpec read_view(JsonReader r) {
  ViewSpec v;
  v.name = r.text("name");
  if (v.name.size() > 64 || !std::all_of(v.name.begin(), v.name.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
      }))
    r.fail("name", "1 to 64 characters of A-Z, a-z, 0-9, _ and - (it names the PNG files)");
  if (r.has("size")) {
    const auto s = r.numbers("size", 2, core::between(64, 4096, "pixels"));
    if (s[0] != std::floor(s[0]) || s[1] != std::floor(s[1]) || int(s[0]) % 2 || int(s[1]) % 2)
      r.fail("size", "two even whole numbers of pixels in [64, 4096] (MP4 needs even sizes)");
    v.width = int(s[0]);
    v.height = int(s[1]);
  }
  v.title = r.text("title", "");
  if (r.has("camera")) read_camera(r.object("camera"), v.camera);
  if (r.has("clip")) read_clip(r.object("clip"), v.clip);
  if (r.has("wall")) {
    JsonReader w = r.object("wall");
    v.wall.enabled = w.boolean("enabled", true);
    v.wall.field = w.choice("field", v.wall.field, wall_fields());
    v.wall.range = read_range(w, "range", v.wall.field == "speed" ? "m/s" : "-");
    v.wall.opacity = read_opacity(w, v.wall.opacity);
    v.wall.smooth = w.boolean("smooth", v.wall.smooth);
    w.finish();
  }
  if (r.has("interface")) {
    JsonReader i = r.object("interface");
    v.interface.enabled = i.boolean("enabled", true);
    v.interface.speed_range = read_range(i, "speed_range", "m/s");
    v.interface.opacity = read_opacity(i, v.interface.opacity);
    i.finish();
  }
  if (r.has("slice")) read_slice(r.object("slice"), v.slice);
  v.scale_bar = r.number("scale_bar", 0.0, core::between(0, 10, "m"));
  r.finish();
  return v;
}

}  // namespace

const std::vector<std::string>& wall_fields() {
  static const std::vector<std::string> fields = {"lambda", "J", "fiber_stretch", "speed"};
  return fields;
}

const std::vector<std::string>& slice_fields() {
  static const std::vector<std::string> fields = {"speed", "density", "pressure", "level_set"};
  return fields;
}

std::string field_label(const std::string& field) {
  if (field == "lambda") return "fiber rest length lambda [-]";
  if (field == "J") return "volume ratio J = det F [-]";
  if (field == "fiber_stretch") return "fiber stretch [-]";
  if (field == "speed") return "speed [m/s]";
  if (field == "density") return "density [kg/m^3]";
  if (field == "pressure") return "pressure [Pa]";
  if (field == "level_set") return "level set [m]";
  return field;
}

std::vector<ViewSpec> read_view_file(const std::string& path) {
  const nlohmann::json root = core::load_json(path);
  if (!root.is_object()) throw core::InputError(core::field_message(path, "", root, "an object {\"views\": [...]}"));
  JsonReader r(root, path);
  std::vector<ViewSpec> views;
  for (JsonReader& v : r.objects("views", 1, 32)) views.push_back(read_view(v));
  r.finish();
  std::set<std::string> names;
  for (std::size_t i = 0; i < views.size(); ++i)
    if (!names.insert(views[i].name).second)
      throw core::InputError(core::field_message(path, "views[" + std::to_string(i) + "].name", views[i].name,
                                                 "a name no other view has"));
  return views;
}

std::vector<ViewSpec> default_views(bool has_structure, bool has_interface, bool has_fields) {
  std::vector<ViewSpec> views;
  if (has_structure) {
    ViewSpec whole;
    whole.name = "wall";
    whole.title = "Wall coloured by the fiber rest length";
    whole.wall.range = {0.5, 1.0};
    views.push_back(whole);
    ViewSpec open = whole;
    open.name = "wall_clipped";
    open.title = "Wall clipped on the mid-plane";
    open.clip.enabled = true;
    open.interface.enabled = has_interface;
    views.push_back(open);
  } else {
    if (has_interface) {
      ViewSpec surface;
      surface.name = "interface";
      surface.title = "Fluid interface coloured by the speed there";
      surface.wall.enabled = false;
      surface.interface.enabled = true;
      surface.camera.direction = Eigen::Vector3d(1, -2, 0.8).normalized();
      views.push_back(surface);
    }
    if (has_fields) {
      ViewSpec slice;
      slice.name = "midplane_density";
      slice.title = "Density on the mid-plane";
      slice.wall.enabled = false;
      slice.slice.enabled = true;
      slice.slice.field = "density";
      slice.slice.wall_section = false;
      views.push_back(slice);
    }
  }
  return views;
}

}  // namespace gisim::solver::render
