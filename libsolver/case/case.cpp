#include "libsolver/case/case.hpp"

#include "libsolver/structure/structure_mesh.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace gisim::solver {

namespace {

using nlohmann::json;

std::string brief(const json& v) {
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

// A JSON object being read: remembers which keys were consumed so that leftovers
// (unknown keys) are reported.
class Reader {
 public:
  Reader(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {
    if (!j_.is_object()) fail(path_, j_, "must be a JSON object");
  }
  [[noreturn]] void fail(const std::string& field, const json& value, const std::string& problem) const {
    throw CaseError(file_ + ": " + field + " = " + brief(value) + ": " + problem);
  }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) const { return j_.contains(key); }
  const json& raw(const std::string& key) {
    used_.insert(key);
    return j_.at(key);
  }
  Reader object(const std::string& key) {
    static const json empty = json::object();
    if (!has(key)) return Reader(empty, field(key), file_);
    return Reader(raw(key), field(key), file_);
  }
  double number(const std::string& key, double fallback, double lo, double hi, bool lo_open = false) {
    if (!has(key)) return fallback;
    const json& v = raw(key);
    if (!v.is_number()) fail(field(key), v, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi || (lo_open && x == lo)) {
      std::ostringstream allowed;
      allowed << "allowed " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
      fail(field(key), v, allowed.str());
    }
    return x;
  }
  double required_number(const std::string& key, double lo, double hi, bool lo_open = false) {
    if (!has(key)) fail(field(key), json(nullptr), "is required");
    return number(key, 0, lo, hi, lo_open);
  }
  long integer(const std::string& key, long fallback, long lo, long hi) {
    if (!has(key)) return fallback;
    const json& v = raw(key);
    if (!v.is_number_integer()) fail(field(key), v, "must be an integer");
    const long x = v.get<long>();
    if (x < lo || x > hi) fail(field(key), v, "allowed [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
  }
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback, bool required = false) {
    if (!has(key)) {
      if (required) fail(field(key), json(nullptr), "is required (3 numbers)");
      return fallback;
    }
    const json& v = raw(key);
    if (!v.is_array() || v.size() != 3) fail(field(key), v, "must be an array of 3 numbers");
    Eigen::Vector3d out;
    for (int d = 0; d < 3; ++d) {
      if (!v[d].is_number() || !std::isfinite(v[d].get<double>())) fail(field(key), v, "must be an array of 3 finite numbers");
      out[d] = v[d].get<double>();
    }
    return out;
  }
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed,
                     bool required = false) {
    if (!has(key)) {
      if (required) fail(field(key), json(nullptr), "is required");
      return fallback;
    }
    const json& v = raw(key);
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    if (!v.is_string()) fail(field(key), v, "must be a string, one of: " + list);
    for (const auto& a : allowed)
      if (v.get<std::string>() == a) return a;
    fail(field(key), v, "allowed: " + list);
  }
  std::string text(const std::string& key, const std::string& fallback, bool required = false) {
    if (!has(key)) {
      if (required) fail(field(key), json(nullptr), "is required (a string)");
      return fallback;
    }
    const json& v = raw(key);
    if (!v.is_string() || v.get<std::string>().empty()) fail(field(key), v, "must be a non-empty string");
    return v.get<std::string>();
  }
  /// Reports the first key that was never read.
  void finish(const std::vector<std::string>& known) const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!used_.count(it.key())) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(field(it.key()), it.value(), "unknown key; allowed keys here: " + list);
      }
  }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

 private:
  const json& j_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> used_;
};

const double kHuge = 1e300;

