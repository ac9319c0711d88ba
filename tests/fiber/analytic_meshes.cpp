#include "analytic_meshes.hpp"

#include <gmsh.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "libgeom/cad/gmsh_session.hpp"

namespace gisim::fiber::test {

namespace {

namespace fs = std::filesystem;

// Writes `text` to path atomically, so parallel test processes never read a half-written file.
void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  std::ofstream(tmp) << text;
  fs::rename(tmp, path);
}

// Physical groups from the geometry: volumes by their largest radius, curved surfaces by their
// radius, plane surfaces are the end caps. `radius_of` measures a bounding box.
template <class RadiusOf>
void name_groups(const WallShape& w, bool with_lm, RadiusOf radius_of) {
  gmsh::vectorpair volumes, surfaces;
  gmsh::model::getEntities(volumes, 3);
  gmsh::model::getEntities(surfaces, 2);
  std::vector<int> cm, lm, cavity, interface, outer, caps;
  const double tol = 0.25 * (w.interface_radius - w.inner_radius);
  for (const auto& [dim, tag] : volumes) {
    const double r = radius_of(dim, tag);
    (std::abs(r - w.interface_radius) < tol ? cm : lm).push_back(tag);
  }
  for (const auto& [dim, tag] : surfaces) {
    std::string type;
    gmsh::model::getType(dim, tag, type);
    if (type == "Plane") {
      caps.push_back(tag);
      continue;
    }
    const double r = radius_of(dim, tag);
    if (std::abs(r - w.inner_radius) < tol)
      cavity.push_back(tag);
    else if (std::abs(r - w.interface_radius) < tol)
      interface.push_back(tag);
    else
      outer.push_back(tag);
  }
  auto group = [](int dim, const std::vector<int>& tags, const std::string& name) {
    const int g = gmsh::model::addPhysicalGroup(dim, tags);
    gmsh::model::setPhysicalName(dim, g, name);
  };
  group(3, cm, "CM");
  if (with_lm) group(3, lm, "LM");
  group(2, cavity, "cavity");
  group(2, interface, "CM_LM_interface");
  if (with_lm) group(2, outer, "outer");
  group(2, caps, "end_caps");
}

void mesh_and_write(double size, const std::string& path) {
  gmsh::option::setNumber("Mesh.MeshSizeMax", size);
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.5 * size);
  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::model::mesh::generate(3);
  const std::string tmp = path + ".tmp" + std::to_string(::getpid()) + ".msh";
  gmsh::write(tmp);
  fs::rename(tmp, path);
}

nlohmann::json vec(double x, double y, double z) { return nlohmann::json::array({x, y, z}); }

// Thick walls as the difference of nested solids, fragmented so that CM and LM share nodes.
void build_layers(int inner, int middle, int outer_solid) {
  gmsh::vectorpair cm, lm, fragments;
  std::vector<gmsh::vectorpair> map;
  gmsh::model::occ::cut({{3, middle}}, {{3, inner}}, cm, map, -1, false, true);
  gmsh::model::occ::cut({{3, outer_solid}}, {{3, middle}}, lm, map, -1, true, true);
  gmsh::model::occ::fragment(cm, lm, fragments, map);
  gmsh::model::occ::synchronize();
}

}  // namespace

std::string work_dir() {
  const fs::path dir = fs::path(GISIM_TEST_WORK_DIR);
  fs::create_directories(dir);
  return dir.string();
}

std::string default_params() { return std::string(GISIM_DATA_DIR) + "/fibers.json"; }

double tube_plane_z(const TubeShape& shape, int k) { return shape.length * k / 15.0; }

void write_guide_curves(const std::string& path, int count, double first_angle_deg, double spacing_deg) {
  nlohmann::json curves = nlohmann::json::array();
  for (int c = 0; c < count; ++c) {
    const double angle = first_angle_deg + spacing_deg * c;
    nlohmann::json points = nlohmann::json::array();
    points.push_back({{"arc_fraction", 0.02}, {"angle_deg", angle}});
    for (int k = 1; k <= 14; ++k) points.push_back({{"plane", k}, {"angle_deg", angle}});
    points.push_back({{"arc_fraction", 0.98}, {"angle_deg", angle}});
    curves.push_back({{"name", "curve_" + std::to_string(c)}, {"control_points", points}});
  }
  nlohmann::json j = {{"format", "gisim-lm-guide-curves"}, {"version", 1}, {"units", "m"}, {"curves", curves}};
  write_atomically(path, j.dump(1));
}

