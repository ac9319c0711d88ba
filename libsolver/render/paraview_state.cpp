#include "libsolver/render/paraview_state.hpp"

#include "libsolver/render/colour_maps.hpp"

#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

namespace gisim::solver::render {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// One property of a proxy: either element values or references to other proxies (an output
/// port >= 0 marks a pipeline input).
struct Property {
  std::string name;
  std::vector<std::string> elements;
  std::vector<std::pair<int, int>> proxies;  // (id, output port or -1)
  bool proxy_list = false;                   // a choice among helper proxies, as a Clip's function
};

struct Proxy {
  std::string group, type;
  int id = 0;
  std::vector<Property> properties;
  std::string children;  // raw XML after the properties, for the few proxies with custom state

  Proxy& set(const std::string& name, std::vector<std::string> values) {
    properties.push_back({name, std::move(values), {}});
    return *this;
  }
  Proxy& set(const std::string& name, const std::string& value) { return set(name, std::vector<std::string>{value}); }
  Proxy& set(const std::string& name, const char* value) { return set(name, std::string(value)); }
  Proxy& set(const std::string& name, int value) { return set(name, std::to_string(value)); }
  Proxy& set(const std::string& name, double value) { return set(name, number(value)); }
  Proxy& set(const std::string& name, const Eigen::Vector3d& v) {
    return set(name, std::vector<std::string>{number(v.x()), number(v.y()), number(v.z())});
  }
  Proxy& refer(const std::string& name, std::vector<int> ids) {
    Property p{name, {}, {}};
    for (int id : ids) p.proxies.emplace_back(id, -1);
    properties.push_back(std::move(p));
    return *this;
  }
  Proxy& choose(const std::string& name, int id) {
    properties.push_back({name, {}, {{id, -1}}, true});
    return *this;
  }
  Proxy& input(const std::string& name, int id) {
    properties.push_back({name, {}, {{id, 0}}});
    return *this;
  }
};

/// The proxies of a state and the collections that register them under names; ids are local to
/// the file (ParaView assigns its own on loading and maps these references).
class State {
 public:
  Proxy& add(const std::string& group, const std::string& type, const std::string& collection = "",
             const std::string& name = "") {
    Proxy& p = proxies_.emplace_back();
    p.group = group;
    p.type = type;
    p.id = static_cast<int>(proxies_.size());
    if (!collection.empty()) collections_[collection].emplace_back(p.id, name);
    return p;
  }
  /// Registers `helper` as ParaView registers the proxies a proxy-list property chooses from.
  void add_helper(int owner, int helper, const std::string& property) {
    collections_["pq_helper_proxies." + std::to_string(owner)].emplace_back(helper, property);
  }

  void write(std::ostream& out) const {
    out << "<?xml version=\"1.0\"?>\n<ParaView>\n  <ServerManagerState version=\"5.11.0\">\n";
    for (const Proxy& p : proxies_) {
      out << "    <Proxy group=\"" << p.group << "\" type=\"" << p.type << "\" id=\"" << p.id << "\" servers=\""
          << servers(p.group) << "\">\n";
      for (const Property& q : p.properties) {
        const std::size_t n = q.proxies.empty() ? q.elements.size() : q.proxies.size();
        out << "      <Property name=\"" << q.name << "\" id=\"" << p.id << "." << q.name << "\" number_of_elements=\""
            << n << "\">\n";
        for (std::size_t i = 0; i < q.elements.size(); ++i)
          out << "        <Element index=\"" << i << "\" value=\"" << xml_escape(q.elements[i]) << "\"/>\n";
        for (const auto& [id, port] : q.proxies) {
          out << "        <Proxy value=\"" << id << "\"";
          if (port >= 0) out << " output_port=\"" << port << "\"";
          out << "/>\n";
        }
        // Without its domain's list, ParaView swaps the chosen proxy for a fresh default one.
        if (q.proxy_list)
          out << "        <Domain name=\"proxy_list\" id=\"" << p.id << "." << q.name
              << ".proxy_list\">\n          <Proxy value=\"" << q.proxies[0].first << "\"/>\n        </Domain>\n";
        out << "      </Property>\n";
      }
      out << p.children << "    </Proxy>\n";
    }
    for (const auto& [collection, items] : collections_) {
      out << "    <ProxyCollection name=\"" << collection << "\">\n";
      for (const auto& [id, name] : items)
        out << "      <Item id=\"" << id << "\" name=\"" << xml_escape(name) << "\"/>\n";
      out << "    </ProxyCollection>\n";
    }
    out << "  </ServerManagerState>\n</ParaView>\n";
  }