Shape parse_shape(const json& j, const std::string& path, const std::string& file) {
  Reader r(j, path, file);
  Shape s;
  const std::string type = r.choice("type", "", {"half_space", "sphere", "box", "capsule", "union", "difference"}, true);
  if (type == "half_space") {
    s.type = Shape::Type::HalfSpace;
    s.point = r.vec3("point", Eigen::Vector3d::Zero(), true);
    const Eigen::Vector3d n = r.vec3("normal", Eigen::Vector3d::Zero(), true);
    if (n.norm() == 0) r.fail(r.field("normal"), json::array({n[0], n[1], n[2]}), "must be non-zero");
    s.normal = n.normalized();
    s.amplitude = r.number("amplitude", 0, -kHuge, kHuge);
    s.wavenumber = r.vec3("wavenumber", Eigen::Vector3d::Zero());
    r.finish({"type", "point", "normal", "amplitude", "wavenumber"});
  } else if (type == "sphere") {
    s.type = Shape::Type::Sphere;
    s.point = r.vec3("center", Eigen::Vector3d::Zero(), true);
    s.radius = r.required_number("radius", 0, kHuge, true);
    r.finish({"type", "center", "radius"});
  } else if (type == "box") {
    s.type = Shape::Type::Box;
    s.point = r.vec3("lower", Eigen::Vector3d::Zero(), true);
    s.point2 = r.vec3("upper", Eigen::Vector3d::Zero(), true);
    if ((s.point2 - s.point).minCoeff() <= 0) r.fail(r.field("upper"), j.at("upper"), "must exceed lower in every component");
    r.finish({"type", "lower", "upper"});
  } else if (type == "capsule") {
    s.type = Shape::Type::Capsule;
    s.point = r.vec3("a", Eigen::Vector3d::Zero(), true);
    s.point2 = r.vec3("b", Eigen::Vector3d::Zero(), true);
    s.radius = r.required_number("radius", 0, kHuge, true);
    r.finish({"type", "a", "b", "radius"});
  } else {
    s.type = type == "union" ? Shape::Type::Union : Shape::Type::Difference;
    if (!r.has("of")) r.fail(r.field("of"), json(nullptr), "is required (array of shapes)");
    const json& of = r.raw("of");
    if (!of.is_array() || of.size() < (type == "union" ? 1u : 2u))
      r.fail(r.field("of"), of, type == "union" ? "must be an array of >= 1 shapes" : "must be an array of >= 2 shapes (first minus the rest)");
    for (std::size_t i = 0; i < of.size(); ++i) s.children.push_back(parse_shape(of[i], r.field("of") + "[" + std::to_string(i) + "]", file));
    r.finish({"type", "of"});
  }
  return s;
}

json shape_json(const Shape& s) {
  auto v = [](const Eigen::Vector3d& x) { return json::array({x[0], x[1], x[2]}); };
  switch (s.type) {
    case Shape::Type::HalfSpace:
      return {{"type", "half_space"}, {"point", v(s.point)}, {"normal", v(s.normal)}, {"amplitude", s.amplitude}, {"wavenumber", v(s.wavenumber)}};
    case Shape::Type::Sphere: return {{"type", "sphere"}, {"center", v(s.point)}, {"radius", s.radius}};
    case Shape::Type::Box: return {{"type", "box"}, {"lower", v(s.point)}, {"upper", v(s.point2)}};
    case Shape::Type::Capsule: return {{"type", "capsule"}, {"a", v(s.point)}, {"b", v(s.point2)}, {"radius", s.radius}};
    case Shape::Type::Union:
    case Shape::Type::Difference: {
      json of = json::array();
      for (const Shape& c : s.children) of.push_back(shape_json(c));
      return {{"type", s.type == Shape::Type::Union ? "union" : "difference"}, {"of", of}};
    }
  }
  return {};
}

// A path in a case file is relative to the case file's folder.
std::string resolve_path(const std::string& case_file, const std::string& p) {
  const std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  return (std::filesystem::path(case_file).parent_path() / path).lexically_normal().string();
}