MeshFiles tube_files(const std::string& dir, const TubeShape& t, bool with_lm) {
  const std::string stem = dir + "/tube" + (with_lm ? "" : "_cm_only");
  MeshFiles f{stem + ".msh", stem + "_planes.json", stem + "_guide_curves.json"};
  if (!fs::exists(f.mesh)) {
    geom::GmshSession session(0);
    const int inner = gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, t.length, t.inner_radius);
    const int middle = gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, t.length, t.interface_radius);
    const int outer = gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, t.length, t.outer_radius);
    build_layers(inner, middle, outer);
    name_groups(t, with_lm, [](int dim, int tag) {
      double x0, y0, z0, x1, y1, z1;
      gmsh::model::getBoundingBox(dim, tag, x0, y0, z0, x1, y1, z1);
      return 0.5 * (x1 - x0);
    });
    mesh_and_write(t.mesh_size, f.mesh);
  }
  nlohmann::json samples = nlohmann::json::array();
  for (int i = 0; i <= 200; ++i) {
    const double s = t.length * i / 200.0;
    samples.push_back({{"s", s}, {"point", vec(0, 0, s)}, {"tangent", vec(0, 0, 1)}});
  }
  nlohmann::json planes = nlohmann::json::array();
  for (int k = 1; k <= 14; ++k) {
    const double z = tube_plane_z(t, k);
    planes.push_back({{"index", k},
                      {"name", "plane_" + std::string(k < 10 ? "0" : "") + std::to_string(k)},
                      {"origin", vec(0, 0, z)},
                      {"normal", vec(0, 0, 1)},
                      {"major_axis", vec(1, 0, 0)},
                      {"minor_axis", vec(0, 1, 0)},
                      {"semi_major", t.inner_radius},
                      {"semi_minor", t.inner_radius},
                      {"arc_length", z}});
  }
  nlohmann::json j = {{"format", "gisim-planes"},
                      {"version", 1},
                      {"units", "m"},
                      {"model", "stomach"},
                      {"centerline", {{"length", t.length}, {"samples", samples}}},
                      {"planes", planes}};
  write_atomically(f.planes, j.dump(1));
  write_guide_curves(f.guide_curves, 8, 0.0, 45.0);
  return f;
}

MeshFiles torus_files(const std::string& dir, const TorusShape& t) {
  const std::string stem = dir + "/torus";
  MeshFiles f{stem + ".msh", stem + "_planes.json", stem + "_guide_curves.json"};
  if (!fs::exists(f.mesh)) {
    geom::GmshSession session(0);
    const int inner = gmsh::model::occ::addTorus(0, 0, 0, t.major_radius, t.inner_radius, -1, t.sweep);
    const int middle = gmsh::model::occ::addTorus(0, 0, 0, t.major_radius, t.interface_radius, -1, t.sweep);
    const int outer = gmsh::model::occ::addTorus(0, 0, 0, t.major_radius, t.outer_radius, -1, t.sweep);
    build_layers(inner, middle, outer);
    // The tube radius of a torus piece is half its bounding-box height.
    name_groups(t, true, [](int dim, int tag) {
      double x0, y0, z0, x1, y1, z1;
      gmsh::model::getBoundingBox(dim, tag, x0, y0, z0, x1, y1, z1);
      return 0.5 * (z1 - z0);
    });
    mesh_and_write(t.mesh_size, f.mesh);
  }
  const double length = t.major_radius * t.sweep;
  nlohmann::json samples = nlohmann::json::array();
  for (int i = 0; i <= 200; ++i) {
    const double phi = t.sweep * i / 200.0;
    samples.push_back({{"s", t.major_radius * phi},
                       {"point", vec(t.major_radius * std::cos(phi), t.major_radius * std::sin(phi), 0)},
                       {"tangent", vec(-std::sin(phi), std::cos(phi), 0)}});
  }
  nlohmann::json planes = nlohmann::json::array();
  for (int k = 1; k <= 14; ++k) {
    const double phi = t.sweep * k / 15.0;
    planes.push_back({{"index", k},
                      {"name", "plane_" + std::string(k < 10 ? "0" : "") + std::to_string(k)},
                      {"origin", vec(t.major_radius * std::cos(phi), t.major_radius * std::sin(phi), 0)},
                      {"normal", vec(-std::sin(phi), std::cos(phi), 0)},
                      {"major_axis", vec(std::cos(phi), std::sin(phi), 0)},
                      {"minor_axis", vec(0, 0, -1)},
                      {"semi_major", t.inner_radius},
                      {"semi_minor", t.inner_radius},
                      {"arc_length", t.major_radius * phi}});
  }
  nlohmann::json j = {{"format", "gisim-planes"},
                      {"version", 1},
                      {"units", "m"},
                      {"model", "stomach"},
                      {"centerline", {{"length", length}, {"samples", samples}}},
                      {"planes", planes}};
  write_atomically(f.planes, j.dump(1));
  write_guide_curves(f.guide_curves, 8, 0.0, 45.0);
  return f;
}

}  // namespace gisim::fiber::test