 private:
  // The processes that hold a proxy of each group, as ParaView writes them (vtkPVSession flags:
  // data server 1, render server 4, client 16, summed).
  static int servers(const std::string& group) {
    if (group == "sources" || group == "filters") return 1;
    if (group == "misc" || group == "animation") return 16;
    return 21;
  }

  std::deque<Proxy> proxies_;  // a deque keeps references from add() valid
  std::map<std::string, std::vector<std::pair<int, std::string>>> collections_;
};

/// What a layer is coloured by: an array of the points or the cells, by magnitude if a vector.
struct Colouring {
  std::string array;
  bool cells = true;
};

Colouring wall_colouring(const std::string& field) {
  if (field == "speed") return {"velocity", false};
  return {field, true};
}

Colouring slice_colouring(const std::string& field) {
  if (field == "speed") return {"velocity", true};
  return {field, true};
}

enum class BarCorner { LowerLeft = 1, LowerRight = 2, UpperRight = 5 };

/// The map of `field` on `layer` (colour_maps.hpp, the one of our own pictures) fixed to
/// `range`, and its colour bar in `corner`; returns the map's id.
int add_colour_map(State& state, std::vector<int>& view_reps, const std::string& layer, const std::string& field,
                   const Colouring& c, const ColourRange& range, const std::string& title, BarCorner corner) {
  std::vector<std::string> points;
  for (const ColourStop& s : colour_map(layer, field)) {
    points.push_back(number(range.lo + s.at * (range.hi - range.lo)));
    for (double channel : s.rgb) points.push_back(number(channel));
  }
  Proxy& lut = state.add("lookup_tables", "PVLookupTable", "lookup_tables", layer + "_" + c.array + ".PVLookupTable");
  lut.set("RGBPoints", points)
      .set("ColorSpace", 0)  // RGB, as VTK's colour transfer function interpolates ours
      .set("NanColor", Eigen::Vector3d(1, 1, 0))
      .set("AutomaticRescaleRangeMode", -1)  // "Never": a time step must not change the range
      .set("ScalarRangeInitialized", 1)
      .set("VectorMode", 0);  // Magnitude
  const int lut_id = lut.id;
  Proxy& bar = state.add("representations", "ScalarBarWidgetRepresentation", "scalar_bars", layer + "_bar");
  bar.refer("LookupTable", {lut_id})
      .set("Title", title)
      .set("ComponentTitle", "")
      .set("TitleColor", Eigen::Vector3d(0, 0, 0))  // the default white text vanishes on white
      .set("LabelColor", Eigen::Vector3d(0, 0, 0))
      .set("WindowLocation", static_cast<int>(corner))
      .set("Visibility", 1)
      .set("Enabled", 1);
  view_reps.push_back(bar.id);
  return lut_id;
}

/// A surface of `input` coloured by `c` with map `lut`.
void add_coloured_surface(State& state, std::vector<int>& view_reps, const std::string& name, int input,
                          const Colouring& c, int lut, double opacity) {
  Proxy& rep = state.add("representations", "GeometryRepresentation", "representations", name);
  rep.input("Input", input)
      .set("Representation", "Surface")
      .set("ColorArrayName", {"", "", "", c.cells ? "1" : "0", c.array})
      .refer("LookupTable", {lut})
      .set("UseSeparateColorMap", 1)  // each layer keeps its own range, even for the same array
      .set("Opacity", opacity)
      .set("Visibility", 1);
  view_reps.push_back(rep.id);
}

void require_range(const ColourRange& r, const std::string& what, const ViewSpec& view) {
  if (r.automatic())
    throw std::invalid_argument("write_paraview_state: view '" + view.name + "': " + what + " range is not resolved");
}

}  // namespace