StructureSettings parse_structure(Reader& st, const std::string& source) {
  StructureSettings s;
  s.mesh = resolve_path(source, st.text("mesh", "", true));
  if (!std::filesystem::is_regular_file(s.mesh))
    st.fail(st.field("mesh"), json(s.mesh), "no such file (paths are relative to the case file's folder)");
  // Materials and activation: a file name (relative to the case) or the block itself.
  auto file_or_block = [&](const std::string& key, auto parse_block, auto load_file) {
    const json& v = st.raw(key);
    try {
      if (v.is_string()) return load_file(resolve_path(source, v.get<std::string>()));
      if (v.is_object()) return parse_block(v, source + ": " + st.field(key));
    } catch (const std::exception& e) {
      throw CaseError(e.what());
    }
    st.fail(st.field(key), v, "must be a file name or an object");
  };
  if (st.has("materials"))
    s.materials = file_or_block("materials", parse_material_table, load_material_table);
  if (st.has("activation"))
    s.activation = file_or_block("activation", ActivationSchedule::from_json, ActivationSchedule::load);
  Reader cp = st.object("coupling");
  s.coupling.kernel = parse_delta_kernel(cp.choice("kernel", "IB_4", {"IB_4", "IB_3", "BSPLINE_3"}));
  s.coupling.point_density = cp.number("point_density", 2.0, 0.5, 10);
  s.coupling.mass = cp.choice("mass", "consistent", {"consistent", "lumped"}) == "lumped" ? MassKind::Lumped : MassKind::Consistent;
  cp.finish({"kernel", "point_density", "mass"});
  s.cfl = st.number("cfl", 0.5, 0, 1, true);
  s.cavity_layers = {"CM"};
  if (st.has("cavity_layers")) {
    const json& v = st.raw("cavity_layers");
    if (!v.is_array()) st.fail(st.field("cavity_layers"), v, "must be an array of layer names ([] for none)");
    s.cavity_layers.clear();
    for (const auto& name : v) {
      if (!name.is_string() || name.get<std::string>().empty()) st.fail(st.field("cavity_layers"), v, "must be an array of layer names");
      s.cavity_layers.push_back(name.get<std::string>());
    }
  }
  if (st.has("sections")) {
    s.sections = resolve_path(source, st.text("sections", ""));
    if (!std::filesystem::is_regular_file(s.sections))
      st.fail(st.field("sections"), json(s.sections), "no such file (a stomach-geom planes.json, relative to the case file's folder)");
  }
  st.finish({"mesh", "materials", "activation", "coupling", "cfl", "cavity_layers", "sections"});
  return s;
}

const char* kFaceNames[3][2] = {{"x_low", "x_high"}, {"y_low", "y_high"}, {"z_low", "z_high"}};

}  // namespace

Case parse_case(const json& j, const std::string& source) {
  Case c;
  c.source = source;
  Reader root(j, "", source);
  FlowParameters& f = c.flow;

  // The structure first: a grid may be sized around it.
  if (root.has("structure")) {
    Reader st = root.object("structure");
    c.structure = parse_structure(st, source);
  }

  Reader grid = root.object("grid");
  if (grid.has("spacing")) {
    // A box of cubic cells around the structure: its bounds plus the margin, rounded out to
    // whole cells (so the structure stays clear of the walls the delta kernel must not reach).
    const double h = grid.required_number("spacing", 0, 1, true);
    const double margin = grid.required_number("margin", 0, 10);
    if (!c.structure) grid.fail(grid.field("spacing"), j["grid"]["spacing"], "sizes the grid around the structure: needs a \"structure\" block");
    if (margin < 3 * h)
      grid.fail(grid.field("margin"), j["grid"]["margin"], "must be at least 3 cells (3 * spacing): the delta kernel reaches 2 cells");
    StructureMesh mesh;
    try {
      mesh = read_structure_vtu(c.structure->mesh);
    } catch (const std::runtime_error& e) {
      throw CaseError(e.what());
    }
    const Eigen::Vector3d lo = mesh.mesh.nodes.colwise().minCoeff().transpose(), hi = mesh.mesh.nodes.colwise().maxCoeff().transpose();
    for (int d = 0; d < 3; ++d) {
      const double lower = h * std::floor((lo[d] - margin) / h), upper = h * std::ceil((hi[d] + margin) / h);
      f.grid.n[d] = int(std::lround((upper - lower) / h));
      f.grid.lower[d] = lower;
      if (f.grid.n[d] > 4096) grid.fail(grid.field("spacing"), j["grid"]["spacing"], "gives more than 4096 cells along an axis");
    }
    f.grid.h = h;
    grid.finish({"spacing", "margin"});
  } else {
    if (!grid.has("cells")) grid.fail(grid.field("cells"), json(nullptr), "is required (3 positive integers)");
    const json& cells = grid.raw("cells");
    if (!cells.is_array() || cells.size() != 3) grid.fail(grid.field("cells"), cells, "must be an array of 3 integers");
    for (int d = 0; d < 3; ++d) {
      if (!cells[d].is_number_integer() || cells[d].get<long>() < 1 || cells[d].get<long>() > 4096)
        grid.fail(grid.field("cells"), cells, "each entry must be an integer in [1, 4096]");
      f.grid.n[d] = cells[d].get<int>();
    }
    const Eigen::Vector3d lower = grid.vec3("lower", Eigen::Vector3d::Zero(), true), upper = grid.vec3("upper", Eigen::Vector3d::Zero(), true);
    std::array<double, 3> h{};
    for (int d = 0; d < 3; ++d) {
      if (upper[d] <= lower[d]) grid.fail(grid.field("upper"), j["grid"]["upper"], "must exceed grid.lower in every component");
      h[d] = (upper[d] - lower[d]) / f.grid.n[d];
      f.grid.lower[d] = lower[d];
    }
    if (std::abs(h[1] - h[0]) > 1e-9 * h[0] || std::abs(h[2] - h[0]) > 1e-9 * h[0])
      grid.fail(grid.field("upper"), j["grid"]["upper"],
                "cells must be cubes: (upper - lower) / cells must be equal in x, y, z (got " + std::to_string(h[0]) + ", " +
                    std::to_string(h[1]) + ", " + std::to_string(h[2]) + " m)");
    f.grid.h = h[0];
    grid.finish({"cells", "lower", "upper"});
  }

  Reader fluids = root.object("fluids");
  const char* phase_names[2] = {"inside", "outside"};
  for (int p = 0; p < 2; ++p) {
    if (!fluids.has(phase_names[p])) fluids.fail(fluids.field(phase_names[p]), json(nullptr), "is required ({density, viscosity})");
    Reader ph = fluids.object(phase_names[p]);
    f.fluids[p].density = ph.required_number("density", 0, 1e5, true);
    f.fluids[p].viscosity = ph.required_number("viscosity", 0, 1e6);
    ph.finish({"density", "viscosity"});
  }
  fluids.finish({"inside", "outside"});
  const double ratio = std::max(f.fluids[0].density, f.fluids[1].density) / std::min(f.fluids[0].density, f.fluids[1].density);
  if (ratio > 1000 * (1 + 1e-12))
    fluids.fail(fluids.field("inside.density"), j["fluids"]["inside"]["density"], "density ratio " + std::to_string(ratio) + " exceeds the supported 1000");

  f.gravity = root.vec3("gravity", Eigen::Vector3d(0, 0, -9.81));

  Reader initial = root.object("initial");
  if (!initial.has("shape")) initial.fail(initial.field("shape"), json(nullptr), "is required (the inside phase)");
  c.shape = parse_shape(initial.raw("shape"), initial.field("shape"), source);
  c.initial_velocity = initial.vec3("velocity", Eigen::Vector3d::Zero());
  initial.finish({"shape", "velocity"});

  Reader bcs = root.object("boundaries");
  bool any_inflow = false, any_outflow = false;
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s) {
      Reader b = bcs.object(kFaceNames[d][s]);
      const std::string type = b.choice("type", "no_slip", {"no_slip", "free_slip", "periodic", "inflow", "outflow"});
      BoundaryFace& face = f.boundaries.side[d][s];
      if (type == "no_slip") face.kind = BoundaryKind::NoSlip;
      if (type == "free_slip") face.kind = BoundaryKind::FreeSlip;
      if (type == "periodic") face.kind = BoundaryKind::Periodic;
      if (type == "outflow") face.kind = BoundaryKind::Outflow, any_outflow = true;
      if (type == "inflow") {
        face.kind = BoundaryKind::Inflow;
        any_inflow = true;
        const Eigen::Vector3d v = b.vec3("velocity", Eigen::Vector3d::Zero(), true);
        face.velocity = {v[0], v[1], v[2]};
        b.finish({"type", "velocity"});
      } else {
        b.finish({"type"});
      }
    }
  for (int d = 0; d < 3; ++d)
    if ((f.boundaries.side[d][0].kind == BoundaryKind::Periodic) != (f.boundaries.side[d][1].kind == BoundaryKind::Periodic))
      bcs.fail(bcs.field(kFaceNames[d][0]) + ".type", json(to_string(f.boundaries.side[d][0].kind)),
               std::string("periodic must be set on both ") + kFaceNames[d][0] + " and " + kFaceNames[d][1]);
  if (any_inflow && !any_outflow)
    bcs.fail(bcs.path(), json("inflow without outflow"), "an inflow face needs at least one outflow face to carry the flux");
  bcs.finish({"x_low", "x_high", "y_low", "y_high", "z_low", "z_high"});

  Reader time = root.object("time");
  c.end_time = time.required_number("end", 0, 1e9, true);
  f.cfl = time.number("cfl", 0.5, 0, 1.0, true);
  f.dt_max = time.number("dt_max", c.end_time / 10, 0, 1e9, true);
  c.max_steps = time.integer("max_steps", 0, 0, 1000000000L);
  time.finish({"end", "cfl", "dt_max", "max_steps"});

  Reader ls = root.object("level_set");
  f.reinit_interval = int(ls.integer("reinit_interval", 10, 0, 1000000));
  f.interface_half_width_cells = ls.number("interface_half_width_cells", 1.5, 0.5, 10);
  ls.finish({"reinit_interval", "interface_half_width_cells"});

  Reader pr = root.object("pressure");
  f.poisson_tolerance = pr.number("tolerance", 1e-9, 1e-14, 1e-2);
  f.poisson_max_iterations = int(pr.integer("max_iterations", 200, 1, 100000));
  pr.finish({"tolerance", "max_iterations"});

  Reader out = root.object("output");
  c.output.interval = out.number("interval", 0, 0, 1e9);
  c.output.checkpoint_steps = out.integer("checkpoint_steps", 0, 0, 1000000000L);
  c.output.checkpoint_seconds = out.number("checkpoint_seconds", 0, 0, 1e9);
  if (out.has("png_slice")) {
    Reader png = out.object("png_slice");
    c.output.png_slice = true;
    const std::string axis = png.choice("axis", "y", {"x", "y", "z"});
    c.output.png_axis = axis[0] - 'x';
    const int a = c.output.png_axis;
    const double lo = f.grid.lower[a], hi = lo + f.grid.h * f.grid.n[a];
    c.output.png_position = png.number("position", 0.5 * (lo + hi), lo, hi);
    const std::string field = png.choice("field", "density", {"density", "speed", "pressure", "level_set"});
    c.output.png_field = field == "density" ? SliceField::Density
                         : field == "speed" ? SliceField::Speed
                         : field == "pressure" ? SliceField::Pressure
                                               : SliceField::LevelSet;
    png.finish({"axis", "position", "field"});
  }
  if (out.has("midplane")) {
    Reader mp = out.object("midplane");
    c.output.midplane = true;
    c.output.midplane_axis = mp.choice("axis", "y", {"x", "y", "z"})[0] - 'x';
    const int a = c.output.midplane_axis;
    const double lo = f.grid.lower[a], hi = lo + f.grid.h * f.grid.n[a];
    c.output.midplane_position = mp.number("position", 0.5 * (lo + hi), lo, hi * (1 - 1e-12) + lo * 1e-12);
    mp.finish({"axis", "position"});
  }
  out.finish({"interval", "checkpoint_steps", "checkpoint_seconds", "png_slice", "midplane"});

  Reader lim = root.object("limits");
  f.max_velocity = lim.number("max_velocity", 100, 0, 1e8, true);
  lim.finish({"max_velocity"});

  root.finish({"grid", "fluids", "gravity", "initial", "boundaries", "time", "level_set", "pressure", "output", "limits", "structure"});
  return c;
}