void write_paraview_state(const std::string& path, const RunSeriesFiles& files, const ViewSpec& view, double time) {
  if (view.camera.fit)
    throw std::invalid_argument("write_paraview_state: view '" + view.name + "': camera is not resolved (fit)");
  const bool wall = view.wall.enabled && !files.structure_pvd.empty();
  const bool interface = view.interface.enabled && !files.surface_pvd.empty() && !files.fields_pvd.empty();
  const bool interface_plain = view.interface.enabled && !files.surface_pvd.empty() && files.fields_pvd.empty();
  const bool slice = view.slice.enabled && !files.fields_pvd.empty();
  const bool section = slice && view.slice.wall_section && !files.structure_pvd.empty();
  if (wall) require_range(view.wall.range, "wall", view);
  if (interface) require_range(view.interface.speed_range, "interface speed", view);
  if (slice) require_range(view.slice.range, "slice", view);
  if (slice && (view.slice.axis < 0 || view.slice.axis > 2))
    throw std::invalid_argument("write_paraview_state: view '" + view.name + "': slice axis is not 0, 1 or 2");

  State state;
  std::vector<int> time_sources, reps;
  auto reader = [&](const std::string& file, const std::string& name) {
    if (file.empty()) return 0;
    Proxy& r = state.add("sources", "PVDReader", "sources", name);
    r.set("FileName", file);
    time_sources.push_back(r.id);
    return r.id;
  };
  const int structure = reader(files.structure_pvd, "structure.pvd");
  const int surface = reader(files.surface_pvd, "surface.pvd");
  const int fields = reader(files.fields_pvd, "fields.pvd");

  if (wall) {
    int shown = structure;
    if (view.clip.enabled) {
      Proxy& plane = state.add("implicit_functions", "Plane");
      plane.set("Origin", view.clip.origin).set("Normal", view.clip.normal);
      const int plane_id = plane.id;
      Proxy& clip = state.add("filters", "Clip", "sources", "wall clip");
      // Invert (ParaView's default, written to not depend on it) keeps where the plane's
      // function is negative: the side -normal, as ClipSpec asks.
      clip.input("Input", structure).choose("ClipFunction", plane_id).set("Invert", 1);
      state.add_helper(clip.id, plane_id, "ClipFunction");
      shown = clip.id;
      time_sources.push_back(clip.id);
    }
    const Colouring c = wall_colouring(view.wall.field);
    const int lut = add_colour_map(state, reps, "wall", view.wall.field, c, view.wall.range,
                                   field_label(view.wall.field), BarCorner::LowerRight);
    add_coloured_surface(state, reps, "wall", shown, c, lut, view.wall.opacity);
  }

  if (interface) {
    // The .vtp holds no fields: the fluid's cell velocity is sampled at the surface's points.
    Proxy& resample = state.add("filters", "ResampleWithDataset", "sources", "interface velocity");
    resample.input("SourceDataArrays", fields).input("DestinationMesh", surface);
    time_sources.push_back(resample.id);
    const Colouring c{"velocity", false};
    const int lut = add_colour_map(state, reps, "interface", "speed", c, view.interface.speed_range,
                                   field_label("speed"), BarCorner::UpperRight);
    add_coloured_surface(state, reps, "interface", resample.id, c, lut, view.interface.opacity);
  } else if (interface_plain) {
    Proxy& rep = state.add("representations", "GeometryRepresentation", "representations", "interface");
    rep.input("Input", surface)
        .set("Representation", "Surface")
        .set("ColorArrayName", {"", "", "", "0", ""})
        .set("DiffuseColor", Eigen::Vector3d(0.5, 0.7, 1.0))
        .set("Opacity", view.interface.opacity)
        .set("Visibility", 1);
    reps.push_back(rep.id);
  }

  if (slice) {
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    normal[view.slice.axis] = 1;
    // Only the axis coordinate places the plane; the rest puts ParaView's plane widget in view.
    Eigen::Vector3d origin = view.camera.focal_point;
    origin[view.slice.axis] = view.slice.position;
    auto cut = [&](int input, const std::string& name) {
      Proxy& plane = state.add("implicit_functions", "Plane");
      plane.set("Origin", origin).set("Normal", normal);
      const int plane_id = plane.id;
      Proxy& s = state.add("filters", "Cut", "sources", name);
      s.input("Input", input).choose("CutFunction", plane_id);
      state.add_helper(s.id, plane_id, "CutFunction");
      time_sources.push_back(s.id);
      return s.id;
    };
    const int fluid_cut = cut(fields, "slice");
    const Colouring c = slice_colouring(view.slice.field);
    const int lut = add_colour_map(state, reps, "slice", view.slice.field, c, view.slice.range,
                                   field_label(view.slice.field), BarCorner::LowerLeft);
    add_coloured_surface(state, reps, "slice", fluid_cut, c, lut, 1.0);
    if (section) {
      // The section's polygons merge into one sheet whose feature edges are the wall's outline
      // on the plane: the lines our renderer draws.
      const int wall_cut = cut(structure, "wall section");
      Proxy& rep = state.add("representations", "GeometryRepresentation", "representations", "wall section");
      rep.input("Input", wall_cut)
          .set("Representation", "Feature Edges")
          .set("ColorArrayName", {"", "", "", "0", ""})
          .set("AmbientColor", Eigen::Vector3d(0, 0, 0))
          .set("DiffuseColor", Eigen::Vector3d(0, 0, 0))
          .set("LineWidth", 2.0)
          .set("Visibility", 1);
      reps.push_back(rep.id);
    }
  }

  if (!view.title.empty()) {
    Proxy& text = state.add("sources", "TextSource", "sources", "title");
    text.set("Text", view.title);
    const int text_id = text.id;
    Proxy& rep = state.add("representations", "TextSourceRepresentation", "representations", "title");
    rep.input("Input", text_id)
        .set("Color", Eigen::Vector3d(0, 0, 0))
        .set("WindowLocation", 6)  // Upper Center
        .set("Visibility", 1);
    reps.push_back(rep.id);
  }

  const CameraSpec& cam = view.camera;
  Proxy& rv = state.add("views", "RenderView", "views", "RenderView1");
  rv.set("ViewSize", std::vector<std::string>{std::to_string(view.width), std::to_string(view.height)})
      .set("CameraParallelProjection", 1)
      .set("CameraPosition", cam.position)
      .set("CameraFocalPoint", cam.focal_point)
      .set("CameraViewUp", cam.view_up)
      .set("CameraParallelScale", cam.parallel_scale)
      .set("CenterOfRotation", cam.focal_point)
      .set("UseColorPaletteForBackground", 0)  // else the palette's background replaces ours
      .set("BackgroundColorMode", 0)
      .set("Background", Eigen::Vector3d(1, 1, 1))
      .set("OrientationAxesVisibility", 0)
      .set("ViewTime", time)
      .refer("Representations", reps);
  const int view_id = rv.id;

  // The GUI shows only views placed in a layout; preview mode holds the view at its pixel size.
  Proxy& layout = state.add("misc", "ViewLayout", "layouts", "Layout #1");
  layout.set("PreviewMode", std::vector<std::string>{std::to_string(view.width), std::to_string(view.height)});
  layout.children = "      <Layout number_of_elements=\"1\">\n        <Item direction=\"0\" fraction=\"0.5\" view=\"" +
                    std::to_string(view_id) + "\"/>\n      </Layout>\n";

  // ParaView keeps one time keeper and one animation scene per session: the loader updates them.
  Proxy& keeper = state.add("misc", "TimeKeeper", "timekeeper", "TimeKeeper1");
  keeper.set("Time", time).refer("TimeSources", time_sources).refer("Views", {view_id});
  const int keeper_id = keeper.id;
  Proxy& scene = state.add("animation", "AnimationScene", "animation", "AnimationScene1");
  scene
      .set("PlayMode", 2)  // Snap To TimeSteps
      .refer("TimeKeeper", {keeper_id})
      .refer("ViewModules", {view_id})
      .set("AnimationTime", time);

  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path + ": cannot write the ParaView state (" + tmp + ")");
    state.write(out);
    out.flush();
    if (!out) throw std::runtime_error(path + ": cannot write the ParaView state (" + tmp + ")");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot write the ParaView state (rename failed)");
  }
}

}  // namespace gisim::solver::render