Case load_case(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CaseError(path + ": cannot open the case file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw CaseError(path + ": invalid JSON: " + e.what());
  }
  return parse_case(j, path);
}

json to_json(const Case& c) {
  const FlowParameters& f = c.flow;
  auto v = [](const Eigen::Vector3d& x) { return json::array({x[0], x[1], x[2]}); };
  json j;
  Eigen::Vector3d lower(f.grid.lower[0], f.grid.lower[1], f.grid.lower[2]);
  Eigen::Vector3d upper = lower + f.grid.h * Eigen::Vector3d(f.grid.n[0], f.grid.n[1], f.grid.n[2]);
  j["grid"] = {{"cells", {f.grid.n[0], f.grid.n[1], f.grid.n[2]}}, {"lower", v(lower)}, {"upper", v(upper)}};
  j["fluids"]["inside"] = {{"density", f.fluids[0].density}, {"viscosity", f.fluids[0].viscosity}};
  j["fluids"]["outside"] = {{"density", f.fluids[1].density}, {"viscosity", f.fluids[1].viscosity}};
  j["gravity"] = v(f.gravity);
  j["initial"] = {{"shape", shape_json(c.shape)}, {"velocity", v(c.initial_velocity)}};
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s) {
      const BoundaryFace& b = f.boundaries.side[d][s];
      json face = {{"type", to_string(b.kind)}};
      if (b.kind == BoundaryKind::Inflow) face["velocity"] = {b.velocity[0], b.velocity[1], b.velocity[2]};
      j["boundaries"][kFaceNames[d][s]] = face;
    }
  j["time"] = {{"end", c.end_time}, {"cfl", f.cfl}, {"dt_max", f.dt_max}, {"max_steps", c.max_steps}};
  j["level_set"] = {{"reinit_interval", f.reinit_interval}, {"interface_half_width_cells", f.interface_half_width_cells}};
  j["pressure"] = {{"tolerance", f.poisson_tolerance}, {"max_iterations", f.poisson_max_iterations}};
  j["output"] = {{"interval", c.output.interval}, {"checkpoint_steps", c.output.checkpoint_steps},
                 {"checkpoint_seconds", c.output.checkpoint_seconds}};
  if (c.output.png_slice) {
    const char* fields[4] = {"density", "speed", "pressure", "level_set"};
    j["output"]["png_slice"] = {{"axis", std::string(1, char('x' + c.output.png_axis))},
                                {"position", c.output.png_position},
                                {"field", fields[int(c.output.png_field)]}};
  }
  if (c.output.midplane)
    j["output"]["midplane"] = {{"axis", std::string(1, char('x' + c.output.midplane_axis))}, {"position", c.output.midplane_position}};
  j["limits"] = {{"max_velocity", f.max_velocity}};
  if (c.structure) {
    const StructureSettings& s = *c.structure;
    j["structure"] = {{"mesh", s.mesh},
                      {"materials", to_json(s.materials)},
                      {"activation", s.activation.to_json()},
                      {"coupling",
                       {{"kernel", to_string(s.coupling.kernel)},
                        {"point_density", s.coupling.point_density},
                        {"mass", s.coupling.mass == MassKind::Lumped ? "lumped" : "consistent"}}},
                      {"cfl", s.cfl},
                      {"cavity_layers", s.cavity_layers}};
    if (!s.sections.empty()) j["structure"]["sections"] = s.sections;
  }
  return j;
}

}  // namespace gisim::solver
